#include "mtrf/sac/mlp.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "grad_check.hpp"

namespace mtrf::sac {
namespace {

Matrix random_matrix(int rows, int cols, Rng& rng) {
  Matrix m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m(k) = rng.normal();
  return m;
}

struct MlpFixture : ::testing::Test {
  static constexpr int kIn = 5, kOut = 3, kBatch = 6;
  std::vector<int> hidden{8, 8};
  Mlp net{kIn, hidden, kOut};
  Rng rng{7};
  Matrix x = random_matrix(kIn, kBatch, rng);
  Matrix c = random_matrix(kOut, kBatch, rng);  // L = sum(c .* f(x))

  void SetUp() override {
    net.init(rng);
    // Non-zero biases so the check also covers the bias gradients' effect through the ReLUs.
    for (Eigen::Index k = 0; k < net.params().size(); ++k) net.params()(k) += 0.1f * rng.normal();
  }
  double loss() { return static_cast<double>(c.cwiseProduct(net.forward(x)).sum()); }
};

TEST_F(MlpFixture, HasOneLinearLayerPerSizePairAndFlatParams) {
  ASSERT_EQ(net.layers().size(), 3u);
  EXPECT_EQ(net.params().size(), (5 * 8 + 8) + (8 * 8 + 8) + (8 * 3 + 3));
  EXPECT_EQ(net.grads().size(), net.params().size());
  EXPECT_EQ(net.in_dim(), kIn);
  EXPECT_EQ(net.out_dim(), kOut);
}

TEST_F(MlpFixture, RejectsNonPositiveLayerSizes) {
  std::vector<int> bad{8, 0};
  EXPECT_THROW(Mlp(kIn, bad, kOut), std::invalid_argument);
}

TEST_F(MlpFixture, GlorotInitKeepsWeightsInsideTheLimitAndZeroesBiases) {
  Mlp fresh(kIn, hidden, kOut);
  fresh.init(rng);
  for (const auto& layer : fresh.layers()) {
    const float limit = std::sqrt(6.0f / static_cast<float>(layer.in_dim() + layer.out_dim()));
    EXPECT_LE(layer.W().cwiseAbs().maxCoeff(), limit);
    EXPECT_GT(layer.W().cwiseAbs().maxCoeff(), 0.5f * limit);
    EXPECT_EQ(layer.b().cwiseAbs().maxCoeff(), 0.0f);
  }
}

TEST_F(MlpFixture, ForwardMatchesLayerByLayerComputation) {
  const Matrix y = net.forward(x);
  Matrix h = x;
  for (std::size_t i = 0; i < net.layers().size(); ++i) {
    const auto& l = net.layers()[i];
    Matrix z = (l.W() * h).colwise() + Vector(l.b());
    h = (i + 1 < net.layers().size()) ? Matrix(z.cwiseMax(0.0f)) : z;
  }
  EXPECT_LT((y - h).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST_F(MlpFixture, ParamGradientsMatchFiniteDifferences) {
  net.forward(x);
  net.zero_grad();
  net.backward(c, true);
  const Vector analytic = net.grads();
  const auto r = testing::check_gradient(net.params(), analytic, [&] { return loss(); });
  EXPECT_LT(r.kink_fraction, 0.05);
  EXPECT_LT(r.relative_error, 1e-3);
  EXPECT_LT(r.outlier_fraction, 0.01);
}

TEST_F(MlpFixture, InputGradientMatchesFiniteDifferences) {
  net.forward(x);
  Matrix dx;
  net.backward(c, false, &dx);
  const Vector analytic = Eigen::Map<Vector>(dx.data(), dx.size());
  Vector x_flat = Eigen::Map<Vector>(x.data(), x.size());
  const auto r = testing::check_gradient(x_flat, analytic, [&] {
    x = Eigen::Map<Matrix>(x_flat.data(), kIn, kBatch);
    return loss();
  });
  EXPECT_LT(r.kink_fraction, 0.1);
  EXPECT_LT(r.relative_error, 1e-3);
  EXPECT_LT(r.outlier_fraction, 0.01);
}

TEST_F(MlpFixture, BackwardWithoutParamGradsLeavesGradsUntouched) {
  net.forward(x);
  net.zero_grad();
  Matrix dx;
  net.backward(c, false, &dx, 2);
  EXPECT_EQ(net.grads().cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ(dx.rows(), kIn - 2);
}

TEST_F(MlpFixture, CopyParamsFromMakesOutputsIdentical) {
  Mlp other(kIn, hidden, kOut);
  other.copy_params_from(net);
  EXPECT_EQ(other.forward(x), net.forward(x));
  Mlp wrong(kIn + 1, hidden, kOut);
  EXPECT_THROW(wrong.copy_params_from(net), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::sac
