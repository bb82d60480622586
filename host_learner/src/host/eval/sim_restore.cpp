#include "mtrf/host/sim_restore.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace mtrf::host {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kRetry = std::chrono::milliseconds(250);

bool same_state(const sim_command_t& a, const sim_command_t& b) {
  if (a.qpos.size() != b.qpos.size() || a.qvel.size() != b.qvel.size()) return false;
  auto close = [](double x, double y) { return std::abs(x - y) <= 1e-12 * (1.0 + std::abs(y)); };
  return std::equal(a.qpos.begin(), a.qpos.end(), b.qpos.begin(), close) &&
         std::equal(a.qvel.begin(), a.qvel.end(), b.qvel.begin(), close);
}

int8_t mode_of(const RobotEnv& env) {
  return env.status() ? env.status()->mode : -1;
}

}  // namespace

void SimRestore::restore_to_idle(const sim_command_t& state) {
  RobotEnv& env = *env_;
  // 1. Freeze physics, then FAULT (the estop's hold). The teleport below makes every joint it
  // moves far fault on an encoder spike, which damps that joint; the reset re-seeds every
  // setpoint from the measured (restored) state, so nothing depends on how FAULT held.
  env.send_sim_command(msg::make_sim_command(sim_command_t::VERB_PAUSE));
  env.send_command(command_t::VERB_ESTOP);
  const int8_t mode = mode_of(env);
  if (env.has_observation() && env.last_observation().session_id == env.session_id() &&
      (mode == controller_status_t::MODE_RUNNING || mode == controller_status_t::MODE_HOLD)) {
    // A lockstep controller waits for the answer to its last observation: a hold action (no
    // group follows) lets it go on at once; the estop before it is applied first.
    const observation_t& obs = env.last_observation();
    action_t hold = msg::make_action(env.layout());
    hold.enable_mask = 0;
    const auto n_hand = static_cast<std::size_t>(env.layout().n_hand_joints);
    std::copy(obs.q.end() - static_cast<std::ptrdiff_t>(n_hand), obs.q.end(),
              hold.hand_q_target.begin());
    std::copy(std::begin(obs.ee_pos), std::end(obs.ee_pos), hold.ee_pos_target);
    std::copy(std::begin(obs.ee_quat), std::end(obs.ee_quat), hold.ee_quat_target);
    env.send_action(obs, hold);
  }
  env.wait_until([&] { return mode_of(env) == controller_status_t::MODE_FAULT; },
                 "FAULT after the restore's estop");
  std::int64_t seen = env.sim_states_received();
  double last_time = NAN;
  double paused_time = NAN;
  env.wait_until(
      [&] {
        if (env.sim_states_received() == seen) return false;
        seen = env.sim_states_received();
        const double t = env.sim_state()->value;
        const bool frozen = t == last_time;
        last_time = t;
        if (frozen) paused_time = t;
        return frozen;
      },
      "SIM_STATE showing physics paused (sim_bridge's PAUSE)");

  // 2. The archived state, confirmed by the sim's own record of it.
  sim_command_t set = state;
  set.verb = sim_command_t::VERB_SET_STATE;
  env.send_sim_command(set);
  ++restores_;
  seen = env.sim_states_received();
  env.wait_until(
      [&] {
        if (env.sim_states_received() == seen) return false;
        seen = env.sim_states_received();
        return env.sim_state()->value == paused_time && same_state(*env.sim_state(), state);
      },
      "SIM_STATE equal to the restored state (sim_bridge's SET_STATE)");
  const std::int64_t status_seq = env.status()->seq;
  env.wait_until([&] { return env.status()->seq >= status_seq + 2; },
                 "controller status after the restore");

  // 3. Back to IDLE, holding the restored pose.
  env.send_command(command_t::VERB_RESET_FAULT);
  auto retry_at = Clock::now() + kRetry;
  env.wait_until(
      [&] {
        if (mode_of(env) == controller_status_t::MODE_IDLE) return true;
        if (Clock::now() > retry_at) {
          env.send_command(command_t::VERB_RESET_FAULT);
          retry_at += kRetry;
        }
        return false;
      },
      "IDLE after reset_fault (is the archived state inside the hard limits?)");
}

observation_t SimRestore::restore_and_start(const sim_command_t& state, std::int64_t session_id) {
  restore_to_idle(state);
  env_->start_session(session_id);
  observation_t first = env_->next_observation();  // physics still paused: q is the restored q
  env_->send_sim_command(msg::make_sim_command(sim_command_t::VERB_RESUME));
  return first;
}

void SimRestore::restore_and_idle(const sim_command_t& state) {
  restore_to_idle(state);
  env_->send_sim_command(msg::make_sim_command(sim_command_t::VERB_RESUME));
}

}  // namespace mtrf::host
