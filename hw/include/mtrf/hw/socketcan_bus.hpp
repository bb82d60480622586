#pragma once
// SocketCAN backend for the robot: a raw CAN socket bound to one interface (e.g. can0, vcan0).
//
// - CAN FD enabled (CAN_RAW_FD_FRAMES) when options.fd; classic frames are always accepted.
// - Non-blocking: send_rt never blocks; a full TX queue (ENOBUFS/EAGAIN) is counted in
//   BusStats::tx_queue_full and reported as TxResult::kQueueFull.
// - RX timestamps from the kernel (SO_TIMESTAMPNS, CLOCK_REALTIME) in Frame::timestamp_ns; kernel
//   queue overflows (SO_RXQ_OVFL) counted in BusStats::rx_dropped.
// - Error frames (CAN_RAW_ERR_FILTER) are consumed by receive_rt and turned into BusState:
//   controller warning/passive -> kErrorWarning/kErrorPassive, CAN_ERR_BUSOFF -> kBusOff,
//   CAN_ERR_RESTARTED or CAN_ERR_CRTL_ACTIVE -> kErrorActive. Recovery from bus-off is the
//   kernel's auto-restart (`ip link set canX type can restart-ms 100`, see docs/can_protocol.md);
//   a data frame received while bus-off is also taken as proof of recovery.
// Requires a kernel with AF_CAN; construction throws SocketCanUnavailable otherwise.

#include <atomic>
#include <stdexcept>
#include <string>

#include "mtrf/hw/bus.hpp"

namespace mtrf::hw {

struct SocketCanOptions {
  std::string interface;     // e.g. "can0", "vcan0"
  bool fd = true;            // enable CAN FD frames
  bool receive_own = false;  // CAN_RAW_RECV_OWN_MSGS (tests)
};

// The kernel or the interface does not support SocketCAN (EAFNOSUPPORT, no such device, ...).
class SocketCanUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The bus-state transition caused by one SocketCAN error frame (linux/can/error.h), from `before`.
// Pure function, RT-safe; testable without a kernel CAN stack.
BusState next_bus_state(BusState before, const Frame& error_frame) noexcept;

class SocketCanBus final : public Bus {
 public:
  // Set-up: throws SocketCanUnavailable if AF_CAN or the interface is missing,
  // std::runtime_error for other failures; messages name the interface and the errno text.
  explicit SocketCanBus(SocketCanOptions options);
  ~SocketCanBus() override;

  TxResult send_rt(const Frame& f) noexcept override;
  // Returns data frames only; error frames update state_rt() and are skipped.
  RxResult receive_rt(Frame& out) noexcept override;
  WaitResult wait_rt(std::chrono::nanoseconds timeout) noexcept override;
  BusState state_rt() const noexcept override { return state_.load(std::memory_order_relaxed); }
  BusStats stats_rt() const noexcept override;
  const char* name() const noexcept override { return options_.interface.c_str(); }

  // Applies one error frame to state_rt() and the counters.
  void apply_error_frame_rt(const Frame& error_frame) noexcept;

  // Set-up/non-RT: asks the kernel to restart a bus-off controller now (rtnetlink
  // IFLA_CAN_RESTART, like `ip link set <if> type can restart`; needs CAP_NET_ADMIN). For use when
  // the interface has no restart-ms. False with the reason in `why` on failure.
  bool request_restart(std::string* why);

  // True if this kernel can open AF_CAN raw sockets; `why` receives the reason if not.
  static bool kernel_supports_can(std::string* why);

 private:
  SocketCanOptions options_;
  int fd_ = -1;
  std::atomic<BusState> state_{BusState::kErrorActive};
  std::atomic<std::uint64_t> tx_ = 0, rx_ = 0, tx_full_ = 0, tx_dropped_ = 0, rx_dropped_ = 0,
                             error_frames_ = 0, bus_off_ = 0, restarts_ = 0, io_errors_ = 0;
  std::uint32_t last_overflow_count_ = 0;
};

}  // namespace mtrf::hw
