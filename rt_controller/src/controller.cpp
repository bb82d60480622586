#include "mtrf/rt_controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mtrf::rt {
namespace {

std::vector<safety::JointLimits> limits_of(const ControllerConfig& c) {
  std::vector<safety::JointLimits> out;
  for (const JointConfig& j : c.joints) out.push_back(j.limits);
  return out;
}

int64_t to_ns(double s) {
  return static_cast<int64_t>(std::llround(s * 1e9));
}

ControllerConfig checked(ControllerConfig c, const JointBus& bus) {
  if (c.joints.empty() || c.joints.size() > kMaxJoints) {
    throw std::invalid_argument("Controller: " + std::to_string(c.joints.size()) +
                                " joints; supported 1.." + std::to_string(kMaxJoints));
  }
  if (bus.bus_count() > static_cast<std::size_t>(kMaxBuses)) {
    throw std::invalid_argument("Controller: " + std::to_string(bus.bus_count()) +
                                " buses; supported up to " + std::to_string(kMaxBuses));
  }
  if (c.joints.size() != bus.joint_count()) {
    throw std::invalid_argument("Controller: " + std::to_string(c.joints.size()) +
                                " joints but the bus layout has " +
                                std::to_string(bus.joint_count()));
  }
  if (!(c.period_s > 0)) throw std::invalid_argument("Controller: period_s must be > 0");
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    const JointConfig& jc = c.joints[j];
    const std::string at = "Controller: joint " + std::to_string(j) + ": ";
    if (!(jc.acceleration_rad_s2 > 0) || !(jc.jerk_rad_s3 > 0)) {
      throw std::invalid_argument(at + "acceleration and jerk limits must be > 0");
    }
    if (!(jc.kp_Nm_per_rad >= 0) || !(jc.kd_Nm_s_per_rad >= 0)) {
      throw std::invalid_argument(at + "gains must be >= 0");
    }
  }
  if (!(c.recovery_limit_scale > 0 && c.recovery_limit_scale <= 1)) {
    throw std::invalid_argument("Controller: recovery_limit_scale " +
                                std::to_string(c.recovery_limit_scale) + " must be in (0, 1]");
  }
  if (!(c.recovery_timeout_s > 0) || !(c.homing_timeout_s > 0) ||
      !(c.recovery_start_velocity_max_rad_s >= 0) ||
      c.startup_enable_timeout_cycles < 10 * kEnableRepeatCycles) {
    throw std::invalid_argument(
        "Controller: recovery_timeout_s and homing_timeout_s must be > 0, "
        "recovery_start_velocity_max_rad_s >= 0 and "
        "startup_enable_timeout_cycles >= " +
        std::to_string(10 * kEnableRepeatCycles) + " (ten ENABLE repeats)");
  }
  return c;
}

}  // namespace

Controller::Controller(ControllerConfig config, JointBus& bus, GravityModel& gravity,
                       ControllerChannels& channels)
    : config_(checked(std::move(config), bus)),
      n_(config_.joints.size()),
      bus_(&bus),
      gravity_(&gravity),
      channels_(&channels),
      soft_(limits_of(config_)),
      hard_(limits_of(config_), config_.limit_rules, config_.period_s),
      torque_(limits_of(config_), config_.period_s),
      action_watchdog_(to_ns(config_.action_hold_s), to_ns(config_.action_safe_idle_s)),
      reply_watchdog_(static_cast<int>(n_), config_.reply_missing_cycles),
      deadline_(to_ns(config_.period_s), config_.overrun_consecutive_max,
                config_.overrun_single_max_periods),
      limiter_(n_, config_.period_s),
      lim_in_(n_),
      lim_out_(n_),
      replies_(n_),
      commands_(n_),
      replied_(new bool[n_]()),
      ever_replied_(new bool[n_]()),
      enable_acked_(new bool[n_]()),
      acked_before_read_(new bool[n_]()),
      clean_after_ack_(new bool[n_]()),
      startup_hold_rad_(n_, 0.0),
      q_(n_, 0.0),
      qd_(n_, 0.0),
      tau_measured_(n_, 0.0),
      temperature_(n_, 0.0),
      hold_target_(n_, 0.0),
      action_target_(n_, 0.0),
      tau_g_(n_, 0.0),
      tau_(n_, 0.0),
      motor_faults_(n_, 0),
      limit_faults_(n_),
      recovery_target_(n_, 0.0),
      jacobian_(3 * n_, 0.0),
      damped_(new bool[n_]()) {
  if (config_.has_workspace) {
    const double lo[3] = {config_.workspace_min_m[0], config_.workspace_min_m[1],
                          config_.workspace_min_m[2]};
    const double hi[3] = {config_.workspace_max_m[0], config_.workspace_max_m[1],
                          config_.workspace_max_m[2]};
    workspace_ = std::make_unique<safety::WorkspaceBox>(lo, hi);
    // Where RECOVERING brings the EE (controller_recovery.cpp).
    std::vector<double> home(n_);
    for (std::size_t j = 0; j < n_; ++j) home[j] = config_.joints[j].home_rad;
    gravity_->gravity_rt(home.data(), tau_g_.data());
    home_ee_valid_ = gravity_->ee_position_rt(home_ee_m_);
  }
  for (const JointConfig& jc : config_.joints) has_arm_joints_ = has_arm_joints_ || jc.arm;
  set_limiter_scale_rt(1.0);
}

