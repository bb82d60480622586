#pragma once
// Central finite differences for the gradient checks of the SAC engine's tests.
//
// The engine is float32, so the checks are tuned for float: step h = 1e-3 (truncation error
// O(h^2) ~ 1e-6 relative for the smooth parts, rounding error ~ 6e-8 |L| / h ~ 1e-4 for |L| ~ 1;
// hence atol 1e-3). A larger h crosses more ReLU kinks, a smaller one drowns in rounding.
// ReLU and min(Q1, Q2) make the losses piecewise smooth: when the +-h perturbation of a coordinate
// moves a pre-activation across its kink, the central difference is meaningless there. Such a
// coordinate is detected by its one-sided differences disagreeing (for a smooth function they
// agree to O(h)), counted as a kink and left out of the comparison. The checks then require few
// kinks, a small relative error of the remaining gradient vector, ||g_fd - g|| / max(||g_fd||,
// ||g||), and (almost) no coordinate outside atol + rtol |g|. A wrong gradient fails all three.
#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Core>

namespace mtrf::sac::testing {

struct GradCheckResult {
  double relative_error = 0.0;    // ||g_fd - g|| / max(||g_fd||, ||g||, 1e-12)
  double outlier_fraction = 0.0;  // coordinates with |g_fd - g| > atol + rtol |g|
  double max_abs_error = 0.0;
  double kink_fraction = 0.0;  // coordinates left out because a kink was crossed
  int coordinates = 0;
};

// `params` is perturbed in place (and restored); `loss` re-evaluates the loss at the current
// parameters; `analytic` is the gradient at the unperturbed parameters.
inline GradCheckResult check_gradient(Eigen::Ref<Eigen::VectorXf> params,
                                      const Eigen::VectorXf& analytic,
                                      const std::function<double()>& loss, float h = 1e-3f,
                                      double atol = 1e-3, double rtol = 2e-2) {
  const Eigen::Index n = params.size();
  const double center = loss();
  const double hd = static_cast<double>(h);
  Eigen::VectorXd numeric = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd a = analytic.cast<double>();
  int kinks = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const float saved = params(i);
    params(i) = saved + h;
    const double up = loss();
    params(i) = saved - h;
    const double down = loss();
    params(i) = saved;
    const double forward = (up - center) / hd;
    const double backward = (center - down) / hd;
    numeric(i) = (up - down) / (2.0 * hd);
    // Smooth: forward - backward = h f'' + O(h^2), small against the slope scale.
    if (std::abs(forward - backward) > 2.0 * atol + 0.05 * std::abs(numeric(i))) {
      ++kinks;
      numeric(i) = 0.0;
      a(i) = 0.0;
    }
  }
  GradCheckResult r;
  r.coordinates = static_cast<int>(n);
  const double denom = static_cast<double>(std::max<Eigen::Index>(n, 1));
  r.kink_fraction = kinks / denom;
  r.relative_error = (numeric - a).norm() / std::max({numeric.norm(), a.norm(), 1e-12});
  int outliers = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double err = std::abs(numeric(i) - a(i));
    r.max_abs_error = std::max(r.max_abs_error, err);
    if (err > atol + rtol * std::abs(a(i))) ++outliers;
  }
  r.outlier_fraction = outliers / denom;
  return r;
}

}  // namespace mtrf::sac::testing
