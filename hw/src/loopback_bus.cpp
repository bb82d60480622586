#include "mtrf/hw/loopback_bus.hpp"

#include <stdexcept>
#include <vector>

#include "frame_ring.hpp"

namespace mtrf::hw {

struct LoopbackBus::Shared {
  std::string name;
  detail::RingControl control[2];  // control[s]: ring produced by side s
  std::vector<detail::RingSlot> slots[2];
  detail::FrameRing ring[2];
  std::atomic<bool> alive[2];
};

namespace {
// Peer checks while waiting: the wait sleeps in slices of this length.
constexpr std::int64_t kSliceNs = 2'000'000;
}  // namespace

std::pair<std::unique_ptr<LoopbackBus>, std::unique_ptr<LoopbackBus>> LoopbackBus::make_pair(
    std::uint32_t capacity, std::string name) {
  if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
    throw std::invalid_argument("LoopbackBus capacity " + std::to_string(capacity) +
                                " must be a power of two >= 2");
  }
  auto s = std::make_shared<Shared>();
  s->name = std::move(name);
  for (int i = 0; i < 2; ++i) {
    detail::init_ring_control(s->control[i]);
    s->slots[i].resize(capacity);
    s->ring[i] = detail::FrameRing(&s->control[i], s->slots[i].data(), capacity);
    s->alive[i].store(true);
  }
  return {std::unique_ptr<LoopbackBus>(new LoopbackBus(s, 0)),
          std::unique_ptr<LoopbackBus>(new LoopbackBus(s, 1))};
}

LoopbackBus::LoopbackBus(std::shared_ptr<Shared> shared, int side)
    : shared_(std::move(shared)), side_(side) {}

LoopbackBus::~LoopbackBus() {
  shared_->alive[side_].store(false);
  shared_->ring[side_].publish_batch();  // wake a peer blocked in wait_rt
}

bool LoopbackBus::peer_alive() const noexcept {
  return shared_->alive[1 - side_].load();
}

TxResult LoopbackBus::send_rt(const Frame& f) noexcept {
  if (!is_valid_frame(f)) return TxResult::kInvalidFrame;
  if (!peer_alive()) {
    tx_dropped_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kPeerLost;
  }
  Frame stamped = f;
  stamped.timestamp_ns = realtime_now_ns();
  if (!shared_->ring[side_].push(stamped)) {
    tx_full_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kQueueFull;
  }
  tx_.fetch_add(1, std::memory_order_relaxed);
  return TxResult::kOk;
}

RxResult LoopbackBus::receive_rt(Frame& out) noexcept {
  if (shared_->ring[1 - side_].pop(out)) {
    rx_.fetch_add(1, std::memory_order_relaxed);
    return RxResult::kFrame;
  }
  return peer_alive() ? RxResult::kEmpty : RxResult::kPeerLost;
}

void LoopbackBus::flush_rt() noexcept {
  shared_->ring[side_].publish_batch();
}

WaitResult LoopbackBus::wait_rt(std::chrono::nanoseconds timeout) noexcept {
  detail::FrameRing& rx = shared_->ring[1 - side_];
  const std::int64_t deadline = monotonic_now_ns() + timeout.count();
  for (;;) {
    const std::uint32_t b = rx.batch();
    if (b != seen_batch_) {
      seen_batch_ = b;
      return peer_alive() || !rx.empty() ? WaitResult::kReady : WaitResult::kPeerLost;
    }
    if (!peer_alive()) return WaitResult::kPeerLost;
    const std::int64_t left = deadline - monotonic_now_ns();
    if (left <= 0) return WaitResult::kTimeout;
    rx.wait_batch(b, left < kSliceNs ? left : kSliceNs);
  }
}

BusStats LoopbackBus::stats_rt() const noexcept {
  BusStats s;
  s.tx_frames = tx_.load(std::memory_order_relaxed);
  s.rx_frames = rx_.load(std::memory_order_relaxed);
  s.tx_queue_full = tx_full_.load(std::memory_order_relaxed);
  s.tx_dropped = tx_dropped_.load(std::memory_order_relaxed);
  return s;
}

const char* LoopbackBus::name() const noexcept {
  return shared_->name.c_str();
}

}  // namespace mtrf::hw
