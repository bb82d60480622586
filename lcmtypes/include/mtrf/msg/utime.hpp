#pragma once
// The `utime` every message carries: the sender's CLOCK_REALTIME in µs since the Unix epoch
// (docs/messages.md). For stamping only; staleness is judged on the receiver's monotonic clock.

#include <chrono>
#include <cstdint>

namespace mtrf::msg {

inline int64_t utime_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace mtrf::msg
