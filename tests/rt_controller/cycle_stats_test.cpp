#include "mtrf/rt_controller/cycle_stats.hpp"

#include <gtest/gtest.h>

namespace mtrf::rt {
namespace {

TEST(Histogram, ReportsMeanP99AndMaxOfKnownSamples) {
  Histogram h;
  for (int i = 0; i < 990; ++i) h.add(10.2F);
  for (int i = 0; i < 10; ++i) h.add(500.0F);
  const Summary s = h.summary();
  EXPECT_NEAR(s.mean_us, (990 * 10.2 + 10 * 500.0) / 1000.0, 1e-3);
  EXPECT_FLOAT_EQ(s.p99_us, 11.0F) << "99 % of samples are below the 11 µs bin edge";
  EXPECT_FLOAT_EQ(s.max_us, 500.0F);
}

TEST(Histogram, P99FollowsTheTailWhenMoreThanOnePercentIsSlow) {
  Histogram h;
  for (int i = 0; i < 980; ++i) h.add(10.0F);
  for (int i = 0; i < 20; ++i) h.add(300.5F);
  EXPECT_FLOAT_EQ(h.summary().p99_us, 300.5F);  // capped at the max inside the bin
}

TEST(Histogram, KeepsSamplesAboveTheRangeInTheOverflowBin) {
  Histogram h;
  h.add(25'000.0F);
  EXPECT_FLOAT_EQ(h.summary().max_us, 25'000.0F);
  EXPECT_FLOAT_EQ(h.summary().p99_us, 25'000.0F);
}

TEST(Histogram, IgnoresNonFiniteAndNegativeSamplesAsZero) {
  Histogram h;
  h.add(-5.0F);
  h.add(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(h.count(), 2);
  EXPECT_FLOAT_EQ(h.summary().max_us, 0.0F);
}

TEST(CycleStats, IntervalsResetHistogramsButNotTotals) {
  CycleStats stats;
  for (int i = 0; i < 100; ++i) stats.add({i, 1000.0F, 20.0F, 8.0F, i == 50});
  EXPECT_EQ(stats.interval_cycles(), 100);
  EXPECT_FLOAT_EQ(stats.compute().max_us, 8.0F);
  stats.start_interval();
  EXPECT_EQ(stats.interval_cycles(), 0);
  EXPECT_EQ(stats.cycles(), 100);
  EXPECT_EQ(stats.overruns(), 1);
}

}  // namespace
}  // namespace mtrf::rt
