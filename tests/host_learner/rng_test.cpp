#include "mtrf/sac/rng.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace mtrf::sac {
namespace {

TEST(Rng, SameSeedGivesTheSameSequenceAndOtherSeedsDiffer) {
  Rng a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= (x != c.next_u64());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, MatchesReferenceXoshiro256StarStarSeededBySplitmix64) {
  // Golden values (xoshiro256** with its state filled by splitmix64 from seed 0, the reference
  // seeding of Blackman & Vigna). A change here changes every seeded run and stored RNG state.
  Rng rng(0);
  EXPECT_EQ(rng.next_u64(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(rng.next_u64(), 0xbf6e1f784956452aULL);
  EXPECT_FLOAT_EQ(rng.normal(), -1.84589505f);
}

TEST(Rng, UniformStaysInRangeWithMeanOneHalf) {
  Rng rng(5);
  double sum = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const float u = rng.uniform();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    sum += u;
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.005);
}

TEST(Rng, NormalHasZeroMeanAndUnitVariance) {
  Rng rng(9);
  double sum = 0.0, sum_sq = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.normal();
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / kN, 1.0, 0.02);
}

TEST(Rng, BelowCoversEveryValueUniformly) {
  Rng rng(11);
  std::vector<int> counts(10, 0);
  constexpr int kN = 100000;
  for (int i = 0; i < kN; ++i) {
    const auto k = rng.below(10);
    ASSERT_LT(k, 10u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, kN / 10, kN / 100);
}

TEST(Rng, RestoredStateContinuesTheSameSequenceIncludingTheCachedNormal) {
  Rng rng(77);
  rng.normal();  // leaves a cached second normal
  const RngState saved = rng.state();
  const float n1 = rng.normal(), n2 = rng.normal();
  const auto u = rng.next_u64();
  Rng other(1);
  other.set_state(saved);
  EXPECT_EQ(other.normal(), n1);
  EXPECT_EQ(other.normal(), n2);
  EXPECT_EQ(other.next_u64(), u);
}

}  // namespace
}  // namespace mtrf::sac
