#include "mtrf/host/robot_env.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/controller_status.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_description/description.hpp"

namespace mtrf::host {

RobotEnv::RobotEnv(msg::Layout layout, RobotEnvConfig config)
    : layout_(std::move(layout)),
      config_(std::move(config)),
      lcm_(config_.local_robot ? std::string("memq://") : config_.lcm_url) {
  if (!lcm_.good())
    throw RobotError(RobotError::Kind::Setup, "cannot open LCM on '" + config_.lcm_url + "'");
  lcm_.subscribe(msg::channel(config_.robot_id, msg::kChannelControllerStatus),
                 &RobotEnv::on_status, this);
  auto* obs = lcm_.subscribe(msg::channel(config_.robot_id, msg::kChannelObservation),
                             &RobotEnv::on_observation, this);
  obs->setQueueCapacity(4);
  lcm_.subscribe(msg::channel(config_.robot_id, msg::kChannelMocap), &RobotEnv::on_mocap, this);
  lcm_.subscribe(msg::channel(config_.robot_id, msg::kChannelSafetyEvent),
                 &RobotEnv::on_safety_event, this);
  // Latest value only (docs/design.md §3): the newest state is the one that matters.
  lcm_.subscribe(msg::channel(config_.robot_id, msg::kChannelSimState), &RobotEnv::on_sim_state,
                 this)
      ->setQueueCapacity(1);
  if (config_.local_robot) local_ = config_.local_robot(lcm_, config_.robot_id, config_.local_spec);
}

// An in-memory LCM delivers only when it is handled: handling it right after the publish hands
// what we sent to a local robot at once, not at our next wait, so the robot simulates while we
// compute. Over UDP the datagram is on its way already.
template <class Msg>
void RobotEnv::publish(std::string_view name, const Msg& m) {
  lcm_.publish(msg::channel(config_.robot_id, name), &m);
  if (local_)
    while (lcm_.handleTimeout(0) > 0) {
    }
}

// The newest event that faulted the controller: a FAULT's error names its cause.
void RobotEnv::on_safety_event(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  safety_event_t e;
  if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, e))
    return;
  if (e.active && e.code == safety_event_t::CODE_MOTOR_FAULT && e.measured >= 0 && e.measured < 256)
    motor_fault_bits_ |= static_cast<uint8_t>(e.measured);
  if (e.active && e.reaction == safety_event_t::REACTION_FAULT) {
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, " (measured %.4g, limit %.4g)", e.measured, e.limit);
    fault_cause_ = e.detail + numbers;
  }
}

std::string RobotEnv::fault_text(int64_t fault_bits) const {
  return "fault bits " + std::to_string(fault_bits) +
         (fault_cause_.empty() ? std::string() : ", last cause: " + fault_cause_);
}

void RobotEnv::on_sim_state(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  sim_command_t s;
  if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, s))
    return;
  if (s.verb != sim_command_t::VERB_SET_STATE) return;
  sim_state_ = std::move(s);
  ++sim_states_received_;
}

void RobotEnv::send_sim_command(sim_command_t c) {
  c.utime = msg::utime_now();
  c.seq = sim_seq_++;
  publish(msg::kChannelSimCommand, c);
}

void RobotEnv::wait_until(const std::function<bool()>& pred, const char* waiting_for) {
  spin_until(pred, waiting_for);
}

void RobotEnv::on_mocap(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  mocap_t m;
  if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, m))
    return;
  if (m.body_id == kDrawerBodyId) {
    bodies_.drawer_valid = m.valid;
    if (m.valid) std::copy(std::begin(m.pos), std::end(m.pos), bodies_.drawer_pos_m.begin());
  }
}

void RobotEnv::on_status(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  controller_status_t s;
  if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, s))
    return;
  bad_tags_ = s.rejected_action_by_reason[controller_status_t::REJECT_BAD_AUTH] +
              s.rejected_command_by_reason[controller_status_t::REJECT_BAD_AUTH];
  status_ = std::move(s);
}

void RobotEnv::on_observation(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  observation_t o;
  if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, o))
    return;
  // A step seen before (consumed, or still waiting to be) is a duplicate datagram: ignored.
  if (session_ != 0 && o.session_id == session_ &&
      (o.step <= last_step_ ||
       (latest_ && latest_->session_id == session_ && latest_->step == o.step))) {
    ++link_.observation_duplicates;
    return;
  }
  latest_ = o;
}

