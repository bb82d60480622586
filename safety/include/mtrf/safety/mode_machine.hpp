#pragma once
// The controller mode state machine of docs/design.md §6:
//
//   INIT --homing done--> IDLE --start_session--> RUNNING --action stale--> HOLD --resume-->
//   RUNNING HOLD --action lost--> SAFE_IDLE --start_session (new id)--> IDLE --> RUNNING any
//   --fault or estop--> FAULT (latched) --reset_fault, state inside limits--> IDLE
//   FAULT (workspace only) --reset_fault, joints inside and still, EE outside--> RECOVERING
//   --back home inside the box--> IDLE
//
// Pure logic, no clock and no I/O: the caller feeds it commands, watchdog verdicts and faults
// and reads the mode. Every call is RT-safe (no allocation) and reports the resulting
// transition, if any, as an Event appended to `events`. What each mode does to the joints
// (holding, low gains, damping) is the controller's job; docs/safety.md lists both.

#include <cstdint>

#include "mtrf/safety/event_list.hpp"
#include "mtrf/safety/types.hpp"

namespace mtrf::safety {

// command_t.VERB_* values.
enum class Verb : int8_t {
  StartSession = 1,
  Resume = 2,
  Hold = 3,
  ResetFault = 4,
  Estop = 5,
  Shutdown = 6,
};

// What happened to a command. Refusals are negative, like errors; the controller counts them.
enum class CommandResult : int8_t {
  Accepted = 0,               // mode changed (or the request was already satisfied)
  RefusedMode = -1,           // not allowed in the current mode
  RefusedSession = -2,        // names another session than the running one / an id already used
  RefusedOutsideLimits = -3,  // reset_fault while the measured state is still outside limits
  RefusedUnknownVerb = -4,
};
const char* to_string(CommandResult result);

// reset_fault's precondition: the controller's verdict on the measured state.
enum class ResetCheck : int8_t {
  Inside,         // every latched cause has gone and the EE is inside the box (with its margin)
  WorkspaceOnly,  // every cause has gone and the joints are still; only the EE is outside the box
  Outside,        // a cause is still present (a joint outside its limits, a reply missing, ...)
};

// Verdict of the action watchdog for this cycle (see watchdogs.hpp).
enum class ActionAge : int8_t { Fresh, Stale, Lost };

class ModeMachine {
 public:
  Mode mode() const { return mode_; }
  int64_t session_id() const { return session_id_; }   // 0: none
  uint64_t fault_bits() const { return fault_bits_; }  // latched causes of FAULT
  bool shutdown_requested() const { return shutdown_requested_; }
  // A HOLD commanded (an operator's, not the host's lateness) latches until a resume: in HOLD,
  // in the SAFE_IDLE it decays into and after a FAULT, start_session is refused meanwhile, and
  // the host waits instead of resuming (docs/safety.md "Holds").
  bool held_by_command() const { return held_by_command_; }

  // INIT -> IDLE once the joints reached home. Ignored in other modes.
  void homing_done_rt(EventList& events);

  // A validated command. `reset_check` is the controller's verdict on the measured state (only
  // reset_fault uses it): Inside -> IDLE; WorkspaceOnly -> RECOVERING; Outside -> refused.
  // shutdown is refused while RUNNING (hold first).
  CommandResult command_rt(Verb verb, int64_t session_id, ResetCheck reset_check,
                           EventList& events);
  // The same with a yes/no verdict (true: Inside, false: Outside).
  CommandResult command_rt(Verb verb, int64_t session_id, bool state_within_limits,
                           EventList& events) {
    return command_rt(verb, session_id,
                      state_within_limits ? ResetCheck::Inside : ResetCheck::Outside, events);
  }

  // RECOVERING -> IDLE once the recovery move arrived (EE back inside the box); reported as a
  // Workspace event that clears. Ignored in other modes.
  void recovery_done_rt(EventList& events);

  // RUNNING -> HOLD when Stale, HOLD -> SAFE_IDLE when Lost (RUNNING -> HOLD -> SAFE_IDLE in one
  // call if an action was never fresh for the whole safe-idle timeout).
  void action_age_rt(ActionAge age, EventList& events);

  // Latches FAULT with `event.code` (any mode). Re-faulting adds the cause to fault_bits and,
  // when the cause is new, reports it too (an event FAULT -> FAULT): every cause is named.
  void fault_rt(const Event& cause, EventList& events);

 private:
  void transition_rt(Mode to, FaultCode cause, Reaction reaction, EventList& events);

  Mode mode_ = Mode::Init;
  int64_t session_id_ = 0;
  int64_t last_session_id_ = 0;  // session ids must increase: an old session cannot come back
  uint64_t fault_bits_ = 0;
  bool shutdown_requested_ = false;
  bool held_by_command_ = false;
};

}  // namespace mtrf::safety
