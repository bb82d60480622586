// The controller in FAULT (docs/safety.md "Stop categories", "Leaving FAULT"): how it stops for
// each cause, how motors that latched a command timeout come back into the hold, and when
// reset_fault is accepted.

#include <algorithm>
#include <cmath>

#include "mtrf/rt_controller/controller.hpp"

namespace mtrf::rt {

void Controller::fault_rt(const safety::Event& e) {
  if (e.code == safety::FaultCode::MotorFault) {
    // A motor's own fault is the drive's word: a timeout or a disabled output stage leaves it
    // trusted (the hold re-enables it); any other bit (driver, encoder, temperature, supply)
    // does not. Its bits stay latched in the motor after the cause has gone, until the reset's
    // ENABLE clears them (which fails, and faults again, while the cause persists): they are
    // no present cause for the reset check.
    const auto bits = static_cast<uint8_t>(e.measured);
    if (motor_needs_person(bits)) damp_in_fault_rt(e);
    // The host's fault policy judges a motor_fault by its bits: a bit that joins a FAULT
    // already latched for a motor is reported as well.
    const bool latched = modes_.mode() == safety::Mode::Fault &&
                         (modes_.fault_bits() & safety::fault_bit(e.code)) != 0;
    if (latched && (bits & ~fault_motor_bits_) != 0) {
      safety::Event more = e;
      more.reaction = safety::Reaction::Fault;
      more.mode_before = safety::Mode::Fault;
      more.mode_after = safety::Mode::Fault;
      events_.push_rt(more);
    }
    fault_motor_bits_ |= bits;
  } else {
    present_cause_ = e.code;
    present_cause_joint_ = e.joint;
    if (safety::stop_kind(e.code) == safety::StopKind::Damp) damp_in_fault_rt(e);
  }
  modes_.fault_rt(e, events_);
}

void Controller::damp_in_fault_rt(const safety::Event& e) {
  // Damped: the joints whose measurement or drive the cause makes untrusted (the spiked or hot
  // joint, the faulted motor, every joint of a bus that is off); the others keep holding with
  // gravity feed-forward (a finger left to damping alone sinks onto its stop, past its range).
  // A cause that names no joint damps them all.
  fault_damping_ = true;
  if (e.code == safety::FaultCode::BusOff && e.measured >= 0 &&
      static_cast<std::size_t>(e.measured) < bus_->bus_count()) {
    for (uint16_t j : bus_->layout().buses[static_cast<std::size_t>(e.measured)].joints)
      damped_[j] = true;
  } else if (e.joint >= 0 && static_cast<std::size_t>(e.joint) < n_) {
    damped_[static_cast<std::size_t>(e.joint)] = true;
  } else {
    std::fill(damped_.get(), damped_.get() + n_, true);
  }
}

bool Controller::damped_rt(std::size_t j) const {
  // A motor that reports a bit a person must clear (an e-stop's UNDER_VOLTAGE on every drive)
  // is damped whether or not its own motor_fault event was raised yet.
  return modes_.mode() == safety::Mode::Fault &&
         (damped_[j] || motor_needs_person(motor_faults_[j]));
}

void Controller::hold_in_fault_rt() {
  // A joint whose motor does not apply commands (latched, off) may move, and a damped joint is
  // not held; its setpoint follows it, so that once the motor is back (or the reset comes) it
  // holds where it is instead of jumping to where it was.
  bool replan = false;
  for (std::size_t j = 0; j < n_; ++j) {
    if ((motor_faults_[j] & kBadMotorBits) != 0 || damped_[j]) {
      follow_measured_rt(j);
      replan = true;
    }
  }
  if (replan) limiter_.reset();
}

void Controller::clear_motor_latches_rt() {
  // Only on a healthy bus (every joint answered this cycle) and only for the recoverable bits
  // (any other latched bit makes FAULT damp and never gets here). ENABLE for an output stage
  // that is off (it holds zero torque until this cycle's command, 1 ms); CLEAR_FAULTS keeps
  // the others applying their commands.
  constexpr int64_t kEveryCycles = 10;  // the replies to a request come back within a cycle
  if (++fault_cycles_ % kEveryCycles != 0) return;
  bool latched = false, off = false;
  for (std::size_t j = 0; j < n_; ++j) {
    if (!replied_[j]) return;
    latched = latched || (motor_faults_[j] & kBadMotorBits) != 0;
    off = off || (motor_faults_[j] & hw::protocol::fault::kDisabled) != 0;
  }
  if (!latched) return;
  bus_->broadcast_rt(off ? hw::protocol::Verb::kEnable : hw::protocol::Verb::kClearFaults);
}

Controller::ResetVerdict Controller::reset_check_rt() const {
  // Every latched cause has gone: no fault was raised this cycle (a motor's latched bits aside:
  // the reset's ENABLE clears them), fresh replies from every joint, every joint inside its
  // hard limits. Then inside the box: IDLE; outside and still: RECOVERING.
  using safety::ResetCheck;
  if (startup_ == Startup::Listening) return {ResetCheck::Outside, ResetBlock::NotHeard, -1};
  if (present_cause_ != safety::FaultCode::None)
    return {ResetCheck::Outside, ResetBlock::CausePresent, present_cause_joint_};
  const int outside = hard_.first_outside_rt(q_.data(), qd_.data(), temperature_.data());
  if (outside >= 0) return {ResetCheck::Outside, ResetBlock::OutsideLimits, outside};
  for (std::size_t j = 0; j < n_; ++j)
    if (!replied_[j]) return {ResetCheck::Outside, ResetBlock::NoReply, static_cast<int>(j)};
  if (!workspace_ || !ee_valid_ || workspace_->contains_rt(ee_m_, config_.workspace_fault_margin_m))
    return {ResetCheck::Inside, ResetBlock::None, -1};
  for (std::size_t j = 0; j < n_; ++j) {
    if (!(std::abs(qd_[j]) <= config_.recovery_start_velocity_max_rad_s))  // reset once still
      return {ResetCheck::Outside, ResetBlock::MovingOutsideBox, static_cast<int>(j)};
  }
  return {ResetCheck::WorkspaceOnly, ResetBlock::None, -1};
}

}  // namespace mtrf::rt
