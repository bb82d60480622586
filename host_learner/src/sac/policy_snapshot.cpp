#include "mtrf/sac/policy_snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mtrf::sac {

PolicySnapshot::PolicySnapshot(const Mlp& actor, LogStdLimits limits, std::uint64_t seed)
    : limits_(limits), rng_(seed) {
  for (const auto& layer : actor.layers()) {
    weights_.emplace_back(layer.W());
    biases_.emplace_back(layer.b());
    activations_.emplace_back(Vector::Zero(layer.out_dim()));
  }
}

void PolicySnapshot::copy_from(const Mlp& actor) {
  if (actor.layers().size() != weights_.size()) {
    throw std::invalid_argument("PolicySnapshot::copy_from: actor has another number of layers");
  }
  for (std::size_t i = 0; i < weights_.size(); ++i) {
    const auto& layer = actor.layers()[i];
    if (layer.W().rows() != weights_[i].rows() || layer.W().cols() != weights_[i].cols()) {
      throw std::invalid_argument("PolicySnapshot::copy_from: layer " + std::to_string(i) +
                                  " has another shape");
    }
    weights_[i] = layer.W();
    biases_[i] = layer.b();
  }
  ++version_;
}

void PolicySnapshot::act_rt(std::span<const float> obs, std::span<float> action, ActMode mode) {
  const Eigen::Map<const Vector> x(obs.data(), static_cast<Eigen::Index>(obs.size()));
  const std::size_t n = weights_.size();
  for (std::size_t i = 0; i < n; ++i) {
    Vector& h = activations_[i];
    if (i == 0) {
      h.noalias() = weights_[0] * x;
    } else {
      h.noalias() = weights_[i] * activations_[i - 1];
    }
    h += biases_[i];
    if (i + 1 < n) h = h.cwiseMax(0.0f);
  }
  const Vector& head = activations_.back();
  const auto act_dim = static_cast<Eigen::Index>(action.size());
  for (Eigen::Index j = 0; j < act_dim; ++j) {
    float u = head(j);
    if (mode == ActMode::kSample) {
      const float log_std = std::clamp(head(act_dim + j), limits_.min, limits_.max);
      u += std::exp(log_std) * rng_.normal();
    }
    action[static_cast<std::size_t>(j)] = std::tanh(u);
  }
}

}  // namespace mtrf::sac
