#include "mtrf/rt_controller/comms.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mtrf/hw/budget.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/safety_event.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_bindings/bindings.hpp"

namespace mtrf::rt {
namespace {

// safety::Mode goes on the wire by a cast (safety/types.hpp): the values must stay the
// controller_status_t.MODE_* constants.
using S = controller_status_t;
static_assert(static_cast<int8_t>(safety::Mode::Init) == S::MODE_INIT &&
              static_cast<int8_t>(safety::Mode::Idle) == S::MODE_IDLE &&
              static_cast<int8_t>(safety::Mode::Running) == S::MODE_RUNNING &&
              static_cast<int8_t>(safety::Mode::Hold) == S::MODE_HOLD &&
              static_cast<int8_t>(safety::Mode::SafeIdle) == S::MODE_SAFE_IDLE &&
              static_cast<int8_t>(safety::Mode::Fault) == S::MODE_FAULT &&
              static_cast<int8_t>(safety::Mode::Recovering) == S::MODE_RECOVERING);

safety::WorkspaceBox box_of(const robot::Description& d) {
  const double lo[3] = {d.workspace.min_m[0], d.workspace.min_m[1], d.workspace.min_m[2]};
  const double hi[3] = {d.workspace.max_m[0], d.workspace.max_m[1], d.workspace.max_m[2]};
  return safety::WorkspaceBox(lo, hi);
}

}  // namespace

Comms::Comms(const robot::Description& d, ControllerChannels& channels, Kinematics& kinematics,
             CommsConfig config)
    : d_(&d),
      channels_(&channels),
      kinematics_(&kinematics),
      config_(std::move(config)),
      layout_(robot::to_message_layout(d)),
      owned_lcm_(config_.lcm != nullptr ? nullptr : std::make_unique<lcm::LCM>(config_.lcm_url)),
      lcm_(config_.lcm != nullptr ? config_.lcm : owned_lcm_.get()),
      action_gate_(layout_, config_.key),
      command_gate_(layout_, config_.key),
      workspace_(box_of(d)),
      hand_joints_(d.hand_joints()),
      arm_joints_(d.arm_joints()) {
  if (!lcm_->good()) {
    throw std::runtime_error("cannot open LCM on '" + config_.lcm_url +
                             "' (multicast route missing? see scripts/netns-run)");
  }
  auto* a = lcm_->subscribe(msg::channel(d.id, msg::kChannelAction), &Comms::on_action, this);
  a->setQueueCapacity(1);
  auto* c = lcm_->subscribe(msg::channel(d.id, msg::kChannelCommand), &Comms::on_command, this);
  c->setQueueCapacity(16);
  auto* m = lcm_->subscribe(msg::channel(d.id, msg::kChannelMocap), &Comms::on_mocap, this);
  // A tracker publishes one mocap_t per tracked body per frame (sim_bridge: object and drawer):
  // with capacity 1 another body's sample would evict the object's before the drain. Room for
  // kMocapQueue bodies; on_mocap keeps only the newest of config_.mocap_body.
  constexpr int kMocapQueue = 8;
  m->setQueueCapacity(kMocapQueue);
  subscriptions_ = {a, c, m};
  const hw::BudgetReport budget =
      hw::budget(robot::to_hw_layout(d), static_cast<uint32_t>(d.rates.control_hz));
  for (const hw::BusBudget& b : budget.buses) {
    wire_us_per_cycle_.push_back(b.wire_time_us_per_cycle);
    frames_per_cycle_.push_back(b.frames_per_cycle);
  }
  last_frames_.assign(d.buses.size(), 0);
  obs_ = msg::make_observation(layout_);
  joint_state_ = msg::make_joint_state(layout_);
  status_ = msg::make_controller_status(layout_);
  mocap_ = msg::make_mocap(config_.mocap_body);
}

Comms::~Comms() {
  if (owned_lcm_ == nullptr)
    for (lcm::Subscription* s : subscriptions_) lcm_->unsubscribe(s);
}

template <class Msg>
void Comms::publish(const std::string& channel, Msg& m) {
  lcm_->publish(msg::channel(d_->id, channel), &m);
}

void Comms::on_action(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  if (!action_gate_.accept(rbuf->data, rbuf->data_size, state_.session_id, action_)) return;
  ++actions_accepted_;
  answered_step_ = action_.obs_step;
  TargetSet t;
  t.session_id = action_.session_id;
  t.action_seq = action_.seq;
  t.received_ns = now_ns_;
  for (std::size_t j = 0; j < d_->joints.size(); ++j) {
    t.q_target_rad[j] = state_.q_setpoint_rad[j];
    const int group = d_->joints[j].action_group_index;
    t.follow[j] = (static_cast<uint32_t>(action_.enable_mask) >> group) & 1U;
  }
  for (std::size_t h = 0; h < hand_joints_.size(); ++h) {
    t.q_target_rad[static_cast<std::size_t>(hand_joints_[h])] = action_.hand_q_target[h];
  }
  // Arm: IK from the current setpoint to the target pose clamped into the workspace box.
  Pose target;
  std::copy(std::begin(action_.ee_pos_target), std::end(action_.ee_pos_target),
            target.pos_m.begin());
  std::copy(std::begin(action_.ee_quat_target), std::end(action_.ee_quat_target),
            target.quat_wxyz.begin());
  const bool clamped = workspace_.clamp_rt(target.pos_m.data());
  if (clamped != workspace_clamped_) {
    safety::Event e;
    e.code = safety::FaultCode::Workspace;
    e.reaction = safety::Reaction::Clamp;
    e.mode_before = e.mode_after = state_.mode;
    e.active = clamped;
    publish_event(e, msg::utime_now());
    workspace_clamped_ = clamped;
  }
  if (!arm_joints_.empty()) {
    std::vector<double> q(
        state_.q_setpoint_rad.begin(),
        state_.q_setpoint_rad.begin() + static_cast<std::ptrdiff_t>(d_->joints.size()));
    kinematics_->solve(target, q.data());
    for (int j : arm_joints_)
      t.q_target_rad[static_cast<std::size_t>(j)] = q[static_cast<std::size_t>(j)];
  }
  channels_->targets.write(t);
}

void Comms::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  if (!command_gate_.accept(rbuf->data, rbuf->data_size, command_)) return;
  ++commands_accepted_;
  channels_->commands.push({static_cast<safety::Verb>(command_.verb), command_.session_id});
}