template <class Pred>
void RobotEnv::spin_until(Pred pred, const char* waiting_for) {
  const auto until = std::chrono::steady_clock::now() + config_.timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) {
      throw RobotError(
          RobotError::Kind::Silent,
          std::string("no ") + waiting_for + " from robot '" + config_.robot_id + "' within " +
              std::to_string(config_.timeout.count()) + " ms" +
              (status_ ? std::string(" (controller mode ") + msg::mode_name(status_->mode) + ")"
                       : " (no CTRL_STATUS at all)"));
    }
    lcm_.handleTimeout(20);
  }
}

void RobotEnv::command(int8_t verb) {
  command_t c = msg::make_command(verb, session_);
  c.utime = msg::utime_now();
  c.seq = command_seq_++;
  msg::sign(c, config_.key);
  publish(msg::kChannelCommand, c);
}

void RobotEnv::start_session(int64_t session_id) {
  spin_until(
      [&] {
        return status_ && (status_->mode == controller_status_t::MODE_IDLE ||
                           status_->mode == controller_status_t::MODE_SAFE_IDLE ||
                           status_->mode == controller_status_t::MODE_FAULT);
      },
      "ready controller (IDLE)");
  wait_while_held_by_operator();
  if (status_->mode == controller_status_t::MODE_FAULT) {
    throw RobotError(RobotError::Kind::Fault, "controller is in FAULT (" +
                                                  fault_text(status_->fault_bits) +
                                                  "): an operator must reset it");
  }
  session_ = session_id;
  last_step_ = -1;  // a new session numbers its steps from 0
  answered_step_ = -1;
  latest_.reset();
  const int64_t bad_tags_before = bad_tags_;
  int64_t sent = 1;
  command(command_t::VERB_START_SESSION);
  // A controller that accepts our tag runs the session at its next policy step; half a second
  // without, and every start_session refused for its tag, is a key mismatch.
  const auto diagnose_from = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  // Right after a reset_fault the controller shows IDLE while its motors are still being
  // enabled and refuses start_session (RefusedMode, the id is not used up): ask again.
  auto retry_at = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
  spin_until(
      [&] {
        if (status_ && status_->mode == controller_status_t::MODE_RUNNING &&
            status_->session_id == session_)
          return true;
        if (bad_tags_ - bad_tags_before >= sent &&
            std::chrono::steady_clock::now() > diagnose_from) {
          throw RobotError(
              RobotError::Kind::Auth,
              "the controller of robot '" + config_.robot_id + "' refuses our tags: wrong key? (" +
                  std::to_string(bad_tags_ - bad_tags_before) +
                  " refused for a bad tag since our " + std::to_string(sent) +
                  " start_session; this host " +
                  (config_.key.enabled() ? "signs with its key" : "sends unsigned (--no-auth)") +
                  ", the controller has authentication " +
                  (status_->auth_enabled != 0 ? "on" : "off") + ")");
        }
        if (std::chrono::steady_clock::now() > retry_at) {
          command(command_t::VERB_START_SESSION);
          ++sent;
          retry_at += std::chrono::milliseconds(250);
        }
        return false;
      },
      "RUNNING status for the new session");
}

