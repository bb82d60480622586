#pragma once
// Private to hw: a single-producer/single-consumer ring of frames over caller-provided memory
// (heap for LoopbackBus, a POSIX shm segment for ShmBus), with a futex "batch" word for lockstep
// wake-ups. All members are real-time safe; only wait_batch() sleeps (bounded by its timeout).

#include <atomic>
#include <cstdint>

#include "mtrf/hw/frame.hpp"

namespace mtrf::hw::detail {

struct RingSlot {
  canfd_frame can;
  std::int64_t timestamp_ns;
};

// Lives in shared memory: only lock-free atomics, no pointers.
struct alignas(64) RingControl {
  std::atomic<std::uint64_t> tail;  // next slot to write; written by the producer only
  char pad0[56];
  std::atomic<std::uint64_t> head;  // next slot to read; written by the consumer only
  char pad1[56];
  std::atomic<std::uint32_t> batch;    // futex word: +1 per flush by the producer
  std::atomic<std::uint32_t> waiters;  // consumers inside futex_wait
  std::atomic<std::uint64_t> full_drops;
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));

void init_ring_control(RingControl& c) noexcept;

// futex(2) on a 32-bit word, process-shared (no FUTEX_PRIVATE_FLAG). Returns after a wake-up,
// when *word != expected, or after timeout_ns (relative, CLOCK_MONOTONIC).
void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected,
                std::int64_t timeout_ns) noexcept;
void futex_wake_all(std::atomic<std::uint32_t>& word) noexcept;

class FrameRing {
 public:
  FrameRing() = default;
  FrameRing(RingControl* control, RingSlot* slots, std::uint32_t capacity) noexcept
      : c_(control), slots_(slots), mask_(capacity - 1) {}

  // Producer side.
  bool push(const Frame& f) noexcept {
    const std::uint64_t t = c_->tail.load(std::memory_order_relaxed);
    const std::uint64_t h = c_->head.load(std::memory_order_acquire);
    if (t - h > mask_) {
      c_->full_drops.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    RingSlot& s = slots_[t & mask_];
    std::memcpy(&s.can, &f.can, sizeof(s.can));
    s.timestamp_ns = f.timestamp_ns;
    c_->tail.store(t + 1, std::memory_order_release);
    return true;
  }
  void publish_batch() noexcept {
    c_->batch.fetch_add(1, std::memory_order_seq_cst);
    if (c_->waiters.load(std::memory_order_seq_cst) != 0) futex_wake_all(c_->batch);
  }

  // Consumer side.
  bool pop(Frame& out) noexcept {
    const std::uint64_t h = c_->head.load(std::memory_order_relaxed);
    const std::uint64_t t = c_->tail.load(std::memory_order_acquire);
    if (h == t) return false;
    const RingSlot& s = slots_[h & mask_];
    std::memcpy(&out.can, &s.can, sizeof(out.can));
    out.timestamp_ns = s.timestamp_ns;
    c_->head.store(h + 1, std::memory_order_release);
    return true;
  }
  bool empty() const noexcept {
    return c_->head.load(std::memory_order_relaxed) == c_->tail.load(std::memory_order_acquire);
  }
  std::uint32_t batch() const noexcept { return c_->batch.load(std::memory_order_acquire); }
  // Sleeps until batch() != seen or timeout_ns elapsed; true if the batch counter moved.
  bool wait_batch(std::uint32_t seen, std::int64_t timeout_ns) noexcept {
    if (batch() != seen) return true;
    c_->waiters.fetch_add(1, std::memory_order_seq_cst);
    if (c_->batch.load(std::memory_order_seq_cst) == seen) futex_wait(c_->batch, seen, timeout_ns);
    c_->waiters.fetch_sub(1, std::memory_order_seq_cst);
    return batch() != seen;
  }
  // Consumer: discard everything queued (a new consumer attaching to a stale ring).
  void discard_all() noexcept {
    c_->head.store(c_->tail.load(std::memory_order_acquire), std::memory_order_release);
  }
  std::uint64_t full_drops() const noexcept {
    return c_->full_drops.load(std::memory_order_relaxed);
  }

 private:
  RingControl* c_ = nullptr;
  RingSlot* slots_ = nullptr;
  std::uint64_t mask_ = 0;
};

}  // namespace mtrf::hw::detail