void Controller::set_limiter_scale_rt(double scale) {
  for (std::size_t j = 0; j < n_; ++j) {
    const JointConfig& jc = config_.joints[j];
    lim_in_.max_velocity[j] = scale * jc.limits.velocity_rad_s;
    lim_in_.max_acceleration[j] = scale * jc.acceleration_rad_s2;
    lim_in_.max_jerk[j] = scale * jc.jerk_rad_s3;
  }
}

void Controller::follow_measured_rt(std::size_t j) {
  lim_in_.current_position[j] = q_[j];
  lim_in_.current_velocity[j] = 0.0;
  lim_in_.current_acceleration[j] = 0.0;
  lim_out_.new_position[j] = q_[j];
  lim_out_.new_velocity[j] = 0.0;
  lim_out_.new_acceleration[j] = 0.0;
  hold_target_[j] = q_[j];
}

void Controller::reseed_from_measured_rt() {
  for (std::size_t j = 0; j < n_; ++j) {
    follow_measured_rt(j);
    action_target_[j] = q_[j];
  }
  limiter_.reset();
}

void Controller::read_and_check_rt(int64_t /*now_ns*/, int64_t lateness_ns) {
  std::fill(replied_.get(), replied_.get() + n_, false);
  std::copy(enable_acked_.get(), enable_acked_.get() + n_, acked_before_read_.get());
  bus_->read_rt(replies_, std::span<bool>(replied_.get(), n_),
                std::span<bool>(enable_acked_.get(), n_));
  for (std::size_t j = 0; j < n_; ++j) {
    if (replied_[j]) {
      const hw::JointReply& r = replies_[j];
      q_[j] = r.position_rad;
      qd_[j] = r.velocity_rad_s;
      tau_measured_[j] = r.torque_Nm;
      temperature_[j] = r.temperature_C;
      motor_faults_[j] = r.faults;
      ever_replied_[j] = true;
    }
  }
  present_cause_ = safety::FaultCode::None;
  present_cause_joint_ = -1;
  const bool starting = step_startup_rt();
  safety::Event e;
  // The measurement checks, in start-up too once every joint has answered (before that, a joint
  // not heard from has no reading to check, and no motor is enabled yet).
  if (startup_ != Startup::Listening) {
    // Every joint outside its limits is a cause of its own: each damp cause damps its joint.
    const std::size_t outside =
        hard_.check_rt(q_.data(), qd_.data(), temperature_.data(), limit_faults_, replied_.get());
    for (std::size_t i = 0; i < outside; ++i) fault_rt(limit_faults_[i]);
    for (std::size_t b = 0; b < bus_->bus_count(); ++b) {
      if (bus_->bus(b).state_rt() == hw::BusState::kBusOff) {
        e = safety::Event{};
        e.code = safety::FaultCode::BusOff;
        e.measured = static_cast<double>(b);
        fault_rt(e);
      }
    }
  }
  // Start-up judges replies and motor bits itself (step_startup_rt).
  if (starting) return;
  if (reply_watchdog_.on_cycle_rt(replied_.get(), e) >= 0) fault_rt(e);
  for (std::size_t j = 0; j < n_; ++j) {
    if ((motor_faults_[j] & kBadMotorBits) != 0) {
      e = safety::Event{};
      e.code = safety::FaultCode::MotorFault;
      e.joint = static_cast<int32_t>(j);
      e.measured = motor_faults_[j];
      fault_rt(e);
      break;
    }
  }
  if (deadline_.on_cycle_rt(lateness_ns, e)) fault_rt(e);
}

