#include "mtrf/sac/squashed_gaussian.hpp"

#include <cmath>
#include <numbers>

namespace mtrf::sac {

void SquashedGaussian::forward(const Matrix& head, const Matrix& noise, Matrix& action,
                               RowVector& log_prob) {
  const auto act_dim = head.rows() / 2;
  const auto mu = head.topRows(act_dim).array();
  const auto raw_log_std = head.bottomRows(act_dim).array();
  in_range_ = ((raw_log_std > limits_.min) && (raw_log_std < limits_.max)).cast<float>();
  const Eigen::ArrayXXf log_std = raw_log_std.max(limits_.min).min(limits_.max);
  std_noise_ = log_std.exp() * noise.array();
  const Eigen::ArrayXXf u = mu + std_noise_.array();
  action_ = u.tanh();
  action = action_;
  // softplus(x) = max(x, 0) + log1p(exp(-|x|)), evaluated at x = -2u.
  const Eigen::ArrayXXf softplus = (-2.0f * u).max(0.0f) + (-2.0f * u.abs()).exp().log1p();
  const Eigen::ArrayXXf log_one_minus_tanh2 = 2.0f * (std::numbers::ln2_v<float> - u - softplus);
  constexpr float kHalfLog2Pi = 0.91893853320467274178f;
  const Eigen::ArrayXXf per_dim =
      -0.5f * noise.array().square() - log_std - kHalfLog2Pi - log_one_minus_tanh2;
  log_prob = per_dim.colwise().sum().matrix();
}

void SquashedGaussian::backward(const Matrix& d_action, const RowVector& d_log_prob,
                                Matrix& d_head) const {
  const auto act_dim = action_.rows();
  d_head.resize(2 * act_dim, action_.cols());
  const auto a = action_.array();
  // d log_pi / du = 2 tanh(u) (from -log(1 - tanh^2 u)); d a / du = 1 - tanh^2 u.
  const Eigen::ArrayXXf d_u =
      d_action.array() * (1.0f - a.square()) + (2.0f * a).rowwise() * d_log_prob.array();
  d_head.topRows(act_dim) = d_u.matrix();
  // u depends on log_std through std * eps; log_pi also has the explicit -log_std term.
  d_head.bottomRows(act_dim) =
      ((d_u * std_noise_.array()).rowwise() - d_log_prob.array()) * in_range_.array();
}

void SquashedGaussian::mean_action(const Matrix& head, Matrix& action) {
  action = head.topRows(head.rows() / 2).array().tanh().matrix();
}

}  // namespace mtrf::sac
