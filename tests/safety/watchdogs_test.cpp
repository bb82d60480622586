#include "mtrf/safety/watchdogs.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace mtrf::safety {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(ActionWatchdog, IsFreshUntilHoldTimeoutThenStaleThenLost) {
  ActionWatchdog w(200 * kMs, 2000 * kMs);
  EXPECT_EQ(w.check_rt(10'000 * kMs), ActionAge::Fresh) << "not armed before a session";
  EXPECT_EQ(w.age_ns(0), -1);
  w.arm_rt(1000 * kMs);
  EXPECT_EQ(w.check_rt(1199 * kMs), ActionAge::Fresh);
  EXPECT_EQ(w.check_rt(1200 * kMs), ActionAge::Stale);
  w.on_valid_action_rt(1250 * kMs);
  EXPECT_EQ(w.check_rt(1449 * kMs), ActionAge::Fresh);
  EXPECT_EQ(w.check_rt(3249 * kMs), ActionAge::Stale);
  EXPECT_EQ(w.check_rt(3250 * kMs), ActionAge::Lost);
  EXPECT_EQ(w.age_ns(3250 * kMs), 2000 * kMs);
}

TEST(ActionWatchdog, RefusesInconsistentTimeouts) {
  EXPECT_THROW(ActionWatchdog(0, 10), std::invalid_argument);
  EXPECT_THROW(ActionWatchdog(200, 200), std::invalid_argument);
}

TEST(ReplyWatchdog, FaultsOnTheFifthConsecutiveMissingReply) {
  ReplyWatchdog w(3, 5);
  std::vector<bool> all_ok(3, true);
  bool replied[3] = {true, false, true};
  Event fault;
  for (int cycle = 1; cycle <= 4; ++cycle) EXPECT_EQ(w.on_cycle_rt(replied, fault), -1) << cycle;
  EXPECT_EQ(w.worst_joint(), 1);
  EXPECT_EQ(w.on_cycle_rt(replied, fault), 1);
  EXPECT_EQ(fault.code, FaultCode::ReplyTimeout);
  EXPECT_EQ(fault.joint, 1);
  EXPECT_EQ(fault.measured, 5);
  EXPECT_EQ(fault.limit, 5);
}

TEST(ReplyWatchdog, AReplyResetsTheCount) {
  ReplyWatchdog w(1, 5);
  bool missing[1] = {false};
  bool ok[1] = {true};
  Event fault;
  for (int i = 0; i < 100; ++i) {
    for (int k = 0; k < 4; ++k) ASSERT_EQ(w.on_cycle_rt(missing, fault), -1);
    ASSERT_EQ(w.on_cycle_rt(ok, fault), -1);  // intermittent loss below the limit never faults
  }
  EXPECT_EQ(w.missing_cycles(0), 0);
}

TEST(DeadlineMonitor, FaultsOnTheTwentiethConsecutiveOverrun) {
  DeadlineMonitor d(1 * kMs, 20, 5);
  Event fault;
  for (int i = 1; i < 20; ++i) ASSERT_FALSE(d.on_cycle_rt(100'000, fault)) << i;
  EXPECT_TRUE(d.on_cycle_rt(100'000, fault));
  EXPECT_EQ(fault.code, FaultCode::DeadlineMiss);
  EXPECT_EQ(fault.measured, 20);
  EXPECT_EQ(d.overruns(), 20);
}

TEST(DeadlineMonitor, OnTimeCyclesBreakTheRun) {
  DeadlineMonitor d(1 * kMs, 20, 5);
  Event fault;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_FALSE(d.on_cycle_rt(i % 19 == 18 ? 0 : 100'000, fault)) << i;
  }
}

TEST(DeadlineMonitor, FaultsOnOneOverrunLongerThanFivePeriods) {
  DeadlineMonitor d(1 * kMs, 20, 5);
  Event fault;
  EXPECT_FALSE(d.on_cycle_rt(5 * kMs, fault)) << "exactly 5 periods late is tolerated";
  EXPECT_TRUE(d.on_cycle_rt(5 * kMs + 1, fault));
  EXPECT_DOUBLE_EQ(fault.limit, 5.0);  // ms
}

TEST(MocapWatchdog, IsFreshOnlyWithinTheStaleTime) {
  MocapWatchdog w(50 * kMs);
  EXPECT_FALSE(w.fresh_rt(0)) << "never seen";
  EXPECT_EQ(w.age_ns(0), -1);
  w.on_sample_rt(100 * kMs);
  EXPECT_TRUE(w.fresh_rt(149 * kMs));
  EXPECT_FALSE(w.fresh_rt(150 * kMs));
}

}  // namespace
}  // namespace mtrf::safety
