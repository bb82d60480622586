#pragma once
// Test helper: the host side of a sim-in-the-loop test, over real UDP multicast (LCM): reads
// controller_status_t and observation_t, sends commands, actions and sim commands.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "mtrf/hw/protocol.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/description.hpp"

namespace mtrf::testing {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

// A motor reply's torque is rounded to the wire's resolution (hw/protocol.hpp): a torque clamped
// at its limit reads up to half a step above it, plus 1 nN·m for the arithmetic.
inline double reply_torque_rounding_Nm(const robot::Limits& l) {
  namespace p = hw::protocol;
  return p::reply_torque_half_step_Nm(p::scale_class_for(l.torque_Nm, l.velocity_rad_s)) + 1e-9;
}

class Host {
 public:
  explicit Host(const robot::Description& d)
      : d_(d), layout_(robot::to_message_layout(d)), lcm_(kUrl) {
    for (const auto& joint : d.joints)
      torque_rounding_Nm_.push_back(reply_torque_rounding_Nm(joint.limits));
    lcm_.subscribe(msg::channel(d.id, msg::kChannelControllerStatus), &Host::on_status, this);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelState), &Host::on_state, this)
        ->setQueueCapacity(1000);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelObservation), &Host::on_obs, this);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelSafetyEvent), &Host::on_event, this)
        ->setQueueCapacity(1000);
  }
  bool good() { return lcm_.good(); }
  double nearest_limit_of(std::size_t j) const {
    return j < nearest_limit_rad.size() ? nearest_limit_rad[j] : HUGE_VAL;
  }
  void spin(std::chrono::milliseconds for_at_most) {
    lcm_.handleTimeout(static_cast<int>(for_at_most.count()));
  }
  // Spins until pred() or the wall-clock deadline; true if pred() held.
  template <class Pred>
  bool spin_until(Pred pred, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (!pred()) {
      if (Clock::now() > until) return false;
      spin(20ms);
    }
    return true;
  }
  void sim(int8_t verb, int8_t fault, const std::string& target, double value, double duration_s) {
    sim_command_t c = msg::make_sim_command(verb);
    c.utime = 1;
    c.seq = sim_seq_++;
    c.fault = fault;
    c.target = target;
    c.value = value;
    c.duration_s = duration_s;
    lcm_.publish(msg::channel(d_.id, msg::kChannelSimCommand), &c);
  }
  void command(int8_t verb, int64_t session) {
    command_t c = msg::make_command(verb, session);
    c.utime = 1;
    c.seq = command_seq_++;
    lcm_.publish(msg::channel(d_.id, msg::kChannelCommand), &c);
  }
  void act(const observation_t& seen, const std::vector<double>& hand_targets, int64_t session) {
    action_t a = msg::make_action(layout_);
    a.utime = 1;
    a.seq = action_seq_++;
    a.session_id = session;
    a.obs_step = seen.step;
    a.hand_q_target = hand_targets;
    std::copy(std::begin(seen.ee_pos), std::end(seen.ee_pos), a.ee_pos_target);  // arm holds still
    std::copy(std::begin(seen.ee_quat), std::end(seen.ee_quat), a.ee_quat_target);
    lcm_.publish(msg::channel(d_.id, msg::kChannelAction), &a);
  }
  std::optional<controller_status_t> status;
  std::vector<std::string> events;  // safety_event_t.detail with the mode change, in arrival order
  // Worst limit excess seen in any joint_state_t: measured torque over the joint's torque limit
  // beyond the reply's rounding (N·m) and measured position beyond its hard range (rad), with
  // the joint that did it.
  double worst_torque_excess_Nm = 0, worst_position_excess_rad = 0;
  std::string worst_joint;
  // Fastest measured |qd| as a fraction of the joint's velocity limit, and that joint.
  double worst_velocity_fraction = 0;
  std::string worst_velocity_joint;
  std::vector<double> peak_velocity_fraction;  // the same per joint (description order)
  // Readings of these joints (description indices) are left out of the worst values above while
  // a fault corrupts them on the wire: a reply with a flipped payload bit can pass the rolling
  // counter and carry a position or torque no joint has (the controller faults on it, and its
  // STATE reports what it measured). The soak judge excuses the same readings.
  void excuse_readings_of(const std::vector<int>& joints) {
    excused_.assign(d_.joints.size(), false);
    for (int j : joints) excused_.at(static_cast<std::size_t>(j)) = true;
  }
  void stop_excusing() { excused_.clear(); }
  // Forgets the worst values above (to judge one stretch of a test).
  void reset_worst() {
    worst_torque_excess_Nm = worst_position_excess_rad = worst_velocity_fraction = 0;
    worst_joint.clear();
    worst_velocity_joint.clear();
    peak_velocity_fraction.assign(d_.joints.size(), 0.0);
  }
  // Closest approach of any joint to its hard range (rad, negative: outside), per joint index:
  // shows whether a test actually brought a joint to its stop.
  std::vector<double> nearest_limit_rad;
  int64_t states = 0;
  std::vector<double> q_measured;  // q of the newest joint_state_t (rad)
  std::string state_rejected;      // why the newest refused joint_state_t was refused
  std::optional<observation_t> obs;
  int64_t obs_count = 0;

 private:
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    controller_status_t s;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, s))
      status = s;
  }
  void on_event(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    safety_event_t e;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_,
                                 e)) {
      events.push_back(e.detail + " (" + std::to_string(e.mode_before) + "->" +
                       std::to_string(e.mode_after) + ")");
    }
  }
  void on_state(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    joint_state_t s;
    if (msg::Verdict v = msg::decode_and_validate(
            rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, s);
        !v) {
      state_rejected = v.reason();
      return;
    }
    ++states;
    q_measured = s.q;
    nearest_limit_rad.resize(d_.joints.size(), HUGE_VAL);
    peak_velocity_fraction.resize(d_.joints.size(), 0.0);
    for (std::size_t j = 0; j < d_.joints.size(); ++j) {
      if (!excused_.empty() && excused_[j]) continue;
      const auto& l = d_.joints[j].limits;
      const double tau = std::abs(s.tau[j]) - l.torque_Nm - torque_rounding_Nm_[j];
      const double pos = std::max(s.q[j] - l.position_max_rad, l.position_min_rad - s.q[j]);
      nearest_limit_rad[j] = std::min(nearest_limit_rad[j], -pos);
      if (tau > worst_torque_excess_Nm) {
        worst_torque_excess_Nm = tau;
        worst_joint = d_.joints[j].name;
      }
      if (pos > worst_position_excess_rad) {
        worst_position_excess_rad = pos;
        worst_joint = d_.joints[j].name;
      }
      const double v = std::abs(s.qd[j]) / l.velocity_rad_s;
      peak_velocity_fraction[j] = std::max(peak_velocity_fraction[j], v);
      if (v > worst_velocity_fraction) {
        worst_velocity_fraction = v;
        worst_velocity_joint = d_.joints[j].name;
      }
    }
  }
  void on_obs(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    observation_t o;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_,
                                 o)) {
      obs = o;
      ++obs_count;
    }
  }
  const robot::Description& d_;
  std::vector<bool> excused_;               // per joint, empty = none (see excuse_readings_of)
  std::vector<double> torque_rounding_Nm_;  // reply_torque_rounding_Nm per joint
  msg::Layout layout_;
  lcm::LCM lcm_;
  int64_t command_seq_ = 0;
  int64_t action_seq_ = 0;
  int64_t sim_seq_ = 0;
};

// The safety events a Host recorded, for failure messages (clamps left out: they are many).
inline std::string join_events(const std::vector<std::string>& events) {
  std::string out;
  for (const auto& e : events)
    if (e.find("clamp") == std::string::npos) out += (out.empty() ? "" : "; ") + e;
  return out.empty() ? "none" : out;
}

inline std::string log_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mtrf_" + name + "_" + std::to_string(getpid()) + ".log"))
      .string();
}

}  // namespace mtrf::testing
