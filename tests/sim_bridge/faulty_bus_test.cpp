#include "mtrf/sim_bridge/faulty_bus.hpp"

#include <gtest/gtest.h>

#include "mtrf/hw/loopback_bus.hpp"

namespace mtrf::sim {
namespace {

hw::Frame frame(uint32_t id, uint8_t byte) {
  hw::Frame f;
  f.can.can_id = id;
  f.can.len = 8;
  f.can.data[0] = byte;
  return f;
}

class FaultyBusTest : public ::testing::Test {
 protected:
  FaultyBusTest() : pair(hw::LoopbackBus::make_pair(256)), faulty(*pair.second, 7) {}
  int received() {
    int n = 0;
    hw::Frame f;
    while (faulty.receive_rt(f) == hw::RxResult::kFrame) ++n;
    return n;
  }
  std::pair<std::unique_ptr<hw::LoopbackBus>, std::unique_ptr<hw::LoopbackBus>> pair;
  FaultyBus faulty;
};

TEST_F(FaultyBusTest, PassesEverythingWithoutFaults) {
  for (int i = 0; i < 50; ++i) pair.first->send_rt(frame(0x80, static_cast<uint8_t>(i)));
  EXPECT_EQ(received(), 50);
}

TEST_F(FaultyBusTest, BusOffPassesNothingEitherWay) {
  faulty.set_faults({.bus_off = true});
  for (int i = 0; i < 10; ++i) pair.first->send_rt(frame(0x80, 1));
  EXPECT_EQ(received(), 0);
  faulty.send_rt(frame(0x180, 1));
  hw::Frame f;
  EXPECT_NE(pair.first->receive_rt(f), hw::RxResult::kFrame);
  EXPECT_EQ(faulty.dropped(), 11U);
}

TEST_F(FaultyBusTest, DropsAboutTheConfiguredFraction) {
  faulty.set_faults({.drop_probability = 0.3});
  for (int round = 0; round < 40; ++round) {
    for (int i = 0; i < 100; ++i) pair.first->send_rt(frame(0x80, 1));
    received();
  }
  EXPECT_NEAR(static_cast<double>(faulty.dropped()) / 4000.0, 0.3, 0.03);
}

TEST_F(FaultyBusTest, CorruptionFlipsExactlyOneBit) {
  faulty.set_faults({.corrupt_probability = 1.0});
  pair.first->send_rt(frame(0x80, 0));
  hw::Frame f;
  ASSERT_EQ(faulty.receive_rt(f), hw::RxResult::kFrame);
  int bits = 0;
  for (int i = 0; i < 8; ++i) bits += __builtin_popcount(f.can.data[i]);
  EXPECT_EQ(bits, 1);
}

TEST_F(FaultyBusTest, DelayedCommandsArriveOnlyWhenDue) {
  faulty.set_faults({.delay_s = 0.010});
  faulty.set_time(1.000);
  pair.first->send_rt(frame(0x80, 42));
  EXPECT_EQ(received(), 0);
  faulty.set_time(1.009);
  EXPECT_EQ(received(), 0);
  faulty.set_time(1.010);
  hw::Frame f;
  ASSERT_EQ(faulty.receive_rt(f), hw::RxResult::kFrame);
  EXPECT_EQ(f.can.data[0], 42);
}

}  // namespace
}  // namespace mtrf::sim