void Comms::on_mocap(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  mocap_t m{};
  if (msg::Verdict v = msg::decode_and_validate(
          rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, m);
      !v) {
    ++rejected_mocap_;
    last_reject_reason_ = v.reason();
    return;
  }
  if (m.body_id != config_.mocap_body) return;
  mocap_ = m;
  mocap_arrival_ns_ = now_ns_;
}

void Comms::drain_inbound(int64_t now_ns) {
  now_ns_ = now_ns;
  while (lcm_->handleTimeout(0) > 0) {
  }
}

bool Comms::wait_inbound(int timeout_ms, int64_t now_ns) {
  now_ns_ = now_ns;
  const int r = lcm_->handleTimeout(timeout_ms);
  if (r < 0) return false;
  drain_inbound(now_ns);
  return true;
}

void Comms::publish_event(const safety::Event& e, int64_t utime) {
  event_ = msg::make_safety_event(static_cast<int16_t>(e.code), e.joint);
  event_.utime = utime;
  event_.seq = seq_event_++;
  event_.measured = e.measured;
  event_.limit = e.limit;
  event_.reaction = static_cast<int8_t>(e.reaction);
  event_.mode_before = static_cast<int8_t>(e.mode_before);
  event_.mode_after = static_cast<int8_t>(e.mode_after);
  event_.active = e.active ? 1 : 0;
  std::string what = msg::safety_code_name(static_cast<int16_t>(e.code));
  if (e.joint >= 0 && static_cast<std::size_t>(e.joint) < d_->joints.size()) {
    what += " on joint '" + d_->joints[static_cast<std::size_t>(e.joint)].name + "'";
  }
  event_.detail = what + (e.active ? "" : " cleared");
  // A cause the controller cannot leave by itself says what a person must do. A motor_fault
  // event carries the reply's fault bits in `measured`.
  const char* action = msg::persons_action(static_cast<int16_t>(e.code));
  const bool motors_recover = e.code == safety::FaultCode::MotorFault &&
                              !motor_needs_person(static_cast<uint8_t>(e.measured));
  if (e.active && e.reaction == safety::Reaction::Fault && action != nullptr && !motors_recover)
    event_.detail += ": a person must " + std::string(action);
  publish(std::string(msg::kChannelSafetyEvent), event_);
}

