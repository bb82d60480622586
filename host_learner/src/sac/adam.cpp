#include "mtrf/sac/adam.hpp"

#include <cmath>
#include <stdexcept>

namespace mtrf::sac {

Adam::Adam(Eigen::Index size, AdamConfig config)
    : config_(config), m_(Vector::Zero(size)), v_(Vector::Zero(size)) {
  if (!(config.lr > 0.0f) || !(config.beta1 >= 0.0f && config.beta1 < 1.0f) ||
      !(config.beta2 >= 0.0f && config.beta2 < 1.0f) || !(config.eps > 0.0f)) {
    throw std::invalid_argument("Adam: need lr > 0, 0 <= beta1, beta2 < 1 and eps > 0");
  }
}

void Adam::step(Eigen::Ref<Vector> params, const Eigen::Ref<const Vector>& grads) {
  ++t_;
  const auto& c = config_;
  m_ = c.beta1 * m_ + (1.0f - c.beta1) * grads;
  v_ = c.beta2 * v_ + (1.0f - c.beta2) * grads.cwiseAbs2();
  const double t = static_cast<double>(t_);
  const float step_size = static_cast<float>(static_cast<double>(c.lr) /
                                             (1.0 - std::pow(static_cast<double>(c.beta1), t)));
  const float inv_sqrt_bias2 =
      static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(static_cast<double>(c.beta2), t)));
  params.array() -= step_size * m_.array() / ((v_.array().sqrt() * inv_sqrt_bias2) + c.eps);
}

}  // namespace mtrf::sac
