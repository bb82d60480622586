#include "mtrf/hw/bus.hpp"

namespace mtrf::hw {

bool is_valid_frame(const Frame& f) noexcept {
  if (f.is_fd()) return is_valid_fd_length(f.can.len) && f.can.len <= CANFD_MAX_DLEN;
  return f.can.len <= CAN_MAX_DLEN;
}

const char* to_string(TxResult r) noexcept {
  switch (r) {
    case TxResult::kOk: return "ok";
    case TxResult::kQueueFull: return "tx queue full (frame dropped)";
    case TxResult::kBusOff: return "bus-off (frame dropped)";
    case TxResult::kPeerLost: return "peer lost (frame dropped)";
    case TxResult::kInvalidFrame: return "invalid frame length";
    case TxResult::kIoError: return "i/o error";
  }
  return "unknown";
}

const char* to_string(RxResult r) noexcept {
  switch (r) {
    case RxResult::kFrame: return "frame";
    case RxResult::kEmpty: return "empty";
    case RxResult::kPeerLost: return "peer lost";
    case RxResult::kIoError: return "i/o error";
  }
  return "unknown";
}

const char* to_string(WaitResult r) noexcept {
  switch (r) {
    case WaitResult::kReady: return "ready";
    case WaitResult::kTimeout: return "timeout";
    case WaitResult::kPeerLost: return "peer lost";
    case WaitResult::kIoError: return "i/o error";
  }
  return "unknown";
}

const char* to_string(BusState s) noexcept {
  switch (s) {
    case BusState::kErrorActive: return "error-active";
    case BusState::kErrorWarning: return "error-warning";
    case BusState::kErrorPassive: return "error-passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "unknown";
}

}  // namespace mtrf::hw