// CTRL_STATUS.attention: each latched cause no controller can leave by itself, with the joints
// it concerns where the state names them, and a latched operator's hold.
std::string Comms::attention() const {
  std::string out;
  auto add = [&](const std::string& what, const char* action) {
    if (!out.empty()) out += "; ";
    out += what + ": " + action;
  };
  const std::size_t n = d_->joints.size();
  auto joints = [&](auto pick) {
    std::string names;
    for (std::size_t j = 0; j < n; ++j)
      if (pick(j)) names += (names.empty() ? " on joint '" : "', '") + d_->joints[j].name;
    return names.empty() ? names : names + "'";
  };
  for (int16_t code = 0; code < 64; ++code) {
    if ((state_.fault_bits & (uint64_t{1} << code)) == 0) continue;
    const char* action = msg::persons_action(code);
    if (action == nullptr) continue;
    std::string where;
    if (code == safety_event_t::CODE_MOTOR_FAULT) {
      where = joints([&](std::size_t j) { return motor_needs_person(state_.motor_faults[j]); });
      if (where.empty()) continue;  // only latches the controller clears itself
    } else if (code == safety_event_t::CODE_POSITION_HARD_LIMIT) {
      where = joints([&](std::size_t j) {
        const robot::Limits& l = d_->joints[j].limits;
        return !(state_.q_rad[j] >= l.position_min_rad && state_.q_rad[j] <= l.position_max_rad);
      });
    }
    add(msg::safety_code_name(code) + where, action);
  }
  if (state_.held_by_command) add("held by an operator's HOLD", "send resume to release it");
  return out;
}

// CTRL_STATUS.reset_blocked: in FAULT, what a reset_fault now would be refused for.
std::string Comms::reset_blocked() const {
  const int j = state_.reset_block_joint;
  const std::string joint = j >= 0 && static_cast<std::size_t>(j) < d_->joints.size()
                                ? "joint '" + d_->joints[static_cast<std::size_t>(j)].name + "'"
                                : std::string("no joint");
  char values[96] = "";
  if (j >= 0 && static_cast<std::size_t>(j) < d_->joints.size()) {
    const auto k = static_cast<std::size_t>(j);
    std::snprintf(values, sizeof values, " (q %.4f rad, qd %.3f rad/s, %.1f C)", state_.q_rad[k],
                  state_.qd_rad_s[k], state_.temperature_C[k]);
  }
  switch (state_.reset_block) {
    case ResetBlock::None: return "";
    case ResetBlock::NotHeard: return "start-up has not heard from every joint";
    case ResetBlock::CausePresent:
      return std::string(msg::safety_code_name(static_cast<int16_t>(state_.reset_block_code))) +
             " raised this cycle" + (j >= 0 ? " on " + joint : std::string());
    case ResetBlock::OutsideLimits: return joint + " outside its hard limits" + values;
    case ResetBlock::NoReply: return joint + " did not reply this cycle";
    case ResetBlock::MovingOutsideBox:
      return "the end effector is outside the box and " + joint + " is moving" + values +
             ": reset once every joint is still";
  }
  return "";
}

