#include "frame_ring.hpp"

#include <ctime>
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace mtrf::hw::detail {

void init_ring_control(RingControl& c) noexcept {
  c.tail.store(0);
  c.head.store(0);
  c.batch.store(0);
  c.waiters.store(0);
  c.full_drops.store(0);
}

void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected,
                std::int64_t timeout_ns) noexcept {
  if (timeout_ns <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(timeout_ns % 1'000'000'000);
  // EINTR / EAGAIN / ETIMEDOUT are all "re-check and continue" for the caller.
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT, expected, &ts, nullptr,
          0);
}

void futex_wake_all(std::atomic<std::uint32_t>& word) noexcept {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE, 0x7fffffff, nullptr,
          nullptr, 0);
}

}  // namespace mtrf::hw::detail
