#include "mtrf/sac/linear.hpp"

#include <gtest/gtest.h>

#include "grad_check.hpp"
#include "mtrf/sac/rng.hpp"

namespace mtrf::sac {
namespace {

Matrix random_matrix(int rows, int cols, Rng& rng) {
  Matrix m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m(k) = rng.normal();
  return m;
}

struct LinearFixture : ::testing::Test {
  static constexpr int kIn = 7, kOut = 5, kBatch = 4;
  Vector params = Vector::Zero(Linear::param_count(kIn, kOut));
  Vector grads = Vector::Zero(Linear::param_count(kIn, kOut));
  Linear layer{kIn, kOut, params.data(), grads.data()};
  Rng rng{42};
  Matrix x = random_matrix(kIn, kBatch, rng);
  Matrix c = random_matrix(kOut, kBatch, rng);  // loss L = sum(c .* y)

  void SetUp() override {
    for (Eigen::Index k = 0; k < params.size(); ++k) params(k) = rng.normal();
  }
  double loss() {
    Matrix y;
    layer.forward(x, y);
    return static_cast<double>(c.cwiseProduct(y).sum());
  }
};

TEST_F(LinearFixture, ForwardComputesWxPlusBForEveryColumn) {
  Matrix y;
  layer.forward(x, y);
  ASSERT_EQ(y.rows(), kOut);
  ASSERT_EQ(y.cols(), kBatch);
  for (int b = 0; b < kBatch; ++b) {
    const Vector expected = layer.W() * x.col(b) + layer.b();
    EXPECT_LT((y.col(b) - expected).cwiseAbs().maxCoeff(), 1e-5f);
  }
}

TEST_F(LinearFixture, ParamsAreLaidOutAsWeightsThenBias) {
  EXPECT_EQ(layer.W().data(), params.data());
  EXPECT_EQ(layer.b().data(), params.data() + kIn * kOut);
  EXPECT_EQ(params.size(), kIn * kOut + kOut);
}

TEST_F(LinearFixture, ParamGradientsMatchFiniteDifferences) {
  grads.setZero();
  layer.accumulate_param_grads(x, c);
  // L is linear in W and b: central differences are exact up to rounding, so a large step is best.
  const auto r = testing::check_gradient(
      params, grads, [&] { return loss(); }, 1e-1f);
  EXPECT_LT(r.relative_error, 1e-4);
  EXPECT_EQ(r.outlier_fraction, 0.0);
}

TEST_F(LinearFixture, ParamGradientsAccumulateAcrossCalls) {
  grads.setZero();
  layer.accumulate_param_grads(x, c);
  const Vector once = grads;
  layer.accumulate_param_grads(x, c);
  EXPECT_LT((grads - 2.0f * once).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST_F(LinearFixture, InputGradientMatchesFiniteDifferences) {
  Matrix dx;
  layer.input_grad(c, dx);
  Vector x_flat = Eigen::Map<Vector>(x.data(), x.size());
  const Vector analytic = Eigen::Map<Vector>(dx.data(), dx.size());
  const auto r = testing::check_gradient(
      x_flat, analytic,
      [&] {
        x = Eigen::Map<Matrix>(x_flat.data(), kIn, kBatch);
        return loss();
      },
      1e-1f);
  EXPECT_LT(r.relative_error, 1e-4);
  EXPECT_EQ(r.outlier_fraction, 0.0);
}

TEST_F(LinearFixture, InputGradientOfTailRowsIsTheTailOfTheFullGradient) {
  Matrix full, tail;
  layer.input_grad(c, full);
  layer.input_grad(c, tail, 4);
  ASSERT_EQ(tail.rows(), kIn - 4);
  EXPECT_LT((full.bottomRows(kIn - 4) - tail).cwiseAbs().maxCoeff(), 1e-6f);
}

}  // namespace
}  // namespace mtrf::sac
