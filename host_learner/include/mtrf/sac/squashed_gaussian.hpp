#pragma once
// Tanh-squashed diagonal Gaussian policy head (Haarnoja et al. 2018, "Soft Actor-Critic
// Algorithms and Applications", appendix C).
//
// The policy network outputs `head` (2A x batch): rows [0, A) are the mean mu, rows [A, 2A) the
// raw log standard deviation, clipped to [log_std_min, log_std_max] (softlearning's limits -20, 2).
// With reparameterisation noise eps ~ N(0, I):
//   u = mu + exp(log_std) * eps,   a = tanh(u)
//   log pi(a|s) = sum_j [ -eps_j^2/2 - log_std_j - log(2 pi)/2 - log(1 - tanh(u_j)^2) ]
// and the change-of-variables term uses the overflow-free identity
//   log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)).
#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

struct LogStdLimits {
  float min = -20.0f;
  float max = 2.0f;
};

class SquashedGaussian {
 public:
  explicit SquashedGaussian(LogStdLimits limits = {}) : limits_(limits) {}

  // Samples a = tanh(mu + std * noise) and its log-probability (1 x batch). Caches what
  // backward() needs.
  void forward(const Matrix& head, const Matrix& noise, Matrix& action, RowVector& log_prob);

  // Given dL/da (A x batch) and dL/dlog_pi (1 x batch) for the last forward(), writes
  // dL/dhead (2A x batch), with the noise held fixed (the reparameterisation gradient).
  void backward(const Matrix& d_action, const RowVector& d_log_prob, Matrix& d_head) const;

  // Deterministic (evaluation) action tanh(mu) from head rows [0, A).
  static void mean_action(const Matrix& head, Matrix& action);

  const LogStdLimits& limits() const { return limits_; }

 private:
  LogStdLimits limits_;
  Matrix action_;     // tanh(u)
  Matrix std_noise_;  // exp(log_std) * eps, i.e. du/dlog_std
  Matrix in_range_;   // 1 where the raw log_std was inside the limits (gradient passes), else 0
};

}  // namespace mtrf::sac
