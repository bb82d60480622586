#include "mtrf/sac/mlp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mtrf/sac/relu.hpp"

namespace mtrf::sac {

Mlp::Mlp(int in_dim, std::span<const int> hidden, int out_dim) {
  sizes_.push_back(in_dim);
  sizes_.insert(sizes_.end(), hidden.begin(), hidden.end());
  sizes_.push_back(out_dim);
  std::ptrdiff_t total = 0;
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    if (sizes_[i] <= 0) {
      throw std::invalid_argument("Mlp: layer size " + std::to_string(i) + " is " +
                                  std::to_string(sizes_[i]) + ": must be > 0");
    }
    if (i > 0) total += Linear::param_count(sizes_[i - 1], sizes_[i]);
  }
  params_ = Vector::Zero(total);
  grads_ = Vector::Zero(total);
  std::ptrdiff_t offset = 0;
  for (std::size_t i = 1; i < sizes_.size(); ++i) {
    layers_.emplace_back(sizes_[i - 1], sizes_[i], params_.data() + offset, grads_.data() + offset);
    offset += Linear::param_count(sizes_[i - 1], sizes_[i]);
  }
  hidden_.resize(layers_.size() - 1);
}

void Mlp::init(Rng& rng) {
  for (auto& layer : layers_) {
    const float limit = std::sqrt(6.0f / static_cast<float>(layer.in_dim() + layer.out_dim()));
    for (Eigen::Index k = 0; k < layer.W().size(); ++k) layer.W()(k) = rng.uniform(-limit, limit);
    layer.b().setZero();
  }
}

void Mlp::copy_params_from(const Mlp& other) {
  if (other.sizes_ != sizes_) throw std::invalid_argument("Mlp::copy_params_from: shape mismatch");
  params_ = other.params_;
}

const Matrix& Mlp::forward(const Matrix& x) {
  input_ = &x;
  const Matrix* in = &x;
  for (std::size_t i = 0; i + 1 < layers_.size(); ++i) {
    layers_[i].forward(*in, hidden_[i]);
    hidden_[i] = hidden_[i].cwiseMax(0.0f);
    in = &hidden_[i];
  }
  layers_.back().forward(*in, output_);
  return output_;
}

void Mlp::backward(const Matrix& d_output, bool param_grads, Matrix* dx, int dx_row_begin) {
  const Matrix* g = &d_output;
  Matrix* next = &grad_a_;
  for (std::size_t i = layers_.size(); i-- > 0;) {
    const Matrix& layer_input = (i == 0) ? *input_ : hidden_[i - 1];
    if (param_grads) layers_[i].accumulate_param_grads(layer_input, *g);
    if (i > 0) {
      layers_[i].input_grad(*g, *next);
      // hidden_ holds max(z, 0), so (h > 0) is exactly the ReLU mask (z > 0).
      relu_backward_inplace(hidden_[i - 1], *next);
      g = next;
      next = (next == &grad_a_) ? &grad_b_ : &grad_a_;
    } else if (dx != nullptr) {
      layers_[0].input_grad(*g, *dx, dx_row_begin);
    }
  }
}

}  // namespace mtrf::sac