void Controller::begin_enabling_rt() {
  std::fill(enable_acked_.get(), enable_acked_.get() + n_, false);
  std::fill(clean_after_ack_.get(), clean_after_ack_.get() + n_, false);
  bus_->broadcast_rt(hw::protocol::Verb::kEnable);
  startup_ = Startup::Enabling;
  startup_cycles_ = 0;
}

bool Controller::step_startup_rt() {
  switch (startup_) {
    case Startup::Listening: {
      // Protocol §8: listen with zero commands until every joint answered, then enable; a
      // joint that never answers faults, named, after the listen timeout.
      int silent = -1;
      for (std::size_t j = 0; j < n_ && silent < 0; ++j)
        if (!ever_replied_[j]) silent = static_cast<int>(j);
      ++listen_cycles_;
      if (silent < 0 && ++startup_cycles_ >= config_.startup_listen_cycles) {
        begin_enabling_rt();
      } else if (silent >= 0 && listen_cycles_ >= config_.startup_listen_timeout_cycles) {
        safety::Event e;
        e.code = safety::FaultCode::ReplyTimeout;
        e.joint = silent;
        e.measured = static_cast<double>(listen_cycles_);
        e.limit = config_.startup_listen_timeout_cycles;
        fault_rt(e);
        startup_ = Startup::Failed;
      }
      return true;
    }
    case Startup::Enabling: {
      // An ENABLE ack alone is not enough: a reply already on its way (or decoded in the same
      // read as the ack) may still carry the latched bits of before. Replies on a bus arrive in
      // order, so a reply decoded in a read after the one that brought a joint's ack was sent
      // after that joint enabled: its fault bits say whether the motor applies commands now.
      bool all_clean = true;
      int first_unclean = -1;
      for (std::size_t j = 0; j < n_; ++j) {
        if (acked_before_read_[j] && replied_[j]) {
          const bool clean = (motor_faults_[j] & kBadMotorBits) == 0;
          if (clean && !clean_after_ack_[j]) startup_hold_rad_[j] = q_[j];  // held from here
          clean_after_ack_[j] = clean;
        }
        if (!clean_after_ack_[j] && first_unclean < 0) first_unclean = static_cast<int>(j);
        all_clean = all_clean && clean_after_ack_[j];
      }
      if (all_clean) {
        reseed_from_measured_rt();
        startup_ = Startup::Running;
        return true;  // the first normal cycle is the next one, on this cycle's seeded targets
      }
      if (++startup_cycles_ >= config_.startup_enable_timeout_cycles) {
        const auto j = static_cast<std::size_t>(first_unclean);
        safety::Event e;
        e.joint = first_unclean;
        if ((motor_faults_[j] & kBadMotorBits) != 0) {
          e.code = safety::FaultCode::MotorFault;  // the motor keeps reporting a fault
          e.measured = motor_faults_[j];
        } else {
          e.code = safety::FaultCode::ReplyTimeout;  // no ack, or no reply after it
          e.measured = startup_cycles_;
          e.limit = config_.startup_enable_timeout_cycles;
        }
        fault_rt(e);
        startup_ = Startup::Failed;
      } else if (startup_cycles_ % kEnableRepeatCycles == 0) {
        bus_->broadcast_rt(hw::protocol::Verb::kEnable);  // lost acks or re-latched: ask again
      }
      return true;
    }
    case Startup::Failed: return true;
    case Startup::Running: return false;
  }
  return true;
}

