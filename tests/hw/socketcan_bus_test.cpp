// Specifies hw/src/socketcan_bus.cpp. Tests that need a kernel CAN stack use vcan0 (or
// $MTRF_VCAN) and skip, stating why, where it is missing. The error-state logic runs everywhere.
#include "mtrf/hw/socketcan_bus.hpp"

#include <chrono>
#include <cstdlib>
#include <linux/can/error.h>
#include <thread>

#include <gtest/gtest.h>

namespace mtrf::hw {
namespace {

using namespace std::chrono_literals;

std::string vcan_name() {
  const char* e = std::getenv("MTRF_VCAN");
  return e != nullptr ? e : "vcan0";
}

// Opens a bus on the test's vcan, or skips with the reason.
#define OPEN_OR_SKIP(var, opts)                                        \
  std::unique_ptr<SocketCanBus> var;                                   \
  do {                                                                 \
    std::string why;                                                   \
    if (!SocketCanBus::kernel_supports_can(&why)) GTEST_SKIP() << why; \
    try {                                                              \
      var = std::make_unique<SocketCanBus>(opts);                      \
    } catch (const SocketCanUnavailable& e) {                          \
      GTEST_SKIP() << e.what();                                        \
    }                                                                  \
  } while (0)

Frame error_frame(canid_t cls, std::uint8_t ctrl = 0) {
  Frame f;
  f.can.can_id = CAN_ERR_FLAG | cls;
  f.can.len = CAN_ERR_DLC;
  f.can.data[1] = ctrl;
  return f;
}

TEST(SocketCanBusState, ErrorFramesDriveActivePassiveBusOffAndRecovery) {
  BusState s = BusState::kErrorActive;
  s = next_bus_state(s, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(s, BusState::kErrorWarning);
  s = next_bus_state(s, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE));
  EXPECT_EQ(s, BusState::kErrorPassive);
  s = next_bus_state(s, error_frame(CAN_ERR_BUSOFF));
  EXPECT_EQ(s, BusState::kBusOff);
  // While bus-off, warnings do not pretend the controller is back.
  EXPECT_EQ(next_bus_state(s, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)),
            BusState::kBusOff);
  s = next_bus_state(s, error_frame(CAN_ERR_RESTARTED));
  EXPECT_EQ(s, BusState::kErrorActive);
  s = next_bus_state(BusState::kErrorPassive, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  EXPECT_EQ(s, BusState::kErrorActive);
  // Protocol/ACK errors alone do not change the state.
  EXPECT_EQ(next_bus_state(BusState::kErrorActive, error_frame(CAN_ERR_ACK)),
            BusState::kErrorActive);
}

TEST(SocketCanBus, MissingKernelSupportIsReportedAsUnavailableNotACrash) {
  std::string why;
  if (SocketCanBus::kernel_supports_can(&why)) {
    EXPECT_THROW(SocketCanBus({"mtrf_nonexist0", true, false}), SocketCanUnavailable);
  } else {
    EXPECT_THROW(SocketCanBus({vcan_name(), true, false}), SocketCanUnavailable);
    EXPECT_NE(why.find("PF_CAN"), std::string::npos) << why;
    std::printf("[ SKIPINFO ] SocketCAN unavailable here: %s\n", why.c_str());
  }
}

TEST(SocketCanBus, FdAndClassicFramesRoundTripOnVcanWithKernelTimestamps) {
  OPEN_OR_SKIP(tx, (SocketCanOptions{vcan_name(), true, false}));
  auto rx = std::make_unique<SocketCanBus>(SocketCanOptions{vcan_name(), true, false});
  Frame f;
  f.can.can_id = 0x080;
  f.can.len = 64;
  f.can.flags = CANFD_FDF | CANFD_BRS;
  for (int i = 0; i < 64; ++i) f.can.data[i] = static_cast<std::uint8_t>(i);
  const std::int64_t before = realtime_now_ns();
  ASSERT_EQ(tx->send_rt(f), TxResult::kOk);
  Frame c;
  c.can.can_id = 0x101;
  c.can.len = 8;
  ASSERT_EQ(tx->send_rt(c), TxResult::kOk);
  ASSERT_EQ(rx->wait_rt(100ms), WaitResult::kReady);
  Frame got;
  ASSERT_EQ(rx->receive_rt(got), RxResult::kFrame);
  EXPECT_TRUE(got.is_fd());
  EXPECT_EQ(got.can.len, 64);
  EXPECT_EQ(got.can.data[63], 63);
  EXPECT_GE(got.timestamp_ns, before);
  EXPECT_LT(got.timestamp_ns - before, 1'000'000'000);
  for (int i = 0; i < 100 && rx->receive_rt(got) != RxResult::kFrame; ++i) {
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_FALSE(got.is_fd());
  EXPECT_EQ(got.id(), 0x101u);
}

TEST(SocketCanBus, ReceiveNeverBlocksOnAnEmptySocket) {
  OPEN_OR_SKIP(bus, (SocketCanOptions{vcan_name(), true, false}));
  Frame f;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(bus->receive_rt(f), RxResult::kEmpty);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5ms);
  EXPECT_EQ(bus->wait_rt(10ms), WaitResult::kTimeout);
}

TEST(SocketCanBus, FloodingTheTxQueueCountsQueueFullAndNeverBlocks) {
  OPEN_OR_SKIP(bus, (SocketCanOptions{vcan_name(), false, false}));
  Frame f;
  f.can.can_id = 0x123;
  f.can.len = 8;
  int full = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 100000; ++i) {
    if (bus->send_rt(f) == TxResult::kQueueFull) ++full;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  EXPECT_EQ(bus->stats_rt().tx_queue_full, static_cast<std::uint64_t>(full));
  EXPECT_EQ(bus->stats_rt().tx_frames + static_cast<std::uint64_t>(full), 100000u);
}

TEST(SocketCanBus, RestartRequestOnVcanFailsWithAReasonInsteadOfThrowing) {
  OPEN_OR_SKIP(bus, (SocketCanOptions{vcan_name(), true, false}));
  std::string why;
  EXPECT_FALSE(bus->request_restart(&why));  // vcan has no CAN controller to restart
  EXPECT_FALSE(why.empty());
}

TEST(SocketCanBus, FdFrameOnAClassicSocketIsRefused) {
  OPEN_OR_SKIP(bus, (SocketCanOptions{vcan_name(), false, false}));
  Frame f;
  f.can.can_id = 0x80;
  f.can.len = 12;
  f.can.flags = CANFD_FDF;
  EXPECT_EQ(bus->send_rt(f), TxResult::kInvalidFrame);
}

}  // namespace
}  // namespace mtrf::hw
