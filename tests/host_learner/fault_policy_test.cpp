// The host's fault policy (fault_policy.hpp, docs/safety.md "The host's fault policy"): which
// FAULTs the host resets by itself, which it never resets, the budget and the back-off.

#include "mtrf/host/fault_policy.hpp"

#include <string>

#include <gtest/gtest.h>

#include "mtrf/host/task_family.hpp"
#include "mtrf/hw/protocol.hpp"
#include "mtrf/msg/safety_event.hpp"

namespace mtrf::host {
namespace {

using E = safety_event_t;
using Clock = FaultPolicy::Clock;
using namespace std::chrono_literals;

int64_t bit(int16_t code) {
  return int64_t{1} << code;
}

FaultPolicy shipped() {
  return FaultPolicy::load(std::string(MTRF_SOURCE_DIR) + "/host_learner/config/fault_policy.yaml");
}

std::string load_error(const std::string& yaml) {
  try {
    FaultPolicy::from_string(yaml, "policy.yaml");
  } catch (const FamilyError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultPolicy, TheShippedPolicyResetsCommsTimingWorkspaceAndVelocityFaultsTogether) {
  const FaultPolicy p = shipped();
  for (int16_t code :
       {E::CODE_WORKSPACE, E::CODE_VELOCITY_LIMIT, E::CODE_REPLY_TIMEOUT, E::CODE_DEADLINE_MISS}) {
    EXPECT_TRUE(p.judge(bit(code), 0).reset) << msg::safety_code_name(code);
  }
  EXPECT_TRUE(p.judge(bit(E::CODE_WORKSPACE) | bit(E::CODE_REPLY_TIMEOUT), 0).reset);
}

TEST(FaultPolicy, AnEstopIsNeverResetByTheHostAndTheVerdictSaysWhatAPersonMustDo) {
  const FaultPolicy p = shipped();
  const FaultVerdict v = p.judge(bit(E::CODE_ESTOP) | bit(E::CODE_WORKSPACE), 0);
  EXPECT_FALSE(v.reset);
  EXPECT_NE(v.why.find("estop: release the e-stop"), std::string::npos) << v.why;
  for (int16_t code :
       {E::CODE_TEMPERATURE, E::CODE_ENCODER_SPIKE, E::CODE_BUS_OFF, E::CODE_POSITION_HARD_LIMIT}) {
    EXPECT_FALSE(p.judge(bit(code), 0).reset) << msg::safety_code_name(code);
  }
}

TEST(FaultPolicy, AMotorFaultIsResetOnlyWhenItsMotorsReportedACommandTimeoutOrAnOutputStageOff) {
  const FaultPolicy p = shipped();
  const int64_t bits = bit(E::CODE_MOTOR_FAULT) | bit(E::CODE_REPLY_TIMEOUT);
  EXPECT_TRUE(p.judge(bits, hw::protocol::fault::kCommandTimeout).reset);
  EXPECT_TRUE(p.judge(bits, hw::protocol::fault::kDisabled).reset);
  const FaultVerdict driver =
      p.judge(bits, hw::protocol::fault::kCommandTimeout | hw::protocol::fault::kDriverFault);
  EXPECT_FALSE(driver.reset);
  EXPECT_NE(driver.why.find("motor_fault"), std::string::npos) << driver.why;
  EXPECT_FALSE(p.judge(bit(E::CODE_MOTOR_FAULT), hw::protocol::fault::kEncoderFault).reset);
}

TEST(FaultPolicy, APersonsCodeInTheResetListIsRefusedNamingFileKeyAndValue) {
  const std::string base = "budget: {resets: 3, window_s: 60}\nbackoff: {first_s: 1, max_s: 8}\n";
  const std::string error = load_error("reset_codes: [workspace, estop]\n" + base);
  EXPECT_NE(error.find("policy.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find("reset_codes"), std::string::npos) << error;
  EXPECT_NE(error.find("estop"), std::string::npos) << error;
  EXPECT_NE(load_error("reset_codes: [workspace, no_such_code]\n" + base).find("no_such_code"),
            std::string::npos);
  EXPECT_NE(load_error("reset_codes: [workspace]\nbudget: {resets: 3, window_s: 60}\n"
                       "backoff: {first_s: 9, max_s: 8}\n")
                .find("backoff.max_s"),
            std::string::npos);
  EXPECT_NE(load_error("reset_codes: [workspace]\nbudgett: 1\n" + base).find("budgett"),
            std::string::npos);
  // The soak's file plays the operator: it may list them.
  EXPECT_TRUE(FaultPolicy::from_string("simulated_operator: true\nreset_codes: [estop]\n" + base,
                                       "soak.yaml")
                  .judge(bit(E::CODE_ESTOP), 0)
                  .reset);
}

TEST(FaultPolicy, TheBudgetStopsTheResetAfterItsCountWithinTheWindowAndRefillsAfterIt) {
  FaultPolicy p = FaultPolicy::from_string(
      "reset_codes: [workspace]\nbudget: {resets: 3, window_s: 60}\n"
      "backoff: {first_s: 1, max_s: 5}\n",
      "policy.yaml");
  const Clock::time_point t0 = Clock::now();
  EXPECT_EQ(p.delay(t0), 1000ms);
  ASSERT_TRUE(p.spend(t0));
  EXPECT_EQ(p.delay(t0 + 1s), 2000ms) << "doubled for the reset within the window";
  ASSERT_TRUE(p.spend(t0 + 10s));
  EXPECT_EQ(p.delay(t0 + 11s), 4000ms);
  ASSERT_TRUE(p.spend(t0 + 20s));
  EXPECT_EQ(p.delay(t0 + 21s), 5000ms) << "capped at max_s";
  EXPECT_FALSE(p.spend(t0 + 30s)) << "the fourth reset within 60 s";
  EXPECT_TRUE(p.spend(t0 + 61s)) << "the first reset has left the window";
  EXPECT_FALSE(FaultPolicy::stop_always().judge(bit(E::CODE_WORKSPACE), 0).reset);
}

TEST(FaultPolicy, ItsMotorBitsAreTheProtocols) {
  // fault_policy.cpp names them without depending on hw: docs/can_protocol.md §7.
  EXPECT_EQ(hw::protocol::fault::kCommandTimeout, 1u << 3);
  EXPECT_EQ(hw::protocol::fault::kDisabled, 1u << 7);
}

}  // namespace
}  // namespace mtrf::host

namespace mtrf::host {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// A controller slower than the wall clock (lockstep on a loaded machine: 1 cycle per 10 ms of
// wall time) is given 2 s of its own time, 20 s of wall time; one at wall speed, 2 s.
TEST(ResetDeadline, CountsControllerTimeNotWallTime) {
  const auto t0 = ResetDeadline::Clock::now();
  ResetDeadline slow(seconds(2), 1000, t0), fast(seconds(2), 1000, t0);
  int slow_passed_ms = -1, fast_passed_ms = -1;
  for (int ms = 0; ms <= 30'000 && slow_passed_ms < 0; ms += 10) {
    const auto t = t0 + milliseconds(ms);
    slow.observe(100'000 + ms / 10, t);
    fast.observe(500'000 + ms, t);
    if (slow_passed_ms < 0 && slow.passed(t)) slow_passed_ms = ms;
    if (fast_passed_ms < 0 && fast.passed(t)) fast_passed_ms = ms;
  }
  EXPECT_EQ(fast_passed_ms, 2010);
  EXPECT_EQ(slow_passed_ms, 20'010);
}

// A controller that stops reporting (or never reported) is given the same time in wall time
// from its last new count; one that restarts (its count goes back to 0) is counted anew.
TEST(ResetDeadline, ASilentControllerIsGivenWallTimeAndARestartedOneIsCountedAnew) {
  const auto t0 = ResetDeadline::Clock::now();
  ResetDeadline never(seconds(2), 1000, t0);
  EXPECT_FALSE(never.passed(t0 + milliseconds(2000)));
  EXPECT_TRUE(never.passed(t0 + milliseconds(2001)));

  ResetDeadline silent(seconds(2), 1000, t0);
  silent.observe(7000, t0 + milliseconds(500));
  silent.observe(7000, t0 + milliseconds(1500));  // the same status again: nothing new
  EXPECT_FALSE(silent.passed(t0 + milliseconds(2500)));
  EXPECT_TRUE(silent.passed(t0 + milliseconds(2501)));

  ResetDeadline restarted(seconds(2), 1000, t0);
  restarted.observe(9000, t0);
  restarted.observe(10'500, t0 + milliseconds(1500));
  restarted.observe(10, t0 + milliseconds(1600));  // a new controller process
  restarted.observe(1500, t0 + milliseconds(3100));
  EXPECT_FALSE(restarted.passed(t0 + milliseconds(3100)));
  restarted.observe(2011, t0 + milliseconds(3611));
  EXPECT_TRUE(restarted.passed(t0 + milliseconds(3611)));
}

}  // namespace
}  // namespace mtrf::host
