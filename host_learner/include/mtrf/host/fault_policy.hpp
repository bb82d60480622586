#pragma once
// The host's fault policy (host_learner/config/fault_policy.yaml, docs/safety.md "The host's
// fault policy"): which FAULTs `train` resets by itself, with a budget of resets per window and
// a back-off before each. A FAULT with any latched cause outside the reset list waits for a
// person to reset it (saying what they must do), or stops the run with `--stop-on-fault`; one
// more FAULT once the budget is spent stops the run.

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>

namespace mtrf::host {

class FamilyConfig;

struct FaultVerdict {
  bool reset = false;
  std::string why;  // when not reset: the code(s) and what a person must do
};

class FaultPolicy {
 public:
  using Clock = std::chrono::steady_clock;

  // Reads and validates the file; throws FamilyError listing every problem ("<file>: <key> =
  // <value>: <rule>").
  static FaultPolicy load(const std::string& path);
  // Same from YAML text; source_name stands for the file in messages.
  static FaultPolicy from_string(const std::string& text, const std::string& source_name);
  // Resets nothing: every FAULT stops the run (`train --stop-on-fault`).
  static FaultPolicy stop_always();

  // The verdict on a FAULT with these latched bits (controller_status_t.fault_bits) whose
  // motor_fault events carried these motor bits (docs/can_protocol.md §7), or-ed together.
  FaultVerdict judge(int64_t fault_bits, uint8_t motor_bits) const;
  // Records a reset at `now`; false (nothing recorded) when the budget is spent.
  bool spend(Clock::time_point now);
  // How long to wait before the first reset_fault of a FAULT at `now`.
  std::chrono::milliseconds delay(Clock::time_point now) const;

  const std::string& source() const { return source_; }
  // A FAULT the policy does not reset: wait for a person to reset it (true), or stop the run.
  bool waits_for_person() const { return waits_for_person_; }
  int budget_resets() const { return budget_resets_; }

 private:
  static FaultPolicy read(FamilyConfig& c);
  int resets_in_window(Clock::time_point now) const;

  std::string source_;
  uint64_t reset_mask_ = 0;             // bit k: code k is reset
  bool motor_command_timeout_ = false;  // motor_fault with only COMMAND_TIMEOUT / DISABLED bits
  bool waits_for_person_ = true;
  int budget_resets_ = 0;
  double window_s_ = 3600.0;
  double first_s_ = 1.0, max_s_ = 60.0;
  std::deque<Clock::time_point> resets_;  // within the last window
};

// How long a FAULT's reset_fault attempts go on: `allowed_s` of controller time, counted in the
// cycles CTRL_STATUS reports, so that a lockstep controller on a loaded machine (slower than the
// wall clock) is given the same robot time for what a reset waits for (the joints coming to
// rest, a motor's latch clearing). A controller that stops reporting is given `allowed_s` of wall
// time since its last new report; one that restarted (its count went back) is counted anew.
class ResetDeadline {
 public:
  using Clock = std::chrono::steady_clock;
  ResetDeadline(std::chrono::seconds allowed_s, int control_hz, Clock::time_point now)
      : allowed_cycles_(allowed_s.count() * control_hz), allowed_s_(allowed_s), heard_at_(now) {}
  // Notes the newest status's cycle count (none yet: -1).
  void observe(int64_t cycles, Clock::time_point now);
  bool passed(Clock::time_point now) const {
    return seen_ - from_ > allowed_cycles_ || now - heard_at_ > allowed_s_;
  }

 private:
  int64_t allowed_cycles_;
  std::chrono::seconds allowed_s_;
  int64_t from_ = -1, seen_ = -1;
  Clock::time_point heard_at_;
};

}  // namespace mtrf::host
