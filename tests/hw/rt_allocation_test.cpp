// Proves the real-time contract of hw (STYLE.md §3): the codec and the bus send/receive/flush/wait
// paths allocate nothing. This executable replaces global operator new/delete (and, outside
// sanitizer builds, malloc/calloc/realloc) with counting versions and runs many full cycles.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <linux/can/error.h>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/hw/capture.hpp"
#include "mtrf/hw/capture_tap.hpp"
#include "mtrf/hw/codec.hpp"
#include "mtrf/hw/loopback_bus.hpp"
#include "mtrf/hw/reference_layout.hpp"
#include "mtrf/hw/shm_bus.hpp"
#include "mtrf/hw/socketcan_bus.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
void note_allocation() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

// The replacements below pair malloc with free on purpose; GCC cannot see that new/delete are
// replaced in this executable and warns about the pairing at inlined call sites.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define MTRF_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note_allocation();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
}
#endif

namespace mtrf::hw {
namespace {

using namespace std::chrono_literals;

struct Armed {
  Armed() {
    g_allocations = 0;
    g_armed = true;
  }
  ~Armed() { g_armed = false; }
};

// One full control cycle of the reference layout through a pair of buses: the controller encodes
// and sends every group's command, the "firmware" decodes them and answers, the controller decodes
// the replies. Returns the number of replies decoded.
struct Cycle {
  Layout layout = reference_fd_layout();
  std::vector<JointCommand> cmd = std::vector<JointCommand>(layout.joint_count());
  std::vector<JointCommand> fw_cmd = std::vector<JointCommand>(layout.joint_count());
  std::vector<JointReply> fw_rep = std::vector<JointReply>(layout.joint_count());
  std::vector<JointReply> rep = std::vector<JointReply>(layout.joint_count());
  ReplyDecoder decoder{layout, 0};
  std::uint8_t counter = 0;

  int run_rt(Bus& ctrl, Bus& sim, int k) noexcept {
    int ok = 0;
    for (std::size_t g = 0; g < layout.buses[0].groups.size(); ++g) {
      cmd[0].position_rad = 0.001 * (k % 100);
      Frame f;
      if (encode_command_rt(layout, 0, g, cmd, f) != EncodeStatus::kOk) return -1;
      if (ctrl.send_rt(f) != TxResult::kOk) return -2;
    }
    ctrl.flush_rt();
    if (sim.wait_rt(1s) != WaitResult::kReady) return -3;
    Frame in;
    while (sim.receive_rt(in) == RxResult::kFrame) {
      const DecodeResult d = decode_command_rt(layout, 0, in, fw_cmd);
      if (!d.ok()) return -4;
      for (std::uint16_t j : layout.buses[0].joints) {
        fw_rep[j].position_rad = fw_cmd[j].position_rad;
        fw_rep[j].counter = counter;
      }
      ++counter;
      Frame out;
      if (encode_reply_rt(layout, 0, static_cast<std::size_t>(d.group), fw_rep, out) !=
          EncodeStatus::kOk) {
        return -5;
      }
      if (sim.send_rt(out) != TxResult::kOk) return -6;
    }
    sim.flush_rt();
    if (ctrl.wait_rt(1s) != WaitResult::kReady) return -7;
    while (ctrl.receive_rt(in) == RxResult::kFrame) {
      if (decoder.decode_rt(in, rep).ok()) ++ok;
    }
    (void)ctrl.stats_rt();
    (void)ctrl.state_rt();
    return ok;
  }
};

TEST(RtAllocation, CountingHooksSeeAnOrdinaryAllocation) {
  long seen = 0;
  {
    Armed a;
    auto* p = new std::vector<int>(100);
    delete p;
    seen = g_allocations.load();
  }
  EXPECT_GE(seen, 2);  // the vector object and its buffer
}

TEST(RtAllocation, TenThousandCyclesThroughLoopbackBusAllocateNothing) {
  auto [ctrl, sim] = LoopbackBus::make_pair(64);
  Cycle c;
  ASSERT_EQ(c.run_rt(*ctrl, *sim, 0), 1);  // warm-up outside the counted region
  long replies = 0, allocations = 0;
  {
    Armed a;
    for (int k = 1; k <= 10000; ++k) replies += c.run_rt(*ctrl, *sim, k);
    allocations = g_allocations.load();
  }
  EXPECT_EQ(replies, 10000);
  EXPECT_EQ(allocations, 0);
}

TEST(RtAllocation, TenThousandCyclesThroughShmBusAllocateNothing) {
  // Both roles in one process: liveness of our own pid is trivially true.
  const std::string name = "/mtrf_test_alloc_" + std::to_string(getpid());
  ShmBus ctrl({name, ShmRole::kController});
  ShmBus sim({name, ShmRole::kSim});
  Cycle c;
  ASSERT_EQ(c.run_rt(ctrl, sim, 0), 1);
  long replies = 0, allocations = 0;
  {
    Armed a;
    for (int k = 1; k <= 10000; ++k) {
      replies += c.run_rt(ctrl, sim, k);
      (void)ctrl.peer_state_rt();
    }
    allocations = g_allocations.load();
  }
  EXPECT_EQ(replies, 10000);
  EXPECT_EQ(allocations, 0);
}

TEST(RtAllocation, CandumpFormattingCaptureTapAndBusStateLogicAllocateNothing) {
  std::array<char, kCandumpLineMax> buf{};
  Frame f;
  f.can.can_id = 0x080;
  f.can.len = 64;
  f.can.flags = CANFD_FDF | CANFD_BRS;
  Frame err;
  err.can.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  std::size_t total = 0;
  long allocations = 0;
  (void)format_candump_line_rt(f, "can0", buf);  // warm-up (stdio locale init)
  CaptureTap tap({"can0", "can1"}, 8192);
  {
    Armed a;
    for (int i = 0; i < 10000; ++i) {
      f.timestamp_ns = i;
      total += format_candump_line_rt(f, "can0", buf);
      (void)next_bus_state(BusState::kErrorActive, err);
      (void)tap.record_rt(static_cast<std::size_t>(i % 2), f);
    }
    allocations = g_allocations.load();
  }
  EXPECT_GT(total, 0u);
  EXPECT_EQ(allocations, 0);
}

TEST(RtAllocation, SocketCanSendReceiveAllocateNothingOnVcan) {
  std::string why;
  if (!SocketCanBus::kernel_supports_can(&why)) GTEST_SKIP() << why;
  std::unique_ptr<SocketCanBus> a, b;
  try {
    a = std::make_unique<SocketCanBus>(SocketCanOptions{"vcan0", true, false});
    b = std::make_unique<SocketCanBus>(SocketCanOptions{"vcan0", true, false});
  } catch (const SocketCanUnavailable& e) {
    GTEST_SKIP() << e.what();
  }
  Frame f;
  f.can.can_id = 0x80;
  f.can.len = 64;
  f.can.flags = CANFD_FDF | CANFD_BRS;
  long allocations = 0;
  {
    Armed arm;
    for (int i = 0; i < 1000; ++i) {
      (void)a->send_rt(f);
      Frame in;
      (void)b->wait_rt(10ms);
      (void)b->receive_rt(in);
    }
    allocations = g_allocations.load();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace mtrf::hw
