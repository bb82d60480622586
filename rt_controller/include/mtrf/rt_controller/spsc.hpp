#pragma once
// Lock-free single-producer/single-consumer structures between the RT thread and the comms
// thread (docs/design.md §6). Both are wait-free on both sides, allocate nothing after construction
// and take no lock: the RT thread may use them every cycle.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace mtrf::rt {

inline constexpr std::size_t kCacheLine = 64;

// Latest-value mailbox (triple buffer): the writer publishes whole values, the reader always
// gets the newest complete one; older unread values are overwritten, never torn. T must be
// copy-assignable without allocating (fixed-size structs).
template <class T>
class Mailbox {
 public:
  // Writer side. Copies `value` into the back buffer and publishes it.
  void write(const T& value) {
    buffers_[back_] = value;
    const uint8_t published = static_cast<uint8_t>(back_ | kFreshBit);
    back_ =
        static_cast<uint8_t>(middle_.exchange(published, std::memory_order_acq_rel) & kIndexMask);
  }

  // Reader side. Copies the newest value into `out` and returns true if one was published since
  // the last successful read; returns false (leaving `out` alone) otherwise.
  bool read(T& out) {
    if ((middle_.load(std::memory_order_relaxed) & kFreshBit) == 0) return false;
    front_ = static_cast<uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & kIndexMask);
    out = buffers_[front_];
    return true;
  }

 private:
  static constexpr uint8_t kFreshBit = 0x4;
  static constexpr uint8_t kIndexMask = 0x3;
  std::array<T, 3> buffers_{};
  alignas(kCacheLine) std::atomic<uint8_t> middle_{1};
  alignas(kCacheLine) uint8_t back_ = 0;   // writer only
  alignas(kCacheLine) uint8_t front_ = 2;  // reader only
};

// Bounded FIFO ring; push fails (and counts) when full. Capacity must be a power of two.
template <class T, std::size_t Capacity>
class Ring {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "power-of-two capacity");
  static_assert(std::is_trivially_copyable_v<T>, "ring elements are copied as plain data");

 public:
  // Producer side. False when full: the element is dropped and counted in dropped().
  bool push(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == Capacity) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & (Capacity - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. False when empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  std::array<T, Capacity> slots_{};
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  // producer's view of tail
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;  // consumer's view of head
  alignas(kCacheLine) std::atomic<uint64_t> dropped_{0};
};

}  // namespace mtrf::rt
