// Specifies hw/src/budget.cpp: worst-case frame lengths and the 70 % refusal.
#include "mtrf/hw/budget.hpp"

#include <gtest/gtest.h>

#include "mtrf/hw/reference_layout.hpp"

namespace mtrf::hw {
namespace {

TEST(Budget, ClassicEightByteFrameIs135BitsWorstCase) {
  // 111 bits unstuffed + 24 stuff bits: the ~135 us at 1 Mbit/s of docs/design.md §7.
  const FrameBits b = worst_case_frame_bits(false, false, false, 8);
  EXPECT_EQ(b.nominal_bits, 135u);
  EXPECT_EQ(b.data_bits, 0u);
  EXPECT_DOUBLE_EQ(frame_time_us(b, 1'000'000, 1'000'000), 135.0);
  EXPECT_EQ(worst_case_frame_bits(false, false, false, 0).nominal_bits, 55u);
  EXPECT_EQ(worst_case_frame_bits(false, false, true, 8).nominal_bits, 160u);
}

TEST(Budget, FdFrameUsesCrc21AboveSixteenBytesAndDataRateAfterBrs) {
  const FrameBits b16 = worst_case_frame_bits(true, true, false, 16);
  const FrameBits b20 = worst_case_frame_bits(true, true, false, 20);
  // 4 more bytes (32 bits + 8 stuff) and CRC-21 (+4 bits, +1 fixed stuff bit).
  EXPECT_EQ(b20.data_bits - b16.data_bits, 32u + 8u + 4u + 1u);
  EXPECT_EQ(b16.nominal_bits, b20.nominal_bits);
  const FrameBits b64 = worst_case_frame_bits(true, true, false, 64);
  EXPECT_EQ(b64.nominal_bits, 33u);  // 17 arbitration + 4 stuff + 12 ACK/EOF/IFS
  EXPECT_EQ(b64.data_bits, 679u);
  EXPECT_NEAR(frame_time_us(b64, 1'000'000, 5'000'000), 33.0 + 679.0 / 5.0, 1e-9);
  // Without BRS every bit runs at the nominal rate.
  const FrameBits slow = worst_case_frame_bits(true, false, false, 64);
  EXPECT_EQ(slow.nominal_bits, 33u + 679u);
  EXPECT_EQ(slow.data_bits, 0u);
}

TEST(Budget, DefaultThreeBusFdLayoutPassesBelowSeventyPercent) {
  const BudgetReport r = budget(reference_fd_layout(), 1000);
  EXPECT_TRUE(r.ok) << r.refusal;
  ASSERT_EQ(r.buses.size(), 3u);
  for (const BusBudget& b : r.buses) {
    EXPECT_EQ(b.frames_per_cycle, 2u) << b.bus;
    EXPECT_LT(b.load, 0.70) << b.bus;
    EXPECT_GT(b.load, 0.30) << b.bus;  // 2 x 64-byte frames ~ 338 us of 1000 us
  }
  EXPECT_TRUE(r.refusal.empty());
  const std::string table = format_budget_table(r);
  EXPECT_NE(table.find("fingers34"), std::string::npos);
  EXPECT_NE(table.find("verdict: ok"), std::string::npos);
}

TEST(Budget, TwentyThreeJointsOnOneClassicBusAtOneKilohertzAreRefused) {
  const BudgetReport r = budget(reference_single_classic_layout(), 1000);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.buses.size(), 1u);
  EXPECT_EQ(r.buses[0].frames_per_cycle, 46u);
  EXPECT_GT(r.buses[0].load, 6.0);  // 46 x 135 us = 6.21 ms per 1 ms cycle
  // The message names the bus, its load and what to change.
  EXPECT_NE(r.refusal.find("bus 'all'"), std::string::npos) << r.refusal;
  EXPECT_NE(r.refusal.find("621.0 %"), std::string::npos) << r.refusal;
  EXPECT_NE(r.refusal.find("can_fd"), std::string::npos) << r.refusal;
  EXPECT_NE(r.refusal.find("control_hz"), std::string::npos) << r.refusal;
  EXPECT_NE(format_budget_table(r).find("REFUSED"), std::string::npos);
}

TEST(Budget, ThreeClassicJointsFitAtTwoHundredHzButNotAtOneKilohertzWithSeventyPercent) {
  std::vector<JointNode> j = {{"a", "c", 1}, {"b", "c", 2}, {"d", "c", 3}};
  const Layout L = make_layout({{"c", "can0", BusKind::kClassic, 1'000'000, 0}}, j);
  EXPECT_FALSE(budget(L, 1000).ok);  // 6 x 135 us = 81 %
  EXPECT_TRUE(budget(L, 1000, 0.85).ok);
  EXPECT_TRUE(budget(L, 200).ok);
}

TEST(Budget, InvalidRateOrLimitThrows) {
  const Layout L = reference_fd_layout();
  EXPECT_THROW(budget(L, 0), std::invalid_argument);
  EXPECT_THROW(budget(L, 1000, 0.0), std::invalid_argument);
  EXPECT_THROW(budget(L, 1000, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::hw
