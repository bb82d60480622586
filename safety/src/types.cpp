#include "mtrf/safety/types.hpp"

namespace mtrf::safety {

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::Init: return "INIT";
    case Mode::Idle: return "IDLE";
    case Mode::Running: return "RUNNING";
    case Mode::Hold: return "HOLD";
    case Mode::SafeIdle: return "SAFE_IDLE";
    case Mode::Fault: return "FAULT";
    case Mode::Recovering: return "RECOVERING";
  }
  return "UNKNOWN";
}

const char* to_string(FaultCode code) {
  switch (code) {
    case FaultCode::None: return "none";
    case FaultCode::PositionSoftLimit: return "position_soft_limit";
    case FaultCode::PositionHardLimit: return "position_hard_limit";
    case FaultCode::VelocityLimit: return "velocity_limit";
    case FaultCode::TorqueClamp: return "torque_clamp";
    case FaultCode::TorqueRateClamp: return "torque_rate_clamp";
    case FaultCode::Temperature: return "temperature";
    case FaultCode::Workspace: return "workspace";
    case FaultCode::ActionTimeout: return "action_timeout";
    case FaultCode::ActionLost: return "action_lost";
    case FaultCode::ReplyTimeout: return "reply_timeout";
    case FaultCode::DeadlineMiss: return "deadline_miss";
    case FaultCode::Estop: return "estop";
    case FaultCode::MotorFault: return "motor_fault";
    case FaultCode::BusOff: return "bus_off";
    case FaultCode::MocapStale: return "mocap_stale";
    case FaultCode::MessageRejected: return "message_rejected";
    case FaultCode::EncoderSpike: return "encoder_spike";
    case FaultCode::HomingTimeout: return "homing_timeout";
  }
  return "unknown";
}

StopKind stop_kind(FaultCode code) {
  switch (code) {
    case FaultCode::Temperature:  // a hot drive: holding torque heats it further
    case FaultCode::MotorFault:   // a drive that reports a fault (the controller refines this)
    case FaultCode::BusOff:       // no replies at all: nothing to hold on
    case FaultCode::EncoderSpike: return StopKind::Damp;
    default: return StopKind::Hold;
  }
}

}  // namespace mtrf::safety