void Controller::update_model_rt() {
  // Kinematics of the measured q in every mode (the FAULT reset check needs the EE too). Also
  // where no mode uses them (FAULT without a reset_fault): the same work every cycle keeps the
  // cycle's compute time the same in every mode, so its measured worst case is the real one.
  if (startup_ == Startup::Listening) return;
  gravity_->gravity_rt(q_.data(), tau_g_.data());
  ee_valid_ = gravity_->ee_position_rt(ee_m_);
}

void Controller::apply_commands_rt(int64_t now_ns) {
  while (channels_->commands.pop(request_)) {
    // reset_fault is judged on the present state (reset_check_rt, controller_fault.cpp).
    const safety::ResetCheck check = request_.verb == safety::Verb::ResetFault
                                         ? reset_check_rt().check
                                         : safety::ResetCheck::Outside;
    const safety::Mode before = modes_.mode();
    const bool starting =
        request_.verb == safety::Verb::StartSession || request_.verb == safety::Verb::Resume;
    const safety::CommandResult r =
        starting && (startup_ != Startup::Running || stopping_)
            ? safety::CommandResult::RefusedMode  // motors not enabled yet, or stopping
            : modes_.command_rt(request_.verb, request_.session_id, check, events_);
    last_command_result_ = static_cast<int64_t>(r);
    if (r != safety::CommandResult::Accepted) {
      ++commands_refused_;
      continue;
    }
    if (request_.verb == safety::Verb::StartSession || request_.verb == safety::Verb::Resume) {
      action_watchdog_.arm_rt(now_ns);
      if (request_.verb == safety::Verb::StartSession) action_target_ = hold_target_;
    }
    if (request_.verb == safety::Verb::ResetFault && before == safety::Mode::Fault) {
      fault_damping_ = false;
      std::fill(damped_.get(), damped_.get() + n_, false);
      fault_motor_bits_ = 0;
      // Every motor applying commands (the hold kept them, or cleared their latches): go on
      // from the measured state without a gap in torque. Otherwise motors may have latched
      // COMMAND_TIMEOUT or other faults: ENABLE clears those whose cause is gone (protocol §8);
      // the targets are re-seeded from the measured state once every joint acknowledged and
      // replied clean, exactly as at start-up, so nothing jumps.
      bool applying = startup_ == Startup::Running;
      for (std::size_t j = 0; j < n_ && applying; ++j)
        applying = replied_[j] && (motor_faults_[j] & kBadMotorBits) == 0;
      if (applying) {
        reseed_from_measured_rt();
      } else {
        begin_enabling_rt();
      }
    }
  }
}

void Controller::apply_targets_rt(int64_t now_ns) {
  const safety::Mode mode = modes_.mode();
  if (channels_->targets.read(incoming_) && incoming_.session_id == modes_.session_id() &&
      incoming_.session_id != 0 && (mode == safety::Mode::Running || mode == safety::Mode::Hold)) {
    action_watchdog_.on_valid_action_rt(incoming_.received_ns);
    // A set with a non-finite value is refused whole (SoftLimits) and the old targets stay.
    JointArray<double> wanted{};
    for (std::size_t j = 0; j < n_; ++j) {
      wanted[j] = incoming_.follow[j] != 0 ? incoming_.q_target_rad[j] : action_target_[j];
    }
    if (soft_.clamp_rt(wanted.data(), mode, events_) >= 0) {
      std::copy(wanted.begin(), wanted.begin() + static_cast<std::ptrdiff_t>(n_),
                action_target_.begin());
      action_seq_applied_ = incoming_.action_seq;
    }
  }
  if (startup_ == Startup::Running)
    modes_.action_age_rt(action_watchdog_.check_rt(now_ns), events_);
}

// hold_target_ = the limiter's time-optimal stopping point from the current setpoint (soft
// limits applied), so every joint decelerates within its limits and does not swing back; the
// setpoint itself where that cannot be computed.
void Controller::brake_to_stop_rt(safety::Mode mode) {
  if (is_error(limiter_.stopping_positions_rt(lim_in_, hold_target_)) ||
      soft_.clamp_rt(hold_target_.data(), mode, events_) < 0) {
    std::copy(lim_out_.new_position.begin(), lim_out_.new_position.end(), hold_target_.begin());
  }
}

