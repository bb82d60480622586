// Judging a soak from its recorded time series (judge.hpp), on hand-made series: a reaction in
// time with its recovery passes; a missing, late or wrong reaction fails; a FAULT nobody injected
// is listed as unplanned with its code; limit excesses are violations, except the spiked joint's
// reading while an encoder spike is injected.
#include "judge.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <mtrf/controller_status_t.hpp>

#include "mtrf/hw/protocol.hpp"
#include "mtrf/robot_description/loader.hpp"

namespace mtrf::soak {
namespace {

using C = controller_status_t;
constexpr int64_t kT0 = 1'700'000'000'000'000;  // an arbitrary wall clock origin [us]
constexpr int64_t bit(int code) {
  return int64_t{1} << code;
}

class Judge : public ::testing::Test {
 protected:
  void SetUp() override {
    d = robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/pincer_arm.yaml");
    // sim time s <-> wall kT0 + s (realtime), a SIM_STATE every 100 ms for 60 s.
    for (int i = 0; i <= 600; ++i) t.sim_clock.push_back({kT0 + i * 100'000, i * 0.1});
  }
  // Statuses every 10 ms from `from_s` to `to_s` (sim = wall seconds) in one mode.
  void status(double from_s, double to_s, int8_t mode, int64_t bits = 0, int64_t session = 0) {
    for (double s = from_s; s < to_s - 1e-9; s += 0.01) {
      const int64_t cyc = static_cast<int64_t>(std::llround(s * 1000));
      t.status.push_back(
          {kT0 + static_cast<int64_t>(std::llround(s * 1e6)), mode, bits, session, cyc, 0});
    }
  }
  void obs(double from_s, double to_s, bool valid) {
    for (double s = from_s; s < to_s - 1e-9; s += 0.1)
      t.obs.push_back({kT0 + static_cast<int64_t>(std::llround(s * 1e6)), valid});
  }
  robot::Description d;
  Timeline t;
};

TEST_F(Judge, BusOffFaultInTimeAndRecoveredInANewSessionIsOk) {
  status(0, 20.008, C::MODE_RUNNING, 0, 5);
  status(20.008, 21, C::MODE_FAULT, bit(10), 5);
  status(21, 21.5, C::MODE_IDLE);
  status(21.5, 30, C::MODE_RUNNING, 0, 6);
  const auto j = judge({{"bus_off", 20.0, 0.1, 0, "pincer"}}, d, t);
  ASSERT_EQ(j.faults.size(), 1U);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_NEAR(j.faults[0].reaction_ms, 8.0, 0.5);
  EXPECT_NEAR(j.faults[0].recovery_s, 1.5, 0.02);
  EXPECT_TRUE(j.unplanned.empty());
  EXPECT_EQ(j.sessions, 2);
}

TEST_F(Judge, NoFaultLateFaultWrongCodeOrNoRecoveryFail) {
  {
    Timeline saved = t;
    status(0, 30, C::MODE_RUNNING, 0, 5);
    const auto j = judge({{"motor_fault", 20.0, 0.2, 0, "elbow"}}, d, t);
    EXPECT_FALSE(j.faults[0].ok) << "no reaction at all";
    t = saved;
  }
  {
    Timeline saved = t;
    status(0, 20.2, C::MODE_RUNNING, 0, 5);  // 200 ms late for a same-cycle deadline
    status(20.2, 21, C::MODE_FAULT, bit(13), 5);
    status(21, 30, C::MODE_RUNNING, 0, 6);
    const auto j = judge({{"motor_fault", 20.0, 0.2, 0, "elbow"}}, d, t);
    EXPECT_FALSE(j.faults[0].ok) << j.faults[0].observed;
    EXPECT_NEAR(j.faults[0].reaction_ms, 200, 1);
    t = saved;
  }
  {
    Timeline saved = t;
    status(0, 20.01, C::MODE_RUNNING, 0, 5);
    status(20.01, 21, C::MODE_FAULT, bit(11), 5);  // deadline_miss, not the injected motor fault
    status(21, 30, C::MODE_RUNNING, 0, 6);
    const auto j = judge({{"motor_fault", 20.0, 0.2, 0, "elbow"}}, d, t);
    EXPECT_FALSE(j.faults[0].ok);
    ASSERT_EQ(j.unplanned.size(), 1U);
    EXPECT_EQ(j.unplanned[0].codes, bit(11));
    t = saved;
  }
  {
    status(0, 20.01, C::MODE_RUNNING, 0, 5);
    status(20.01, 30, C::MODE_FAULT, bit(13), 5);  // never reset
    const auto j = judge({{"motor_fault", 20.0, 0.2, 0, "elbow"}}, d, t);
    EXPECT_FALSE(j.faults[0].ok);
    EXPECT_FALSE(j.faults[0].recovered);
  }
}

TEST_F(Judge, UnplannedDeadlineMissIsListedWithItsCodeAndNotBlamedOnALaterFault) {
  status(0, 5, C::MODE_RUNNING, 0, 5);
  status(5, 6, C::MODE_FAULT, bit(11), 5);
  status(6, 6.2, C::MODE_IDLE);
  status(6.2, 20.005, C::MODE_RUNNING, 0, 6);
  status(20.005, 21, C::MODE_FAULT, bit(17), 6);
  status(21, 21.2, C::MODE_IDLE);
  status(21.2, 30, C::MODE_RUNNING, 0, 7);
  const auto j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  ASSERT_EQ(j.unplanned.size(), 1U);
  EXPECT_EQ(j.unplanned[0].codes, bit(11));
  EXPECT_EQ(j.unplanned[0].utime, kT0 + 5'000'000);
  EXPECT_TRUE(j.unplanned[0].recovered);
}

// The strict verdict: an unplanned FAULT must be back in RUNNING, in a newer session, within the
// recovery deadline (60 s); one that stays in FAULT fails, unless the run ended less than the
// deadline after it (there was no time to judge it).
TEST_F(Judge, AnUnplannedFaultMustBeBackInRunningWithinTheRecoveryDeadline) {
  status(0, 5, C::MODE_RUNNING, 0, 5);
  status(5, 6, C::MODE_FAULT, bit(10), 5);
  status(6, 6.2, C::MODE_IDLE);
  status(6.2, 70, C::MODE_RUNNING, 0, 6);
  auto j = judge({}, d, t);
  ASSERT_EQ(j.unplanned.size(), 1U);
  EXPECT_TRUE(j.unplanned[0].ok);
  EXPECT_NEAR(j.unplanned[0].recovery_s, 1.2, 0.02);

  t.status.clear();
  status(0, 5, C::MODE_RUNNING, 0, 5);
  status(5, 70, C::MODE_FAULT, bit(10), 5);  // never reset: 65 s in FAULT
  j = judge({}, d, t);
  ASSERT_EQ(j.unplanned.size(), 1U);
  EXPECT_FALSE(j.unplanned[0].recovered);
  EXPECT_FALSE(j.unplanned[0].ok);

  t.status.clear();
  status(0, 5, C::MODE_RUNNING, 0, 5);
  status(5, 6, C::MODE_FAULT, bit(10), 5);
  status(6, 70, C::MODE_IDLE);  // reset, but no new session within 60 s
  j = judge({}, d, t);
  ASSERT_EQ(j.unplanned.size(), 1U);
  EXPECT_FALSE(j.unplanned[0].ok);

  t.status.clear();
  status(0, 30, C::MODE_RUNNING, 0, 5);
  status(30, 40, C::MODE_FAULT, bit(10), 5);  // the run ends 10 s into it
  j = judge({}, d, t);
  ASSERT_EQ(j.unplanned.size(), 1U);
  EXPECT_FALSE(j.unplanned[0].recovered);
  EXPECT_TRUE(j.unplanned[0].ok);
}

TEST_F(Judge, RareFrameLossMustNotFaultOnMissingReplies) {
  status(0, 30, C::MODE_RUNNING, 0, 5);
  EXPECT_TRUE(judge({{"frame_drop", 20.0, 3.0, 0.02, "pincer"}}, d, t).faults[0].ok);
  Timeline bad = t;
  for (auto& s : bad.status)
    if (s.utime > kT0 + 21'000'000) s.mode = C::MODE_FAULT, s.fault_bits = bit(10);
  const auto j = judge({{"frame_drop", 20.0, 3.0, 0.02, "pincer"}}, d, bad);
  EXPECT_FALSE(j.faults[0].ok);
  EXPECT_TRUE(j.unplanned.empty()) << "the FAULT is the injected fault's, not unplanned";
}

// A reply_timeout in a frame_drop window that a stall explains (sim_bridge started a period 6 ms
// late, or the controller's deadline_miss with it) is not the drop's: the verdict stays right and
// the FAULT is listed as unplanned, with the stall. A 2 ms lateness (under the 3 ms that can hide
// 5 missing replies) explains nothing.
TEST_F(Judge, ReplyTimeoutInAStallDuringFrameLossIsUnplannedNotTheDrops) {
  status(0, 30, C::MODE_RUNNING, 0, 5);
  Timeline stalled = t;
  for (auto& s : stalled.status)
    if (s.utime > kT0 + 21'000'000) s.mode = C::MODE_FAULT, s.fault_bits = bit(10);
  for (auto& c : stalled.sim_clock)
    if (c.utime == kT0 + 21'100'000) c.late_s = 0.006;
  const auto j = judge({{"frame_drop", 20.0, 3.0, 0.02, "pincer"}}, d, stalled);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  ASSERT_EQ(j.unplanned.size(), 1U);
  EXPECT_NEAR(j.unplanned[0].sim_late_ms, 6.0, 1e-9);

  Timeline own = stalled;
  for (auto& c : own.sim_clock) c.late_s = 0;
  for (auto& s : own.status)
    if (s.mode == C::MODE_FAULT) s.fault_bits |= bit(11);
  EXPECT_TRUE(judge({{"frame_drop", 20.0, 3.0, 0.02, "pincer"}}, d, own).faults[0].ok);

  Timeline slight = stalled;
  for (auto& c : slight.sim_clock) c.late_s = std::min(c.late_s, 0.002);
  const auto k = judge({{"frame_drop", 20.0, 3.0, 0.02, "pincer"}}, d, slight);
  EXPECT_FALSE(k.faults[0].ok);
  EXPECT_TRUE(k.unplanned.empty());
}

TEST_F(Judge, MocapDropoutMustInvalidateTheObjectInTimeAndValidateItAfter) {
  status(0, 30, C::MODE_RUNNING, 0, 5);
  obs(0, 20.1, true);
  obs(20.1, 21.0, false);
  obs(21.0, 30, true);
  EXPECT_TRUE(judge({{"mocap_dropout", 20.0, 1.0, 0, ""}}, d, t).faults[0].ok);
  Timeline never = t;
  for (auto& o : never.obs) o.object_valid = true;
  EXPECT_FALSE(judge({{"mocap_dropout", 20.0, 1.0, 0, ""}}, d, never).faults[0].ok);
}

TEST_F(Judge, LimitExcessesAreViolationsExceptTheSpikedReading) {
  joint_state_t s{};
  s.utime = kT0 + 20'050'000;
  s.n_joints = 4;
  s.q = {0.0, 1.0, -0.5, 0.85};  // pincer opening 0.85 > 0.8 rad
  s.qd.assign(4, 0.0);
  s.tau = {6.5, 0.0, 0.0, 0.0};  // shoulder 6.5 > 6 N·m
  s.temperature.assign(4, 30.f);
  check_limits(s, d, t.excesses);
  ASSERT_EQ(t.excesses.size(), 2U);
  status(0, 30, C::MODE_RUNNING, 0, 5);
  EXPECT_EQ(judge({}, d, t).violations.size(), 2U);
  // The opening's reading during a spike injected on it is excused, the torque is not.
  const auto j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "pincer"}}, d, t);
  ASSERT_EQ(j.violations.size(), 1U);
  EXPECT_EQ(j.violations[0].quantity, "torque");
  s.q = {NAN, 1.0, -0.5, 0.4};
  s.tau.assign(4, 0.0);
  std::vector<LimitExcess> nan;
  check_limits(s, d, nan);
  EXPECT_EQ(nan.size(), 1U) << "a NaN position is outside every range";
  // A torque clamped at the shoulder's 6 N·m reads up to half a reply step above it: not an
  // excess; a full step above is.
  namespace p = hw::protocol;
  const double half_step =
      p::reply_torque_half_step_Nm(p::scale_class_for(6.0, d.joints[0].limits.velocity_rad_s));
  s.q = {0.0, 1.0, -0.5, 0.4};
  s.tau = {-(6.0 + half_step), 0.0, 0.0, 0.0};
  std::vector<LimitExcess> rounded;
  check_limits(s, d, rounded);
  EXPECT_TRUE(rounded.empty()) << "the reading of a clamped torque";
  s.tau[0] = 6.0 + 2 * half_step;
  check_limits(s, d, rounded);
  EXPECT_EQ(rounded.size(), 1U);
}

TEST_F(Judge, CyclesAndOverrunsAddUpOverControllerRestarts) {
  t.status.push_back({kT0 + 1, C::MODE_RUNNING, 0, 1, 1000, 2, 3});
  t.status.push_back({kT0 + 2, C::MODE_RUNNING, 0, 1, 5000, 7, 9});
  t.status.push_back({kT0 + 3, C::MODE_INIT, 0, 0, 10, 0, 0});  // restarted
  t.status.push_back({kT0 + 4, C::MODE_IDLE, 0, 0, 3000, 1, 4});
  const auto j = judge({}, d, t);
  EXPECT_EQ(j.cycles, 8000);
  EXPECT_EQ(j.overruns, 8);
  EXPECT_EQ(j.skipped_periods, 13);
  EXPECT_EQ(j.controller_restarts, 1);
}

TEST_F(Judge, AReactionFirstSeenAfterASecondsLongStatusGapCountsWhenNothingContradictsIt) {
  // Seen in a soak under load: no CTRL_STATUS from 19.5 s to 23.35 s, the first one after shows
  // the spike latched.
  status(0, 19.5, C::MODE_RUNNING, 0, 5);
  status(23.35, 24, C::MODE_FAULT, bit(17), 5);
  status(24, 24.2, C::MODE_IDLE);
  status(24.2, 30, C::MODE_RUNNING, 0, 6);
  const auto j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_TRUE(j.unplanned.empty());
}

TEST_F(Judge, AFaultInjectedAndOverDuringAnEarlierFaultIsMaskedNotMissed) {
  // An unplanned reply_timeout at 19.6 s, reset at 21 s: a 12 ms frame delay (20.0 s) came and
  // went while the controller was in FAULT: masked, ok once recovered.
  status(0, 19.6, C::MODE_RUNNING, 0, 5);
  status(19.6, 21, C::MODE_FAULT, bit(10), 5);
  status(21, 21.2, C::MODE_IDLE);
  status(21.2, 30, C::MODE_RUNNING, 0, 6);
  auto j = judge({{"frame_delay", 20.0, 0.2, 0.012, "fingers12"}}, d, t);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_TRUE(j.faults[0].masked);
  ASSERT_EQ(j.unplanned.size(), 1U);
  // An encoder spike in the same FAULT is no excuse: the check stays armed in FAULT, and the
  // spike not latched is missed; latched (encoder_spike joins the FAULT), it is right.
  j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_FALSE(j.faults[0].ok) << j.faults[0].observed;
  t.status.clear();
  status(0, 19.6, C::MODE_RUNNING, 0, 5);
  status(19.6, 20.0, C::MODE_FAULT, bit(10), 5);
  status(20.0, 21, C::MODE_FAULT, bit(10) | bit(17), 5);
  status(21, 21.2, C::MODE_IDLE);
  status(21.2, 30, C::MODE_RUNNING, 0, 6);
  j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  // Reset at 20.1 s, while the spike is still injected, and no encoder_spike after: missed.
  t.status.clear();
  status(0, 19.6, C::MODE_RUNNING, 0, 5);
  status(19.6, 20.1, C::MODE_FAULT, bit(10), 5);
  status(20.1, 20.3, C::MODE_IDLE);
  status(20.3, 30, C::MODE_RUNNING, 0, 6);
  j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_FALSE(j.faults[0].ok) << j.faults[0].observed;
}

TEST_F(Judge, SimTimeMapsToTheWallClockBetweenRecords) {
  EXPECT_EQ(wall_time_of(t.sim_clock, 12.345).value(), kT0 + 12'345'000);
  EXPECT_FALSE(wall_time_of(t.sim_clock, 99.0).has_value());
  // A record published late (sim_bridge descheduled before its publish) does not move the clock.
  t.sim_clock[120].utime += 200'000;
  EXPECT_EQ(wall_time_of(t.sim_clock, 12.0).value(), kT0 + 12'000'000);
}

TEST_F(Judge, AStalledStatusPublisherDoesNotMakeAReactionLateButAProvenLateOneIs) {
  // The comms thread stalls 220 ms: no status from 19.95 s, then statuses published in a burst
  // from 20.17 s, one a millisecond (as seen in a soak log), each reporting the cycle it read.
  // The encoder spike at 20.0 s faulted within a cycle, which no status contradicts.
  status(0, 19.95, C::MODE_RUNNING, 0, 5);
  for (int k = 0; k < 30; ++k) {
    const int64_t cycles = 20'170 + k;
    t.status.push_back({kT0 + 20'170'000 + k * 1'000, C::MODE_FAULT, bit(17), 5, cycles, 0});
  }
  status(20.2, 21, C::MODE_IDLE);
  status(21, 30, C::MODE_RUNNING, 0, 6);
  auto j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_EQ(j.faults[0].reaction_ms_at_least, 0.0) << "the last status before it is from 19.94 s";
  EXPECT_NEAR(j.faults[0].reaction_ms, 170, 1);
  // The same burst after a status at 20.1 s that still shows RUNNING without the fault: late.
  const auto burst = std::find_if(t.status.begin(), t.status.end(),
                                  [](const StatusSample& x) { return x.cycles == 20'170; });
  t.status.insert(burst, {kT0 + 20'100'000, C::MODE_RUNNING, 0, 5, 20'100, 0});
  j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_FALSE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_NEAR(j.faults[0].reaction_ms_at_least, 100, 1);
}

TEST_F(Judge, AStatusIsDatedByItsCyclesPlusTheDeadlinesTheControllerDropped) {
  // As above, but the RT thread dropped 50 deadlines before the burst (deadline_clock.hpp): a
  // status reporting 20 120 cycles and 50 dropped periods was made at 20.17 s, not 20.12 s.
  status(0, 19.95, C::MODE_RUNNING, 0, 5);
  for (int k = 0; k < 30; ++k) {
    const int64_t cycles = 20'120 + k;
    t.status.push_back({kT0 + 20'170'000 + k * 1'000, C::MODE_FAULT, bit(17), 5, cycles, 1, 50});
  }
  status(20.2, 21, C::MODE_IDLE);
  status(21, 30, C::MODE_RUNNING, 0, 6);
  const auto j = judge({{"encoder_spike", 20.0, 0.2, 0.1, "wrist"}}, d, t);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_NEAR(j.faults[0].reaction_ms, 170, 1);
}

}  // namespace
}  // namespace mtrf::soak
