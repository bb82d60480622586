#pragma once
// Adam (Kingma & Ba 2015, algorithm 1) on one flat parameter vector, with bias correction in the
// PyTorch form: p -= lr / (1 - b1^t) * m / (sqrt(v / (1 - b2^t)) + eps).
#include <cstdint>

#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

struct AdamConfig {
  float lr = 3e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
};

class Adam {
 public:
  Adam(Eigen::Index size, AdamConfig config);

  // One step on `params` with gradient `grads` (same size as the constructor's). Allocates nothing.
  void step(Eigen::Ref<Vector> params, const Eigen::Ref<const Vector>& grads);

  const AdamConfig& config() const { return config_; }
  // Moments and step count, exposed for checkpoints.
  Vector& m() { return m_; }
  Vector& v() { return v_; }
  std::int64_t& t() { return t_; }
  const Vector& m() const { return m_; }
  const Vector& v() const { return v_; }
  std::int64_t t() const { return t_; }

 private:
  AdamConfig config_;
  Vector m_;
  Vector v_;
  std::int64_t t_ = 0;
};

}  // namespace mtrf::sac
