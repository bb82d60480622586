#include "mtrf/safety/limits.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace mtrf::safety {
namespace {

JointLimits arm_like() {
  JointLimits l;
  l.position_min_rad = -3.0;
  l.position_max_rad = 2.0;
  l.soft_margin_rad = 0.1;
  l.velocity_rad_s = 2.0;
  l.torque_Nm = 40.0;
  l.torque_rate_Nm_s = 400.0;
  l.temperature_max_C = 80.0;
  return l;
}

constexpr double kDt = 0.001;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SoftLimits, ClampsTargetsInsideTheMarginAndReportsStartAndEndOnce) {
  SoftLimits soft({arm_like(), arm_like()});
  EventList events;
  double q[2] = {1.95, 0.0};
  EXPECT_EQ(soft.clamp_rt(q, Mode::Running, events), 1);
  EXPECT_DOUBLE_EQ(q[0], 1.9);
  EXPECT_DOUBLE_EQ(q[1], 0.0);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].code, FaultCode::PositionSoftLimit);
  EXPECT_EQ(events[0].reaction, Reaction::Clamp);
  EXPECT_TRUE(events[0].active);
  EXPECT_DOUBLE_EQ(events[0].measured, 1.95);
  EXPECT_DOUBLE_EQ(events[0].limit, 1.9);
  double again[2] = {5.0, 0.0};
  soft.clamp_rt(again, Mode::Running, events);
  EXPECT_EQ(events.size(), 1U) << "a clamp that stays active is reported once";
  double inside[2] = {0.0, 0.0};
  soft.clamp_rt(inside, Mode::Running, events);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_FALSE(events[1].active);
}

TEST(SoftLimits, RefusesAnySetOfTargetsContainingANonFiniteValue) {
  SoftLimits soft({arm_like(), arm_like()});
  EventList events;
  double q[2] = {5.0, kNaN};
  EXPECT_EQ(soft.clamp_rt(q, Mode::Running, events), -1);
  EXPECT_DOUBLE_EQ(q[0], 5.0) << "nothing is changed: the caller keeps its previous targets";
  EXPECT_EQ(events.size(), 0U);
}

TEST(HardLimitMonitor, FaultsOnPositionVelocityTemperatureAndNaN) {
  HardLimitMonitor hard({arm_like()}, LimitRules{}, kDt);
  Event fault;
  double q = 0.0, qd = 0.0, temp = 40.0;
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 0U);

  q = 2.0001;
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 1U);
  EXPECT_EQ(fault.code, FaultCode::PositionHardLimit);
  EXPECT_DOUBLE_EQ(fault.limit, 2.0);

  hard.reset_history_rt();
  q = 0.0;
  qd = -3.01;  // 1.5 x 2 rad/s
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 1U);
  EXPECT_EQ(fault.code, FaultCode::VelocityLimit);
  EXPECT_DOUBLE_EQ(fault.limit, 3.0);

  qd = 0.0;
  temp = 80.5;
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 1U);
  EXPECT_EQ(fault.code, FaultCode::Temperature);

  temp = 40.0;
  q = kNaN;
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 1U);
  EXPECT_EQ(fault.code, FaultCode::PositionHardLimit);
  hard.reset_history_rt();
  q = 0.0;
  qd = kNaN;
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 1U);
  EXPECT_EQ(fault.code, FaultCode::VelocityLimit);
}

TEST(HardLimitMonitor, FaultsOnAnEncoderSpikeButNotOnFastMotion) {
  HardLimitMonitor hard({arm_like()}, LimitRules{}, kDt);
  Event fault;
  double q = 0.0, qd = 0.0, temp = 40.0;
  // Moving at the velocity limit for 1 s never trips the spike rule.
  for (int k = 0; k < 1000; ++k) {
    q = -1.0 + 2.0 * kDt * k;
    qd = 2.0;
    ASSERT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 0U) << k;
  }
  q += 0.05;  // 25x the per-cycle travel at full speed
  EXPECT_EQ(hard.check_rt(&q, &qd, &temp, {&fault, 1}), 1U);
  EXPECT_EQ(fault.code, FaultCode::EncoderSpike);
  EXPECT_NEAR(fault.measured, 0.05, 1e-9);
  EXPECT_NEAR(fault.limit, 2.0 * kDt * 10.0, 1e-12);
}

