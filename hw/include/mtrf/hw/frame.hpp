#pragma once
// One CAN / CAN FD frame as it travels through every hw::Bus backend.
//
// The payload is the Linux `struct canfd_frame` (<linux/can.h>) so SocketCAN frames are copied
// verbatim. A CAN FD frame is marked with CANFD_FDF in `can.flags` (the kernel's "dual use"
// convention); a classic frame has CANFD_FDF clear and `can.len` <= 8. 29-bit ids carry
// CAN_EFF_FLAG.

#include <cstdint>
#include <cstring>
#include <linux/can.h>

namespace mtrf::hw {

struct Frame {
  canfd_frame can{};
  // Wall-clock time of the frame in ns since the Unix epoch (CLOCK_REALTIME): the kernel's receive
  // timestamp (SO_TIMESTAMPNS) on SocketCAN, the sender's send time on ShmBus / LoopbackBus.
  // Staleness is judged by the receiver's own monotonic clock, never by this field (docs/design.md §4).
  std::int64_t timestamp_ns = 0;

  bool is_fd() const noexcept { return (can.flags & CANFD_FDF) != 0; }
  bool is_extended() const noexcept { return (can.can_id & CAN_EFF_FLAG) != 0; }
  bool is_error() const noexcept { return (can.can_id & CAN_ERR_FLAG) != 0; }
  // Identifier without the EFF/RTR/ERR flag bits.
  std::uint32_t id() const noexcept {
    return can.can_id & (is_extended() ? CAN_EFF_MASK : CAN_SFF_MASK);
  }
};

// Valid CAN FD payload lengths are 0..8, 12, 16, 20, 24, 32, 48, 64 bytes. Returns the smallest
// valid length >= n (n <= 64), or 0xff for n > 64.
constexpr std::uint8_t fd_payload_length(std::size_t n) noexcept {
  if (n <= 8) return static_cast<std::uint8_t>(n);
  constexpr std::uint8_t kSizes[] = {12, 16, 20, 24, 32, 48, 64};
  for (std::uint8_t s : kSizes) {
    if (n <= s) return s;
  }
  return 0xff;
}

constexpr bool is_valid_fd_length(std::size_t n) noexcept {
  return fd_payload_length(n) == n;
}

// CLOCK_REALTIME / CLOCK_MONOTONIC in ns. RT-safe (vDSO, no allocation).
std::int64_t realtime_now_ns() noexcept;
std::int64_t monotonic_now_ns() noexcept;

}  // namespace mtrf::hw
