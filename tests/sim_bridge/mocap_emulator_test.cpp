#include "mtrf/sim_bridge/mocap_emulator.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mtrf::sim {
namespace {

BodyPose at(double x) {
  BodyPose p;
  p.pos_m = {x, 0.1, 0.02};
  return p;
}

TEST(MocapEmulator, PublishesAfterTheLatencyInCaptureOrder) {
  MocapEmulator m({.noise_m = 0, .latency_s = 0.03, .dropout_probability = 0, .body_id = 0}, 1);
  for (int k = 0; k < 10; ++k) m.capture(at(k), 0.01 * k, 0);  // 100 Hz
  EXPECT_FALSE(m.due(0.029).has_value()) << "nothing before the 30 ms latency";
  const auto first = m.due(0.03);
  ASSERT_TRUE(first.has_value());
  EXPECT_DOUBLE_EQ(first->pos[0], 0.0);
  EXPECT_FALSE(m.due(0.03).has_value());
  const auto second = m.due(0.04);
  ASSERT_TRUE(second.has_value());
  EXPECT_DOUBLE_EQ(second->pos[0], 1.0);
  EXPECT_EQ(second->seq, first->seq + 1);
}

TEST(MocapEmulator, NoiseHasTheConfiguredStandardDeviation) {
  MocapEmulator m({.noise_m = 0.002, .latency_s = 0, .dropout_probability = 0, .body_id = 0}, 2);
  double sum = 0, sum2 = 0;
  constexpr int kN = 20000;
  for (int k = 0; k < kN; ++k) {
    m.capture(at(0.5), 0, 0);
    const double e = m.due(0)->pos[0] - 0.5;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / kN;
  EXPECT_NEAR(mean, 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(sum2 / kN - mean * mean), 0.002, 1e-4);
}

TEST(MocapEmulator, DropsTheConfiguredFractionOfSamples) {
  MocapEmulator m({.noise_m = 0, .latency_s = 0, .dropout_probability = 0.2, .body_id = 0}, 3);
  int lost = 0;
  constexpr int kN = 20000;
  for (int k = 0; k < kN; ++k) {
    m.capture(at(0.5), 0, 0);
    lost += m.due(0)->valid == 0 ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(lost) / kN, 0.2, 0.01);
}

TEST(MocapEmulator, RefusesImpossibleSettings) {
  EXPECT_THROW(
      MocapEmulator({.noise_m = -1, .latency_s = 0, .dropout_probability = 0, .body_id = 0}, 1),
      std::invalid_argument);
  EXPECT_THROW(
      MocapEmulator({.noise_m = 0, .latency_s = 0, .dropout_probability = 1.5, .body_id = 0}, 1),
      std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::sim