void Controller::choose_limiter_target_rt() {
  const safety::Mode mode = modes_.mode();
  if (mode != last_mode_) {
    if (mode == safety::Mode::Hold) {
      brake_to_stop_rt(mode);
    } else if (mode == safety::Mode::SafeIdle || mode == safety::Mode::Idle) {
      if (last_mode_ != safety::Mode::Init) {
        std::copy(lim_out_.new_position.begin(), lim_out_.new_position.end(), hold_target_.begin());
      }
    }
    if (mode == safety::Mode::Recovering) {
      start_recovery_rt();
    } else if (last_mode_ == safety::Mode::Recovering) {
      set_limiter_scale_rt(1.0);  // faulted during the move
    }
    if (mode == safety::Mode::Fault) {
      fault_cycles_ = 0;
      // A controlled stop: brake to the stopping point like HOLD (a damped joint follows its
      // measurement instead: hold_in_fault_rt).
      brake_to_stop_rt(mode);
    }
    last_mode_ = mode;
  }
  if (startup_ != Startup::Running) return;
  if (mode == safety::Mode::Fault) hold_in_fault_rt();
  if (stopping_ && !stop_braking_) {
    // The controlled stop: brake from wherever the setpoint is, as HOLD does.
    brake_to_stop_rt(mode);
    set_limiter_scale_rt(1.0);
    stop_braking_ = true;
  }

  const bool recovering = mode == safety::Mode::Recovering && !stopping_;
  if (recovering) aim_into_box_rt();
  for (std::size_t j = 0; j < n_; ++j) {
    const double home = config_.joints[j].home_rad;
    double target = hold_target_[j];
    if (mode == safety::Mode::Running) {
      target = action_target_[j];
    } else if (mode == safety::Mode::Init && !stopping_) {
      target = home;
    } else if (recovering && (config_.joints[j].arm || !has_arm_joints_)) {
      // RECOVERING moves the arm (the box is the arm's) and holds the hand where the reset found
      // it: fingers driven home against contact that let go would snap. A robot without an arm
      // (the gantry pincer) brings every joint home.
      target = recovery_stage_ == RecoveryStage::Home ? home : recovery_target_[j];
    }
    lim_in_.target_position[j] = target;
  }
  const LimiterResult r = limiter_.update_rt(lim_in_, lim_out_);
  if (is_error(r)) {
    // Cannot happen with clamped finite targets; hold the setpoint rather than move on it.
    for (std::size_t j = 0; j < n_; ++j) {
      lim_out_.new_position[j] = lim_in_.current_position[j];
      lim_out_.new_velocity[j] = 0.0;
      lim_out_.new_acceleration[j] = 0.0;
    }
  }
  lim_in_.current_position = lim_out_.new_position;
  lim_in_.current_velocity = lim_out_.new_velocity;
  lim_in_.current_acceleration = lim_out_.new_acceleration;

  if (mode == safety::Mode::Recovering && !stopping_) step_recovery_rt(r);
  if (mode == safety::Mode::Init && !stopping_ && r == LimiterResult::Finished) {
    bool home = true;
    for (std::size_t j = 0; j < n_ && home; ++j) {
      home = std::abs(q_[j] - config_.joints[j].home_rad) <= config_.homed_tolerance_rad &&
             std::abs(qd_[j]) <= config_.homed_tolerance_rad_s;
    }
    if (home) {
      modes_.homing_done_rt(events_);
      for (std::size_t j = 0; j < n_; ++j) hold_target_[j] = config_.joints[j].home_rad;
      last_mode_ = modes_.mode();
    }
  }
  if (mode == safety::Mode::Init && !stopping_ && modes_.mode() == safety::Mode::Init &&
      ++homing_cycles_ * config_.period_s > config_.homing_timeout_s) {
    safety::Event e;
    e.code = safety::FaultCode::HomingTimeout;
    e.limit = config_.homed_tolerance_rad;
    for (std::size_t j = 0; j < n_; ++j) {
      const double off = std::abs(q_[j] - config_.joints[j].home_rad);
      if (off > e.measured) {
        e.measured = off;
        e.joint = static_cast<int32_t>(j);
      }
    }
    fault_rt(e);
  }
}

