#include "mtrf/sac/adam.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mtrf::sac {
namespace {

TEST(Adam, FirstStepMovesEveryParameterByLearningRateAgainstTheGradientSign) {
  // With bias correction, m_hat = g and v_hat = g^2 at t = 1, so the step is lr * g / (|g| + eps).
  Adam adam(4, AdamConfig{.lr = 0.01f});
  Vector p = Vector::Zero(4);
  Vector g(4);
  g << 3.0f, -0.5f, 1e-3f, -20.0f;
  adam.step(p, g);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p(i), -0.01f * std::copysign(1.0f, g(i)), 1e-6f);
  EXPECT_EQ(adam.t(), 1);
}

TEST(Adam, MatchesTheReferenceAlgorithmInDoubleOverManySteps) {
  const AdamConfig c{.lr = 0.05f, .beta1 = 0.9f, .beta2 = 0.999f, .eps = 1e-8f};
  Adam adam(3, c);
  Vector p(3);
  p << 1.0f, -2.0f, 0.5f;
  Eigen::Vector3d pd = p.cast<double>(), m = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  for (int t = 1; t <= 50; ++t) {
    const Vector g = 2.0f * p;  // gradient of |p|^2
    const Eigen::Vector3d gd = 2.0 * pd;
    adam.step(p, g);
    m = 0.9 * m + 0.1 * gd;
    v = 0.999 * v + 0.001 * gd.cwiseAbs2();
    const Eigen::Vector3d m_hat = m / (1.0 - std::pow(0.9, t));
    const Eigen::Vector3d v_hat = v / (1.0 - std::pow(0.999, t));
    pd -= (0.05 * m_hat.array() / (v_hat.array().sqrt() + 1e-8)).matrix();
  }
  EXPECT_LT((p.cast<double>() - pd).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Adam, MinimisesAQuadraticBowl) {
  Adam adam(2, AdamConfig{.lr = 0.05f});
  Vector p(2);
  p << 3.0f, -4.0f;
  for (int t = 0; t < 2000; ++t) {
    const Vector g = 2.0f * p;
    adam.step(p, g);
  }
  EXPECT_LT(p.norm(), 1e-2f);
}

TEST(Adam, RejectsNonPositiveLearningRate) {
  EXPECT_THROW(Adam(1, AdamConfig{.lr = 0.0f}), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::sac