const observation_t& RobotEnv::next_observation() {
  spin_until(
      [&] { return latest_ && latest_->step > last_step_ && latest_->session_id == session_; },
      "observation");
  current_ = *latest_;
  // Lockstep: the controller waits for our answer, so a step we never saw was lost on the way
  // (or we answered later than the controller waited); an answer it did not apply by the next
  // observation was lost or late. Counted, not retried: the controller has moved on (HOLD after
  // action_hold_ms, resumed below).
  if (last_step_ >= 0 && current_.step > last_step_ + 1)
    link_.observations_missed += current_.step - last_step_ - 1;
  if (answered_step_ >= 0 && answered_step_ == last_step_ &&
      current_.action_seq_applied != answer_seq_)
    ++link_.actions_not_applied;
  last_step_ = current_.step;
  if (current_.mode == controller_status_t::MODE_FAULT) throw_faulted(current_.fault_bits);
  // An operator's HOLD is theirs to release: wait, stepping nothing, for the session to go on
  // (their resume) or end (SAFE_IDLE, after which start_session waits for the release).
  if (current_.mode == controller_status_t::MODE_HOLD && current_.held_by_command != 0) {
    announce_operator_hold();
    while (current_.mode == controller_status_t::MODE_HOLD && current_.held_by_command != 0) {
      throw_if_stop_requested();
      const auto ours = [&] {
        return latest_ && latest_->step > last_step_ && latest_->session_id == session_;
      };
      // Our session's observations stop when it ends (SAFE_IDLE, FAULT): the status says so.
      const auto ended = [&] {
        return status_ && (status_->session_id != session_ ||
                           (status_->mode != controller_status_t::MODE_HOLD &&
                            status_->mode != controller_status_t::MODE_RUNNING));
      };
      spin_until([&] { return ours() || ended(); }, "observation while held by an operator");
      if (!ours()) {
        operator_hold_announced_ = false;
        if (status_->mode == controller_status_t::MODE_FAULT) throw_faulted(status_->fault_bits);
        throw RobotError(RobotError::Kind::SessionEnded,
                         std::string("session ended while held by an operator (") +
                             msg::mode_name(status_->mode) + ")");
      }
      current_ = *latest_;
      last_step_ = current_.step;
    }
    operator_hold_announced_ = false;
    if (current_.mode == controller_status_t::MODE_FAULT) throw_faulted(current_.fault_bits);
  }
  if (current_.mode == controller_status_t::MODE_HOLD) {  // we were late: the same session goes on
    command(command_t::VERB_RESUME);
    ++resumes_;
  }
  if (current_.mode == controller_status_t::MODE_SAFE_IDLE)
    throw RobotError(RobotError::Kind::SessionEnded, "session ended (SAFE_IDLE)");
  return current_;
}

void RobotEnv::throw_faulted(int64_t fault_bits) const {
  throw RobotError(RobotError::Kind::Fault, "controller faulted (" + fault_text(fault_bits) + ")");
}

void RobotEnv::throw_if_stop_requested() const {
  if (config_.stop_requested != nullptr && config_.stop_requested->load())
    throw RobotError(RobotError::Kind::SessionEnded, "stop requested while held by an operator");
}

void RobotEnv::announce_operator_hold() {
  if (operator_hold_announced_) return;
  operator_hold_announced_ = true;
  std::fprintf(stderr,
               "train: robot '%s' is held by an operator (a commanded HOLD): waiting for their "
               "resume\n",
               config_.robot_id.c_str());
}

// No time limit: an operator's hold lasts as long as they need. The controller's statuses keep
// coming meanwhile; a controller that goes silent is reported as usual.
void RobotEnv::wait_while_held_by_operator() {
  while (status_ && status_->held_by_command != 0) {
    throw_if_stop_requested();
    announce_operator_hold();
    const auto seen = status_->seq;
    spin_until([&] { return status_->seq != seen; }, "CTRL_STATUS while held by an operator");
  }
  operator_hold_announced_ = false;
}

void RobotEnv::send_action(const observation_t& obs, action_t action) {
  action.utime = msg::utime_now();
  action.seq = action_seq_++;
  action.session_id = session_;
  action.obs_step = obs.step;
  answered_step_ = obs.step;
  answer_seq_ = action.seq;
  msg::sign(action, config_.key);
  publish(msg::kChannelAction, action);
}

std::string describe_measured_state(const robot::Description& d, const observation_t& o) {
  std::string outside, fastest;
  double worst = -1;
  for (std::size_t j = 0; j < d.joints.size() && j < o.q.size() && j < o.qd.size(); ++j) {
    const robot::Limits& l = d.joints[j].limits;
    if (!(o.q[j] >= l.position_min_rad && o.q[j] <= l.position_max_rad)) {
      char text[160];
      std::snprintf(text, sizeof text, "%s%s q %.4f rad (hard range %.4f..%.4f)",
                    outside.empty() ? "" : ", ", d.joints[j].name.c_str(), o.q[j],
                    l.position_min_rad, l.position_max_rad);
      outside += text;
    }
    const double fraction = std::abs(o.qd[j]) / l.velocity_rad_s;
    if (fraction > worst) {
      worst = fraction;
      char text[160];
      std::snprintf(text, sizeof text, "%s |qd| %.3f rad/s (%.2f of its limit)",
                    d.joints[j].name.c_str(), std::abs(o.qd[j]), fraction);
      fastest = text;
    }
  }
  return "measured at step " + std::to_string(o.step) +
         ": outside the hard range: " + (outside.empty() ? "none" : outside) +
         "; fastest: " + fastest;
}

}  // namespace mtrf::host