// Three joints; in one cycle joint 0 and joint 2 jump (a teleport, or one corrupted frame per
// joint) and joint 1 moves within its step. Both jumps are reported, each with its own joint.
TEST(HardLimitMonitor, NamesEveryJointOutsideItsLimitsInOneCycle) {
  HardLimitMonitor hard({arm_like(), arm_like(), arm_like()}, LimitRules{}, kDt);
  Event faults[3];
  double q[3] = {0.0, 0.0, 0.0}, qd[3] = {0.0, 0.0, 0.0}, temp[3] = {40.0, 40.0, 40.0};
  ASSERT_EQ(hard.check_rt(q, qd, temp, faults), 0U);
  q[0] = 0.3;
  q[1] = 0.001;
  q[2] = -0.2;
  ASSERT_EQ(hard.check_rt(q, qd, temp, faults), 2U);
  EXPECT_EQ(faults[0].code, FaultCode::EncoderSpike);
  EXPECT_EQ(faults[0].joint, 0);
  EXPECT_NEAR(faults[0].measured, 0.3, 1e-12);
  EXPECT_EQ(faults[1].code, FaultCode::EncoderSpike);
  EXPECT_EQ(faults[1].joint, 2);
  EXPECT_NEAR(faults[1].measured, -0.2, 1e-12);
  // Room for one: the first is written, none past the end.
  q[0] = 0.6;
  q[2] = -0.4;
  EXPECT_EQ(hard.check_rt(q, qd, temp, {faults, 1}), 1U);
  EXPECT_EQ(faults[0].joint, 0);
}

TEST(TorqueLimiter, NeverExceedsTorqueOrTorqueRateOnRandomCommands) {
  const JointLimits l = arm_like();
  TorqueLimiter limiter({l}, kDt);
  EventList events;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  double previous = 0.0;
  for (int k = 0; k < 20000; ++k) {
    events.clear_rt();
    double tau = k % 1000 == 0 ? kNaN : u(rng);
    limiter.clamp_rt(&tau, Mode::Running, events);
    ASSERT_TRUE(std::isfinite(tau));
    ASSERT_LE(std::abs(tau), l.torque_Nm);
    ASSERT_LE(std::abs(tau - previous), l.torque_rate_Nm_s * kDt * (1 + 1e-12));
    previous = tau;
  }
}

TEST(TorqueLimiter, PassesSmallSmoothTorquesUnchanged) {
  TorqueLimiter limiter({arm_like()}, kDt);
  EventList events;
  for (int k = 0; k < 1000; ++k) {
    const double wanted = 10.0 * std::sin(2 * M_PI * k * kDt);  // 63 N·m/s peak rate < 400
    double tau = wanted;
    limiter.clamp_rt(&tau, Mode::Running, events);
    ASSERT_DOUBLE_EQ(tau, wanted);
  }
  EXPECT_EQ(events.size(), 0U);
}

TEST(WorkspaceBox, ClampsTargetsAndDetectsMeasuredExcursions) {
  WorkspaceBox box({0.4, -0.4, 0.08}, {0.95, 0.4, 0.7});
  double p[3] = {1.2, 0.0, 0.05};
  EXPECT_TRUE(box.clamp_rt(p));
  EXPECT_DOUBLE_EQ(p[0], 0.95);
  EXPECT_DOUBLE_EQ(p[2], 0.08);
  double inside[3] = {0.5, 0.1, 0.3};
  EXPECT_FALSE(box.clamp_rt(inside));
  double measured[3] = {0.96, 0.0, 0.3};
  EXPECT_FALSE(box.contains_rt(measured, 0.0));
  EXPECT_TRUE(box.contains_rt(measured, 0.02));
  double nan_target[3] = {kNaN, 0.0, 0.3};
  EXPECT_TRUE(box.clamp_rt(nan_target));
  EXPECT_TRUE(std::isfinite(nan_target[0]));
}

TEST(CheckLimits, NamesTheJointAndTheBrokenRule) {
  JointLimits bad = arm_like();
  bad.torque_Nm = -1;
  try {
    check_limits({arm_like(), bad});
    FAIL() << "accepted a negative torque limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "joint 1: torque limit must be > 0");
  }
  JointLimits inverted = arm_like();
  inverted.position_min_rad = 3.0;
  EXPECT_THROW(check_limits({inverted}), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::safety
