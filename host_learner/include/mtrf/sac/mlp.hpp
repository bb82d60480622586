#pragma once
// Multi-layer perceptron: Linear -> ReLU -> ... -> Linear (no activation on the output), the
// network shape of softlearning's `feedforward_model` used by the released MTRF code.
//
// All weights live in one flat vector (params()) and all gradients in another (grads()), in layer
// order, W before b; Adam, Polyak averaging and checkpoints work on those vectors directly.
// An Mlp is neither copyable nor movable because its layers are views into its own storage; use
// copy_params_from() to mirror another network of the same shape.
#include <span>
#include <vector>

#include "mtrf/sac/linear.hpp"
#include "mtrf/sac/rng.hpp"
#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

class Mlp {
 public:
  // Throws std::invalid_argument when a size is not positive.
  Mlp(int in_dim, std::span<const int> hidden, int out_dim);
  Mlp(const Mlp&) = delete;
  Mlp& operator=(const Mlp&) = delete;

  // Glorot-uniform weights (Keras' default, used by softlearning), zero biases.
  void init(Rng& rng);
  void copy_params_from(const Mlp& other);

  // Forward pass on x (in_dim x batch). Caches the activations for backward(); `x` must stay alive
  // and unchanged until then. Returns the output (out_dim x batch), valid until the next forward().
  const Matrix& forward(const Matrix& x);

  // Back-propagates dL/d(output) through the last forward(). When `param_grads` is set, adds
  // dL/dparams into grads(). When `dx` is given, writes dL/dx for input rows [dx_row_begin,
  // in_dim).
  void backward(const Matrix& d_output, bool param_grads, Matrix* dx = nullptr,
                int dx_row_begin = 0);

  void zero_grad() { grads_.setZero(); }

  int in_dim() const { return layers_.front().in_dim(); }
  int out_dim() const { return layers_.back().out_dim(); }
  const std::vector<int>& layer_sizes() const { return sizes_; }
  const std::vector<Linear>& layers() const { return layers_; }
  Vector& params() { return params_; }
  const Vector& params() const { return params_; }
  Vector& grads() { return grads_; }
  const Vector& grads() const { return grads_; }

 private:
  std::vector<int> sizes_;  // in, hidden..., out
  Vector params_;
  Vector grads_;
  std::vector<Linear> layers_;
  const Matrix* input_ = nullptr;
  std::vector<Matrix> hidden_;  // post-ReLU activations of each hidden layer
  Matrix output_;
  Matrix grad_a_;
  Matrix grad_b_;
};

}  // namespace mtrf::sac