void Controller::compute_torques_rt() {
  const safety::Mode mode = modes_.mode();
  if (startup_ != Startup::Running) {
    // Zero torque, but a joint whose motor applies commands already (enabled, replied clean) is
    // held where it was then, with gravity feed-forward, while the others are enabled and after
    // a start-up that failed on them (damped only while a FAULT damps): an arm joint does not
    // sag under its own weight meanwhile. (Listening: no joint is clean yet.)
    for (std::size_t j = 0; j < n_; ++j) {
      const JointConfig& jc = config_.joints[j];
      const bool held = clean_after_ack_[j];
      tau_[j] = !held          ? 0.0
                : damped_rt(j) ? -jc.kd_Nm_s_per_rad * qd_[j]
                               : jc.kp_Nm_per_rad * (startup_hold_rad_[j] - q_[j]) -
                                     jc.kd_Nm_s_per_rad * qd_[j] + (jc.arm ? tau_g_[j] : 0.0);
    }
    torque_.clamp_rt(tau_.data(), mode, events_);
    for (std::size_t j = 0; j < n_; ++j) {
      const bool held = clean_after_ack_[j];
      if (!held) tau_[j] = 0.0;  // a motor not yet applying commands gets none
      commands_[j] = hw::JointCommand{held ? startup_hold_rad_[j] : q_[j], 0.0, 0.0, 0.0, tau_[j]};
    }
    torque_.reset_rt(tau_.data());  // the rate limit goes on from what was sent
    return;
  }
  // RECOVERING is the way back into the box: its own deadline replaces the box check; a
  // FAULT's hold does not fault again on it.
  if (workspace_ && ee_valid_ && mode != safety::Mode::Recovering && mode != safety::Mode::Fault &&
      !workspace_->contains_rt(ee_m_, config_.workspace_fault_margin_m)) {
    safety::Event e;
    e.code = safety::FaultCode::Workspace;
    e.measured = workspace_->outside_by_rt(ee_m_);
    e.limit = config_.workspace_fault_margin_m;
    fault_rt(e);  // takes effect from the next cycle's torques (this one still holds the pose)
  }
  const double scale = mode == safety::Mode::SafeIdle ? config_.safe_idle_gain_scale : 1.0;
  for (std::size_t j = 0; j < n_; ++j) {
    const JointConfig& jc = config_.joints[j];
    // A damped joint: damping only, its setpoint following the measured q (hold_in_fault_rt)
    // so that a reset starts where it is.
    tau_[j] = damped_rt(j) ? -jc.kd_Nm_s_per_rad * qd_[j]
                           : scale * jc.kp_Nm_per_rad * (lim_out_.new_position[j] - q_[j]) +
                                 scale * jc.kd_Nm_s_per_rad * (lim_out_.new_velocity[j] - qd_[j]) +
                                 (jc.arm ? tau_g_[j] : 0.0);
  }
  torque_.clamp_rt(tau_.data(), mode, events_);
  for (std::size_t j = 0; j < n_; ++j) {
    commands_[j] =
        hw::JointCommand{lim_out_.new_position[j], lim_out_.new_velocity[j], 0.0, 0.0, tau_[j]};
  }
}

void Controller::begin_stop_rt() noexcept {
  stopping_ = true;
}

bool Controller::stopped_rt() const noexcept {
  if (startup_ != Startup::Running) return true;  // nothing enabled: nothing to stop
  // Motors that do not answer (the bus or the sim gone) cannot be held: nothing to wait for.
  if (reply_watchdog_.worst_joint() >= 0 &&
      reply_watchdog_.missing_cycles(reply_watchdog_.worst_joint()) >= config_.reply_missing_cycles)
    return true;
  for (std::size_t j = 0; j < n_; ++j) {
    if (!(std::abs(qd_[j]) <= config_.homed_tolerance_rad_s)) return false;
    // The setpoint at rest too, unless FAULT damps (the setpoint follows the measurement).
    if (!damped_rt(j) && lim_out_.new_velocity[j] != 0.0) return false;
  }
  return true;
}

void Controller::flush_events_rt() {
  for (const safety::Event& e : events_) channels_->events.push(e);
  events_.clear_rt();
}

