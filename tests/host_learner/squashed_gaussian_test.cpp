#include "mtrf/sac/squashed_gaussian.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "grad_check.hpp"
#include "mtrf/sac/rng.hpp"

namespace mtrf::sac {
namespace {

constexpr int kAct = 3, kBatch = 5;

Matrix random_matrix(int rows, int cols, Rng& rng, float scale = 1.0f) {
  Matrix m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m(k) = scale * rng.normal();
  return m;
}

// Reference log-density in double: log N(u; mu, sigma) - sum log(1 - tanh(u)^2).
double reference_log_prob(const Matrix& head, const Matrix& noise, int b) {
  double lp = 0.0;
  for (int j = 0; j < kAct; ++j) {
    const double mu = head(j, b), log_std = head(kAct + j, b), eps = noise(j, b);
    const double u = mu + std::exp(log_std) * eps;
    const double gauss = -0.5 * eps * eps - log_std - 0.5 * std::log(2.0 * std::numbers::pi);
    lp += gauss - std::log(1.0 - std::tanh(u) * std::tanh(u));
  }
  return lp;
}

struct GaussianFixture : ::testing::Test {
  Rng rng{3};
  SquashedGaussian dist;
  Matrix head = random_matrix(2 * kAct, kBatch, rng, 0.5f);
  Matrix noise = random_matrix(kAct, kBatch, rng);
  Matrix ca = random_matrix(kAct, kBatch, rng);  // L = sum(ca .* a) + sum(cl .* log_pi)
  RowVector cl = random_matrix(1, kBatch, rng);

  double loss() {
    Matrix a;
    RowVector lp;
    SquashedGaussian d;
    d.forward(head, noise, a, lp);
    return static_cast<double>(ca.cwiseProduct(a).sum() + cl.cwiseProduct(lp).sum());
  }
};

TEST_F(GaussianFixture, ActionIsTanhOfReparameterisedSample) {
  Matrix a;
  RowVector lp;
  dist.forward(head, noise, a, lp);
  for (int b = 0; b < kBatch; ++b) {
    for (int j = 0; j < kAct; ++j) {
      const float u = head(j, b) + std::exp(head(kAct + j, b)) * noise(j, b);
      EXPECT_NEAR(a(j, b), std::tanh(u), 1e-6f);
    }
  }
}

TEST_F(GaussianFixture, LogProbMatchesChangeOfVariablesDensity) {
  Matrix a;
  RowVector lp;
  dist.forward(head, noise, a, lp);
  for (int b = 0; b < kBatch; ++b) EXPECT_NEAR(lp(b), reference_log_prob(head, noise, b), 1e-4);
}

TEST_F(GaussianFixture, LogProbStaysFiniteForSaturatedActions) {
  // u = 30: tanh(u) rounds to 1 in float, the naive log(1 - tanh^2) would be -inf.
  Matrix h = Matrix::Zero(2 * kAct, 1);
  h.topRows(kAct).setConstant(30.0f);
  Matrix a;
  RowVector lp;
  dist.forward(h, Matrix::Zero(kAct, 1), a, lp);
  ASSERT_TRUE(std::isfinite(lp(0)));
  // -log(1 - tanh^2(30)) = 2 (30 + log(1 + e^-60) - log 2) ~= 58.61 per dimension.
  const double expected =
      kAct * (-0.5 * std::log(2.0 * std::numbers::pi) + 2.0 * (30.0 - std::log(2.0)));
  EXPECT_NEAR(lp(0), expected, 1e-3 * std::abs(expected));
}

TEST_F(GaussianFixture, LogStdIsClippedToTheLimits) {
  Matrix h = Matrix::Zero(2 * kAct, 1);
  h.bottomRows(kAct).setConstant(5.0f);  // above the default max of 2
  const Matrix eps = Matrix::Constant(kAct, 1, 1.0f);
  Matrix a;
  RowVector lp;
  dist.forward(h, eps, a, lp);
  EXPECT_NEAR(a(0, 0), std::tanh(std::exp(2.0f)), 1e-6f);
}

TEST_F(GaussianFixture, GradientOfActionAndLogProbMatchesFiniteDifferences) {
  Matrix a, d_head;
  RowVector lp;
  dist.forward(head, noise, a, lp);
  dist.backward(ca, cl, d_head);
  const Vector analytic = Eigen::Map<Vector>(d_head.data(), d_head.size());
  Vector flat = Eigen::Map<Vector>(head.data(), head.size());
  const auto r = testing::check_gradient(
      flat, analytic,
      [&] {
        head = Eigen::Map<Matrix>(flat.data(), 2 * kAct, kBatch);
        return loss();
      },
      1e-2f, 1e-3, 1e-2);
  EXPECT_LT(r.relative_error, 2e-3);
  EXPECT_EQ(r.outlier_fraction, 0.0);
}

TEST_F(GaussianFixture, LogProbAloneHasTheAnalyticGradient) {
  // d log_pi / d mu_j = 2 tanh(u_j); d log_pi / d log_std_j = 2 tanh(u_j) std_j eps_j - 1.
  Matrix a, d_head;
  RowVector lp;
  dist.forward(head, noise, a, lp);
  dist.backward(Matrix::Zero(kAct, kBatch), RowVector::Ones(kBatch), d_head);
  for (int b = 0; b < kBatch; ++b) {
    for (int j = 0; j < kAct; ++j) {
      const float sd = std::exp(head(kAct + j, b));
      const float t = std::tanh(head(j, b) + sd * noise(j, b));
      EXPECT_NEAR(d_head(j, b), 2.0f * t, 1e-5f);
      EXPECT_NEAR(d_head(kAct + j, b), 2.0f * t * sd * noise(j, b) - 1.0f, 1e-5f);
    }
  }
}

TEST_F(GaussianFixture, ClippedLogStdGetsNoGradient) {
  head(kAct, 0) = 3.0f;    // above max
  head(kAct, 1) = -25.0f;  // below min
  Matrix a, d_head;
  RowVector lp;
  dist.forward(head, noise, a, lp);
  dist.backward(ca, cl, d_head);
  EXPECT_EQ(d_head(kAct, 0), 0.0f);
  EXPECT_EQ(d_head(kAct, 1), 0.0f);
  EXPECT_NE(d_head(kAct, 2), 0.0f);
}

TEST_F(GaussianFixture, MeanActionIsTanhOfMean) {
  Matrix a;
  SquashedGaussian::mean_action(head, a);
  for (int b = 0; b < kBatch; ++b) {
    for (int j = 0; j < kAct; ++j) EXPECT_FLOAT_EQ(a(j, b), std::tanh(head(j, b)));
  }
}

}  // namespace
}  // namespace mtrf::sac
