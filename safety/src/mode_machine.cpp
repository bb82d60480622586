#include "mtrf/safety/mode_machine.hpp"

namespace mtrf::safety {

const char* to_string(CommandResult result) {
  switch (result) {
    case CommandResult::Accepted: return "accepted";
    case CommandResult::RefusedMode: return "refused: not allowed in this mode";
    case CommandResult::RefusedSession: return "refused: wrong or reused session id";
    case CommandResult::RefusedOutsideLimits: return "refused: state still outside limits";
    case CommandResult::RefusedUnknownVerb: return "refused: unknown verb";
  }
  return "unknown";
}

void ModeMachine::transition_rt(Mode to, FaultCode cause, Reaction reaction, EventList& events) {
  if (to == mode_) return;
  Event e;
  e.code = cause;
  e.reaction = reaction;
  e.mode_before = mode_;
  e.mode_after = to;
  mode_ = to;
  if (cause != FaultCode::None) events.push_rt(e);
}

void ModeMachine::homing_done_rt(EventList& events) {
  if (mode_ == Mode::Init) transition_rt(Mode::Idle, FaultCode::None, Reaction::None, events);
}

void ModeMachine::recovery_done_rt(EventList& events) {
  if (mode_ != Mode::Recovering) return;
  Event e;
  e.code = FaultCode::Workspace;
  e.reaction = Reaction::None;
  e.mode_before = mode_;
  e.mode_after = Mode::Idle;
  e.active = false;  // the measured EE is back inside the box
  mode_ = Mode::Idle;
  events.push_rt(e);
}

CommandResult ModeMachine::command_rt(Verb verb, int64_t session_id, ResetCheck reset_check,
                                      EventList& events) {
  switch (verb) {
    case Verb::StartSession:
      if (mode_ != Mode::Idle && mode_ != Mode::SafeIdle) return CommandResult::RefusedMode;
      if (held_by_command_) return CommandResult::RefusedMode;  // the operator's resume first
      if (session_id <= last_session_id_) return CommandResult::RefusedSession;
      if (mode_ == Mode::SafeIdle)
        transition_rt(Mode::Idle, FaultCode::None, Reaction::None, events);
      session_id_ = session_id;
      last_session_id_ = session_id;
      transition_rt(Mode::Running, FaultCode::None, Reaction::None, events);
      return CommandResult::Accepted;

    case Verb::Resume:
      // The release of a commanded hold, by the operator (session 0) or for the running
      // session: HOLD goes on in the same session; in any other mode (the hold outlived its
      // session: SAFE_IDLE, a FAULT) only the latch goes, and the next session may start.
      if (held_by_command_ && (session_id == 0 || session_id == session_id_)) {
        held_by_command_ = false;
        if (mode_ == Mode::Hold) transition_rt(Mode::Running, FaultCode::None, Reaction::None, events);
        return CommandResult::Accepted;
      }
      if (mode_ == Mode::Running && session_id == session_id_) return CommandResult::Accepted;
      if (mode_ != Mode::Hold) return CommandResult::RefusedMode;
      if (session_id != session_id_) return CommandResult::RefusedSession;
      transition_rt(Mode::Running, FaultCode::None, Reaction::None, events);
      return CommandResult::Accepted;

    case Verb::Hold:
      // The host never sends hold: a hold is an operator's (session 0, or the running one's),
      // and latches (held_by_command).
      if (mode_ != Mode::Running && mode_ != Mode::Hold) return CommandResult::RefusedMode;
      if (session_id != 0 && session_id != session_id_) return CommandResult::RefusedSession;
      held_by_command_ = true;
      transition_rt(Mode::Hold, FaultCode::None, Reaction::Hold, events);
      return CommandResult::Accepted;

    case Verb::ResetFault:
      if (mode_ != Mode::Fault) return CommandResult::RefusedMode;
      // The controller's verdict is on the present state: every latched cause other than the
      // box has gone (ResetCheck). Which causes may be reset without a person is the host's
      // fault policy, not this machine's.
      if (reset_check == ResetCheck::Outside) return CommandResult::RefusedOutsideLimits;
      fault_bits_ = 0;
      session_id_ = 0;
      transition_rt(reset_check == ResetCheck::Inside ? Mode::Idle : Mode::Recovering,
                    FaultCode::None, Reaction::None, events);
      return CommandResult::Accepted;

    case Verb::Estop: {
      Event cause;
      cause.code = FaultCode::Estop;
      fault_rt(cause, events);
      return CommandResult::Accepted;
    }

    case Verb::Shutdown:
      // A running session is the host's: stopping the controller under it (an operator's
      // mistake, or a recorded message) would drop the robot mid-motion.
      if (mode_ == Mode::Running) return CommandResult::RefusedMode;
      shutdown_requested_ = true;
      return CommandResult::Accepted;
  }
  return CommandResult::RefusedUnknownVerb;
}

void ModeMachine::action_age_rt(ActionAge age, EventList& events) {
  if (age == ActionAge::Fresh) return;
  if (mode_ == Mode::Running) {
    transition_rt(Mode::Hold, FaultCode::ActionTimeout, Reaction::Hold, events);
  }
  if (mode_ == Mode::Hold && age == ActionAge::Lost) {
    session_id_ = 0;  // the session is over; the host must start a new one
    transition_rt(Mode::SafeIdle, FaultCode::ActionLost, Reaction::SafeIdle, events);
  }
}

void ModeMachine::fault_rt(const Event& cause, EventList& events) {
  const bool new_cause = (fault_bits_ & fault_bit(cause.code)) == 0;
  fault_bits_ |= fault_bit(cause.code);
  if (mode_ == Mode::Fault && !new_cause) return;
  Event e = cause;
  e.reaction = Reaction::Fault;
  e.mode_before = mode_;
  e.mode_after = Mode::Fault;
  e.active = true;
  mode_ = Mode::Fault;
  events.push_rt(e);
}

}  // namespace mtrf::safety