void Controller::step_rt(int64_t now_ns, int64_t lateness_ns) noexcept {
  events_.clear_rt();
  read_and_check_rt(now_ns, lateness_ns);
  update_model_rt();
  apply_commands_rt(now_ns);
  apply_targets_rt(now_ns);
  if (stopping_ && modes_.mode() == safety::Mode::Running)
    modes_.command_rt(safety::Verb::Hold, modes_.session_id(), safety::ResetCheck::Outside,
                      events_);
  choose_limiter_target_rt();
  compute_torques_rt();
  bus_->write_rt(commands_);
  if (modes_.mode() == safety::Mode::Fault && !fault_damping_ && startup_ == Startup::Running)
    clear_motor_latches_rt();

  ++cycle_;
  state_.cycle = cycle_;
  state_.now_ns = now_ns;
  state_.mode = modes_.mode();
  state_.session_id = modes_.session_id();
  state_.fault_bits = modes_.fault_bits();
  state_.action_seq_applied = action_seq_applied_;
  state_.action_age_ns = action_watchdog_.age_ns(now_ns);
  state_.worst_reply_joint = reply_watchdog_.worst_joint();
  state_.worst_reply_missing_cycles =
      state_.worst_reply_joint >= 0 ? reply_watchdog_.missing_cycles(state_.worst_reply_joint) : 0;
  state_.shutdown_requested = modes_.shutdown_requested();
  state_.held_by_command = modes_.held_by_command();
  state_.motors_enabled = startup_ == Startup::Running;
  state_.commands_refused = commands_refused_;
  state_.last_command_result = last_command_result_;
  const ResetVerdict reset = state_.mode == safety::Mode::Fault ? reset_check_rt() : ResetVerdict{};
  state_.reset_block = reset.block;
  state_.reset_block_joint = reset.joint;
  state_.reset_block_code =
      reset.block == ResetBlock::CausePresent ? present_cause_ : safety::FaultCode::None;
  for (std::size_t j = 0; j < n_; ++j) {
    state_.q_rad[j] = q_[j];
    state_.qd_rad_s[j] = qd_[j];
    state_.tau_Nm[j] = tau_measured_[j];
    state_.temperature_C[j] = temperature_[j];
    state_.q_setpoint_rad[j] = lim_out_.new_position[j];
    state_.tau_command_Nm[j] = tau_[j];
    state_.motor_faults[j] = motor_faults_[j];
  }
  state_.n_buses = static_cast<int>(bus_->bus_count());
  uint64_t tx = 0, rx = 0;
  for (std::size_t b = 0; b < bus_->bus_count(); ++b) {
    const hw::BusStats st = bus_->bus(b).stats_rt();
    tx += st.tx_frames;
    rx += st.rx_frames;
    const BusCounters& c = bus_->counters(b);
    BusSnapshot& out = state_.buses[b];
    out.state = static_cast<uint8_t>(bus_->bus(b).state_rt());
    out.tx_frames = st.tx_frames;
    out.rx_frames = st.rx_frames;
    out.errors = st.error_frames + st.tx_queue_full + st.io_errors + c.decode_errors + c.tx_errors;
  }
  channels_->state.write(state_);
  record_cycle_rt(lateness_ns, tx, rx);
  flush_events_rt();
}

void Controller::record_cycle_rt(int64_t lateness_ns, uint64_t tx_frames, uint64_t rx_frames) {
  CycleRecord r;
  r.cycle = cycle_;
  for (std::size_t j = 0; j < n_ && j < 64; ++j)
    if (replied_[j]) r.replied_mask |= uint64_t{1} << j;
  r.tx_frames = static_cast<uint32_t>(tx_frames - tx_total_);
  r.rx_frames = static_cast<uint32_t>(rx_frames - rx_total_);
  tx_total_ = tx_frames;
  rx_total_ = rx_frames;
  r.late_us = static_cast<int32_t>(lateness_ns / 1000);
  r.mode = static_cast<int8_t>(modes_.mode());
  recorder_.add_rt(r);
  const bool fault = modes_.mode() == safety::Mode::Fault;
  if (fault && !fault_recorded_) {
    fault_record_.fault_cycle = cycle_;
    fault_record_.fault_bits = modes_.fault_bits();
    recorder_.copy_rt(fault_record_);
    channels_->fault_record.write(fault_record_);
  }
  fault_recorded_ = fault;
}

}  // namespace mtrf::rt