void Comms::collect() {
  if (channels_->state.read(state_)) have_state_ = true;
  CycleSample s;
  while (channels_->samples.pop(s)) stats_.add(s);
  safety::Event e;
  const int64_t utime = msg::utime_now();
  while (channels_->events.pop(e)) publish_event(e, utime);
  // The cycles before a FAULT, for reading it later (docs/safety.md "Reading a FAULT").
  if (channels_->fault_record.read(fault_record_))
    std::fprintf(stderr, "rt_controller: %s", format_fault_record(fault_record_, *d_).c_str());
}

void Comms::publish_status(int64_t now_ns) {
  if (!have_state_) return;
  const int64_t utime = msg::utime_now();
  const std::size_t n = d_->joints.size();
  joint_state_.utime = utime;
  joint_state_.seq = seq_state_++;
  joint_state_.mode = static_cast<int8_t>(state_.mode);
  for (std::size_t j = 0; j < n; ++j) {
    joint_state_.q[j] = state_.q_rad[j];
    joint_state_.qd[j] = state_.qd_rad_s[j];
    joint_state_.tau[j] = state_.tau_Nm[j];
    joint_state_.temperature[j] = static_cast<float>(state_.temperature_C[j]);
  }
  publish(std::string(msg::kChannelState), joint_state_);

  status_.utime = utime;
  status_.seq = seq_status_++;
  status_.mode = static_cast<int8_t>(state_.mode);
  status_.session_id = state_.session_id;
  status_.fault_bits = static_cast<int64_t>(state_.fault_bits);
  status_.action_age_us = state_.action_age_ns < 0 ? -1 : state_.action_age_ns / 1000;
  status_.mocap_age_us = mocap_arrival_ns_ < 0 ? -1 : (now_ns - mocap_arrival_ns_) / 1000;
  status_.worst_reply_joint = state_.worst_reply_joint;
  status_.worst_reply_age_us =
      state_.worst_reply_joint < 0
          ? 0
          : static_cast<int64_t>(state_.worst_reply_missing_cycles * 1e6 / d_->rates.control_hz);
  status_.cycles = stats_.cycles();
  status_.overruns = stats_.overruns();
  status_.skipped_periods = stats_.skipped_periods();
  const Summary period = stats_.period(), latency = stats_.wakeup_latency(),
                compute = stats_.compute();
  status_.period_mean_us = period.mean_us;
  status_.period_p99_us = period.p99_us;
  status_.period_max_us = period.max_us;
  status_.wakeup_latency_mean_us = latency.mean_us;
  status_.wakeup_latency_p99_us = latency.p99_us;
  status_.wakeup_latency_max_us = latency.max_us;
  status_.compute_mean_us = compute.mean_us;
  status_.compute_p99_us = compute.p99_us;
  status_.compute_max_us = compute.max_us;
  stats_.start_interval();
  const double dt_us =
      last_status_ns_ < 0 ? 0.0 : static_cast<double>(now_ns - last_status_ns_) / 1000.0;
  for (std::size_t b = 0; b < d_->buses.size() && b < static_cast<std::size_t>(state_.n_buses);
       ++b) {
    const BusSnapshot& bs = state_.buses[b];
    status_.bus_state[b] = bs.state == static_cast<uint8_t>(hw::BusState::kBusOff)
                               ? controller_status_t::BUS_OFF
                           : bs.state == static_cast<uint8_t>(hw::BusState::kErrorPassive)
                               ? controller_status_t::BUS_ERROR_PASSIVE
                               : controller_status_t::BUS_ERROR_ACTIVE;
    status_.bus_frames_tx[b] = static_cast<int64_t>(bs.tx_frames);
    status_.bus_frames_rx[b] = static_cast<int64_t>(bs.rx_frames);
    status_.bus_errors[b] = static_cast<int64_t>(bs.errors);
    const uint64_t frames = bs.tx_frames + bs.rx_frames;
    const double cycles_worth =
        frames_per_cycle_[b] > 0
            ? static_cast<double>(frames - last_frames_[b]) / frames_per_cycle_[b]
            : 0.0;
    status_.bus_load[b] =
        dt_us > 0 ? static_cast<float>(cycles_worth * wire_us_per_cycle_[b] / dt_us) : 0.0F;
    last_frames_[b] = frames;
  }
  last_status_ns_ = now_ns;
  status_.rejected_action = action_gate_.refusals().total;
  status_.rejected_command = command_gate_.refusals().total;
  status_.rejected_mocap = rejected_mocap_;
  for (std::size_t k = 0; k < msg::kRejectReasons; ++k) {
    status_.rejected_action_by_reason[k] = action_gate_.refusals().by_reason[k];
    status_.rejected_command_by_reason[k] = command_gate_.refusals().by_reason[k];
  }
  status_.auth_enabled = config_.key.enabled() ? 1 : 0;
  status_.held_by_command = state_.held_by_command ? 1 : 0;
  status_.attention = attention();
  status_.reset_blocked = reset_blocked();
  status_.last_reject_reason =
      !action_gate_.refusals().last_reason.empty()    ? action_gate_.refusals().last_reason
      : !command_gate_.refusals().last_reason.empty() ? command_gate_.refusals().last_reason
                                                      : last_reject_reason_;
  publish(std::string(msg::kChannelControllerStatus), status_);
}

