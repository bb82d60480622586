#pragma once
// The safety vocabulary: controller modes, fault codes and reactions. Numeric values are the wire
// values of controller_status_t.MODE_*, safety_event_t.CODE_* and REACTION_* (lcmtypes/msg), so
// they convert with a cast; tests/rt_controller checks the two stay equal. Every code is
// documented in docs/safety.md (cause, reaction, recovery).

#include <cstdint>

namespace mtrf::safety {

// docs/design.md §6.
enum class Mode : int8_t {
  Init = 0,        // homing, not yet ready
  Idle = 1,        // holding, waiting for a session
  Running = 2,     // following host actions
  Hold = 3,        // no valid action for the hold timeout: stopped, holding the last target
  SafeIdle = 4,    // no valid action for the safe-idle timeout: low gains, session ended
  Fault = 5,       // latched: a controlled stop (or damping, see StopKind), until reset_fault
  Recovering = 6,  // reset_fault of a workspace-only FAULT: a slow move into the box, actions refused
};

enum class FaultCode : int16_t {
  None = 0,
  PositionSoftLimit = 1,  // target clamped to the soft range
  PositionHardLimit = 2,  // measured position outside the hard range
  VelocityLimit = 3,      // measured velocity above the fault threshold
  TorqueClamp = 4,        // commanded torque clamped to the torque limit
  TorqueRateClamp = 5,    // commanded torque change clamped to the torque-rate limit
  Temperature = 6,        // motor temperature above its limit
  Workspace = 7,          // EE target clamped to the box / measured EE outside the box
  ActionTimeout = 8,      // no valid action for the hold timeout
  ActionLost = 9,         // no valid action for the safe-idle timeout
  ReplyTimeout = 10,      // a motor's replies missing for N consecutive cycles
  DeadlineMiss = 11,      // too many consecutive overruns, or one far too late
  Estop = 12,             // e-stop commanded or pressed
  MotorFault = 13,        // a motor reported a fault bit
  BusOff = 14,            // a bus went bus-off or down
  MocapStale = 15,        // object pose older than the mocap timeout
  MessageRejected = 16,   // an inbound message failed validation
  EncoderSpike = 17,      // implausible jump of a measured position in one cycle
  HomingTimeout = 18,     // INIT's move home did not arrive in time (a joint blocked)
};
inline constexpr int kFaultCodeCount = 19;  // codes 0..18; bit k of fault_bits is code k

enum class Reaction : int8_t { None = 0, Clamp = 1, Hold = 2, SafeIdle = 3, Fault = 4 };

// How FAULT stops the robot for a cause (docs/safety.md "Stop categories"). Hold: the sensors
// and the drives are trusted, so the joints brake to the limiter's stopping point and hold it
// with gravity feed-forward (a controlled stop). Damp: the measurement or a drive cannot be
// trusted (encoder, driver, temperature, bus), so the controller commands damping only, which
// acts on the motors' own velocity estimate. Once any latched cause damps, FAULT damps until
// reset.
enum class StopKind : int8_t { Hold, Damp };
StopKind stop_kind(FaultCode code);

const char* to_string(Mode mode);
const char* to_string(FaultCode code);  // stable snake_case names, as in docs/safety.md

constexpr uint64_t fault_bit(FaultCode code) {
  return uint64_t{1} << static_cast<int>(code);
}

// One safety reaction, reported on change (start and end of a condition).
struct Event {
  FaultCode code = FaultCode::None;
  int32_t joint = -1;     // joint index, -1 when not joint-specific
  double measured = 0.0;  // offending value, unit of the limit
  double limit = 0.0;     // the limit it broke (rad, rad/s, N·m, N·m/s, °C, m, ms, cycles)
  Reaction reaction = Reaction::None;
  Mode mode_before = Mode::Init;
  Mode mode_after = Mode::Init;
  bool active = true;  // true: started; false: cleared
};

}  // namespace mtrf::safety
