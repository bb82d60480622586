#include "mtrf/sac/relu.hpp"

#include <gtest/gtest.h>

#include "grad_check.hpp"

namespace mtrf::sac {
namespace {

TEST(Relu, ForwardZeroesNegativesAndKeepsPositives) {
  Matrix z(2, 3);
  z << -1.0f, 0.0f, 2.5f, 3.0f, -0.25f, 1e-6f;
  Matrix y;
  relu_forward(z, y);
  Matrix expected(2, 3);
  expected << 0.0f, 0.0f, 2.5f, 3.0f, 0.0f, 1e-6f;
  EXPECT_EQ(y, expected);
}

TEST(Relu, BackwardPassesGradientOnlyWherePreActivationIsPositive) {
  Matrix z(1, 4);
  z << -2.0f, 0.0f, 0.5f, 4.0f;
  Matrix dy = Matrix::Constant(1, 4, 3.0f);
  relu_backward_inplace(z, dy);
  Matrix expected(1, 4);
  expected << 0.0f, 0.0f, 3.0f, 3.0f;
  EXPECT_EQ(dy, expected);
}

TEST(Relu, GradientMatchesFiniteDifferencesAwayFromTheKink) {
  // Points at least 0.1 from 0, so the +-1e-2 perturbation never crosses the kink.
  Vector z(6);
  z << -1.3f, -0.4f, -0.1f, 0.1f, 0.7f, 2.0f;
  Vector c(6);
  c << 0.5f, -1.0f, 2.0f, 1.5f, -0.3f, 0.9f;
  Matrix dy = c;
  relu_backward_inplace(z, dy);
  const Vector analytic = dy;
  const auto r = testing::check_gradient(
      z, analytic,
      [&] {
        Matrix y;
        relu_forward(z, y);
        return static_cast<double>(c.dot(Vector(y)));
      },
      1e-2f);
  EXPECT_LT(r.relative_error, 1e-5);
  EXPECT_EQ(r.outlier_fraction, 0.0);
}

}  // namespace
}  // namespace mtrf::sac
