// Specification of the realtime loop's pacing (rt_controller/deadline_clock.hpp): on time, one
// deadline per period; after a late wake-up the deadlines it woke past are dropped, so the loop
// never runs cycles back to back (they would find no motor replies).
#include "mtrf/rt_controller/deadline_clock.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace mtrf::rt {
namespace {

constexpr int64_t kPeriodNs = 1'000'000;  // 1 kHz

TEST(DeadlineClock, OnTimeCyclesTakeConsecutiveDeadlines) {
  DeadlineClock clock(kPeriodNs);
  DeadlineClock::Tick previous = clock.wait_rt();
  for (int i = 0; i < 20; ++i) {
    const DeadlineClock::Tick t = clock.wait_rt();
    EXPECT_GE(t.wake_ns, t.deadline_ns);
    // A busy machine may wake a cycle late; then its drop is what the next test states.
    EXPECT_EQ(t.deadline_ns - previous.deadline_ns, (previous.skipped_periods + 1) * kPeriodNs);
    previous = t;
  }
}

TEST(DeadlineClock, ALateWakeUpDropsTheDeadlinesItWokePastInsteadOfRunningThemBackToBack) {
  DeadlineClock clock(kPeriodNs);
  const DeadlineClock::Tick first = clock.wait_rt();
  // Stall 3.5 periods: the next deadline and at least two after it pass meanwhile.
  std::this_thread::sleep_for(std::chrono::microseconds(3500));
  const DeadlineClock::Tick late = clock.wait_rt();
  // It runs at once, reported late (under load `first` may itself have woken past some).
  EXPECT_EQ(late.deadline_ns, first.deadline_ns + (first.skipped_periods + 1) * kPeriodNs);
  EXPECT_GE(late.latency_ns(), 2'500'000);
  EXPECT_GE(late.skipped_periods, 2);
  // The next cycle sleeps to the first boundary after the late wake-up, on the old grid.
  const DeadlineClock::Tick next = clock.wait_rt();
  EXPECT_GT(next.deadline_ns, late.wake_ns);
  EXPECT_LE(next.deadline_ns - late.wake_ns, kPeriodNs);
  EXPECT_EQ(next.deadline_ns - late.deadline_ns, (late.skipped_periods + 1) * kPeriodNs);
  EXPECT_GE(next.wake_ns, next.deadline_ns);
}

// A cycle may use its whole period: it overruns only when it ends after the next deadline.
TEST(DeadlineClock, ACycleOverrunsWhenItEndsAfterTheDeadlineFollowingItsOwn) {
  const DeadlineClock clock(kPeriodNs);
  const DeadlineClock::Tick t{5'000'000, 5'000'200, 0};
  EXPECT_EQ(clock.overrun_ns(t, 5'900'000), -100'000);  // inside its period
  EXPECT_EQ(clock.overrun_ns(t, 6'000'000), 0);         // on the next deadline: not late
  EXPECT_EQ(clock.overrun_ns(t, 6'000'250), 250);
}

}  // namespace
}  // namespace mtrf::rt
