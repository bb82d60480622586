// Specifies hw/src/loopback_bus.cpp (and the shared SPSC ring, hw/src/frame_ring.cpp).
#include "mtrf/hw/loopback_bus.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace mtrf::hw {
namespace {

using namespace std::chrono_literals;

Frame make(std::uint32_t id, std::uint8_t len, bool fd) {
  Frame f;
  f.can.can_id = id;
  f.can.len = len;
  f.can.flags = fd ? CANFD_FDF | CANFD_BRS : 0;
  for (std::uint8_t i = 0; i < len; ++i) f.can.data[i] = static_cast<std::uint8_t>(i + id);
  return f;
}

TEST(LoopbackBus, FramesArriveAtThePeerInOrderWithPayloadAndTimestamp) {
  auto [a, b] = LoopbackBus::make_pair(16);
  const std::int64_t before = realtime_now_ns();
  ASSERT_EQ(a->send_rt(make(0x80, 64, true)), TxResult::kOk);
  ASSERT_EQ(a->send_rt(make(0x101, 8, false)), TxResult::kOk);
  Frame f;
  ASSERT_EQ(b->receive_rt(f), RxResult::kFrame);
  EXPECT_EQ(f.id(), 0x80u);
  EXPECT_TRUE(f.is_fd());
  EXPECT_EQ(f.can.len, 64);
  EXPECT_EQ(f.can.data[63], static_cast<std::uint8_t>(63 + 0x80));
  EXPECT_GE(f.timestamp_ns, before);
  ASSERT_EQ(b->receive_rt(f), RxResult::kFrame);
  EXPECT_EQ(f.id(), 0x101u);
  EXPECT_FALSE(f.is_fd());
  EXPECT_EQ(b->receive_rt(f), RxResult::kEmpty);
  EXPECT_EQ(a->receive_rt(f), RxResult::kEmpty);  // no self-reception
  EXPECT_EQ(a->stats_rt().tx_frames, 2u);
  EXPECT_EQ(b->stats_rt().rx_frames, 2u);
}

TEST(LoopbackBus, FullRingRefusesWithoutBlockingAndCounts) {
  auto [a, b] = LoopbackBus::make_pair(4);
  for (int i = 0; i < 4; ++i) ASSERT_EQ(a->send_rt(make(1, 8, false)), TxResult::kOk);
  EXPECT_EQ(a->send_rt(make(1, 8, false)), TxResult::kQueueFull);
  EXPECT_EQ(a->stats_rt().tx_queue_full, 1u);
  Frame f;
  ASSERT_EQ(b->receive_rt(f), RxResult::kFrame);
  EXPECT_EQ(a->send_rt(make(1, 8, false)), TxResult::kOk);
}

TEST(LoopbackBus, InvalidLengthsAreRefused) {
  auto [a, b] = LoopbackBus::make_pair(4);
  EXPECT_EQ(a->send_rt(make(1, 9, false)), TxResult::kInvalidFrame);  // classic > 8
  EXPECT_EQ(a->send_rt(make(1, 13, true)), TxResult::kInvalidFrame);  // not an FD length
  EXPECT_EQ(a->send_rt(make(1, 12, true)), TxResult::kOk);
}

TEST(LoopbackBus, WaitTimesOutWithinTheTimeoutWhenPeerIsSilent) {
  auto [a, b] = LoopbackBus::make_pair(4);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(b->wait_rt(20ms), WaitResult::kTimeout);
  const auto dt = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(dt, 20ms);
  EXPECT_LT(dt, 200ms);
}

TEST(LoopbackBus, LockstepThousandCyclesBetweenTwoThreads) {
  auto [ctrl, sim] = LoopbackBus::make_pair(64);
  constexpr int kCycles = 1000;
  std::thread sim_thread([&, s = sim.get()] {
    for (int k = 0; k < kCycles; ++k) {
      if (s->wait_rt(1s) != WaitResult::kReady) return;
      Frame f;
      while (s->receive_rt(f) == RxResult::kFrame) {
        f.can.can_id += 0x100;  // "reply"
        s->send_rt(f);
      }
      s->flush_rt();
    }
  });
  int replies = 0;
  for (int k = 0; k < kCycles; ++k) {
    Frame f = make(0x80, 8, false);
    f.can.data[0] = static_cast<std::uint8_t>(k);
    ASSERT_EQ(ctrl->send_rt(f), TxResult::kOk);
    ctrl->flush_rt();
    ASSERT_EQ(ctrl->wait_rt(1s), WaitResult::kReady) << "cycle " << k;
    ASSERT_EQ(ctrl->receive_rt(f), RxResult::kFrame);
    EXPECT_EQ(f.id(), 0x180u);
    EXPECT_EQ(f.can.data[0], static_cast<std::uint8_t>(k));
    ++replies;
  }
  sim_thread.join();
  EXPECT_EQ(replies, kCycles);
}

TEST(LoopbackBus, DestroyedPeerIsReportedAsLost) {
  auto [a, b] = LoopbackBus::make_pair(4);
  b.reset();
  Frame f;
  EXPECT_EQ(a->send_rt(make(1, 8, false)), TxResult::kPeerLost);
  EXPECT_EQ(a->receive_rt(f), RxResult::kPeerLost);
  EXPECT_EQ(a->wait_rt(1s), WaitResult::kPeerLost);
}

}  // namespace
}  // namespace mtrf::hw
