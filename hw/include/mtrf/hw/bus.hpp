#pragma once
// hw::Bus: sends and receives CAN / CAN FD frames (docs/design.md §7). The controller and the simulator
// meet only through this interface. Backends: SocketCanBus (robot), ShmBus (sim, two processes),
// LoopbackBus (in-process tests).
//
// Real-time contract: send_rt, receive_rt, flush_rt, state_rt and stats_rt never allocate, never
// throw, never take a lock and never block. wait_rt blocks for at most its timeout (and is the only
// call that may sleep). Construction and destruction are set-up code and may throw.

#include <chrono>
#include <cstdint>

#include "mtrf/hw/frame.hpp"

namespace mtrf::hw {

enum class TxResult : std::int8_t {
  kOk = 0,
  kQueueFull = -1,     // TX queue / ring full (ENOBUFS/EAGAIN): frame dropped and counted
  kBusOff = -2,        // controller is bus-off: frame dropped
  kPeerLost = -3,      // virtual bus: the peer process died or left: frame dropped
  kInvalidFrame = -4,  // length > 8 on a classic frame, > 64 on FD, or not a valid FD length
  kIoError = -5,       // other OS error (counted)
};

enum class RxResult : std::int8_t {
  kFrame = 0,      // `out` holds a frame
  kEmpty = 1,      // nothing to read now
  kPeerLost = -1,  // virtual bus: nothing to read and the peer is gone
  kIoError = -2,
};

enum class WaitResult : std::int8_t {
  kReady = 0,      // the peer completed a batch (ShmBus/LoopbackBus) or a frame is readable
  kTimeout = 1,    // nothing within the timeout (the peer may not be connected yet)
  kPeerLost = -1,  // the peer died or closed; reported within ShmBus::kPeerCheckPeriod
  kIoError = -2,
};

// CAN controller error states (ISO 11898-1 fault confinement); virtual buses stay kErrorActive.
enum class BusState : std::uint8_t {
  kErrorActive = 0,
  kErrorWarning = 1,  // an error counter >= 96
  kErrorPassive = 2,  // an error counter >= 128
  kBusOff = 3,        // TX error counter > 255: not sending until restarted
};

struct BusStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_queue_full = 0;  // ENOBUFS / EAGAIN / ring full
  std::uint64_t tx_dropped = 0;     // bus-off or peer lost
  std::uint64_t rx_dropped = 0;     // kernel socket queue overflow (SO_RXQ_OVFL) / ring overrun
  std::uint64_t error_frames = 0;   // CAN error frames received
  std::uint64_t bus_off_events = 0;
  std::uint64_t restarts = 0;  // bus-off -> error-active recoveries
  std::uint64_t io_errors = 0;
};

const char* to_string(TxResult r) noexcept;
const char* to_string(RxResult r) noexcept;
const char* to_string(WaitResult r) noexcept;
const char* to_string(BusState s) noexcept;

class Bus {
 public:
  virtual ~Bus() = default;
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // Queues one frame; never blocks. The backend stamps timestamp_ns where it defines one.
  virtual TxResult send_rt(const Frame& f) noexcept = 0;
  // Takes the oldest received frame into `out`; never blocks.
  virtual RxResult receive_rt(Frame& out) noexcept = 0;
  // Marks the end of this side's batch for the cycle and wakes a peer blocked in wait_rt
  // (lockstep). No-op on SocketCAN.
  virtual void flush_rt() noexcept {}
  // Blocks until the peer has flushed a batch not yet waited for (virtual buses) or a frame is
  // readable (SocketCAN), at most `timeout`.
  virtual WaitResult wait_rt(std::chrono::nanoseconds timeout) noexcept = 0;
  virtual BusState state_rt() const noexcept { return BusState::kErrorActive; }
  virtual BusStats stats_rt() const noexcept = 0;
  // Interface or segment name, for messages. Valid for the bus's lifetime.
  virtual const char* name() const noexcept = 0;
};

// True if `f` is sendable: classic len <= 8, FD len a valid FD length (<= 64).
bool is_valid_frame(const Frame& f) noexcept;

}  // namespace mtrf::hw