void Comms::publish_observation(int64_t now_ns) {
  if (!have_state_) return;
  const std::size_t n = d_->joints.size();
  obs_.utime = msg::utime_now();
  obs_.seq = seq_obs_++;
  obs_.session_id = state_.session_id;
  obs_.step = step_++;
  obs_.action_seq_applied = state_.action_seq_applied;
  obs_.mode = static_cast<int8_t>(state_.mode);
  obs_.fault_bits = static_cast<int64_t>(state_.fault_bits);
  obs_.held_by_command = state_.held_by_command ? 1 : 0;
  for (std::size_t j = 0; j < n; ++j) {
    obs_.q[j] = state_.q_rad[j];
    obs_.qd[j] = state_.qd_rad_s[j];
  }
  const Pose ee = kinematics_->ee_pose(state_.q_rad.data());
  std::copy(ee.pos_m.begin(), ee.pos_m.end(), obs_.ee_pos);
  std::copy(ee.quat_wxyz.begin(), ee.quat_wxyz.end(), obs_.ee_quat);
  const int64_t age_ns = mocap_arrival_ns_ < 0 ? -1 : now_ns - mocap_arrival_ns_;
  const auto stale_ns = static_cast<int64_t>(d_->watchdogs.mocap_stale_ms * 1e6);
  obs_.object_valid = (mocap_.valid != 0 && age_ns >= 0 && age_ns < stale_ns) ? 1 : 0;
  obs_.object_age_us = age_ns < 0 ? -1 : age_ns / 1000;
  std::copy(std::begin(mocap_.pos), std::end(mocap_.pos), obs_.object_pos);
  std::copy(std::begin(mocap_.quat), std::end(mocap_.quat), obs_.object_quat);
  publish(std::string(msg::kChannelObservation), obs_);
}

bool Comms::exchange_observation(int64_t now_ns, int timeout_ms) {
  const int64_t step = step_;
  publish_observation(now_ns);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (answered_step_ < step) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    if (!wait_inbound(static_cast<int>(std::min<int64_t>(left, 50)), now_ns)) return false;
  }
  return true;
}

bool Comms::wait_for_command(int64_t now_ns, int timeout_ms) {
  const int64_t before = commands_accepted_;
  const int64_t refused_before = command_gate_.refusals().total;
  publish_observation(now_ns);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  // A refused command ends the wait too: the loop goes on and its CTRL_STATUS tells the sender
  // (a host with the wrong key learns it from the refusal counters at once).
  while (commands_accepted_ == before && command_gate_.refusals().total == refused_before) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    if (!wait_inbound(static_cast<int>(std::min<int64_t>(left, 50)), now_ns)) return false;
  }
  return true;
}

}  // namespace mtrf::rt
