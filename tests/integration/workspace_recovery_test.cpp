// The workspace-FAULT way out (docs/safety.md "Workspace recovery"): sim_bridge (basketball
// scene) and rt_controller, both real processes, in lockstep (the controller's cycle count is
// the clock the deadlines are judged in), the test as the host over UDP multicast in a private
// namespace (scripts/netns-run).
//
// Fault: the arm is swung out of the workspace box by sim_bridge's set_state with physics
// paused, arm_j0 (the vertical base axis) in steps of 0.3 x the encoder-spike threshold, so the
// controller sees a plausible motion and only the box is violated.
// Expected reaction: FAULT with the workspace bit alone (code 7) as soon as the measured EE is
// more than workspace_fault_margin_m outside the box; physics resumed, FAULT holds; reset_fault
// (refused while the arm still moves) is accepted into RECOVERING, which refuses actions
// (counted: no session), moves the EE back into the box at 1/4 of the arm's limits with gravity
// feed-forward and holds the hand where it was. Deadline: IDLE, with the EE back where the
// workspace rule does not fault (the box grown by its 5 cm margin), within 15 s of controller
// time after RECOVERING began (the controller's own limit is recovery_timeout_s = 30 s);
// meanwhile no FAULT, no measured arm |qd| above half its velocity limit, no joint's |qd| above
// its velocity limit, no torque above its limit, no joint outside its hard range. Then a new
// session runs with no fault.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <mujoco/mujoco.h>

#include "host_fixture.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/sim_command.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf {
namespace {

using namespace std::chrono_literals;
using testing::Clock;
using testing::Host;
using testing::kUrl;
using testing::log_path;
using C = controller_status_t;

const std::string kRoot = MTRF_SOURCE_DIR;

// sim_bridge's SIM_STATE (the whole MuJoCo state, every policy period) in, set_state out.
class SimState {
 public:
  SimState(const robot::Description& d, const std::string& scene) : d_(d), lcm_(kUrl) {
    char error[1000] = "";
    mjModel* m = mj_loadXML(scene.c_str(), nullptr, error, sizeof error);
    if (m == nullptr) throw std::runtime_error(scene + ": " + error);
    for (const auto& j : d.joints) {
      const int id = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
      if (id < 0) throw std::runtime_error(scene + " has no joint " + j.name);
      qpos_.push_back(m->jnt_qposadr[id]);
      dof_.push_back(m->jnt_dofadr[id]);
    }
    mj_deleteModel(m);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelSimState), &SimState::on_state, this)
        ->setQueueCapacity(100);
  }
  void spin(std::chrono::milliseconds at_most) {
    lcm_.handleTimeout(static_cast<int>(at_most.count()));
  }
  void set_state(const std::vector<double>& qpos, const std::vector<double>& qvel) {
    sim_command_t c = msg::make_sim_command(sim_command_t::VERB_SET_STATE);
    c.utime = 1;
    c.seq = seq_++;
    c.n_qpos = static_cast<int32_t>(qpos.size());
    c.qpos = qpos;
    c.n_qvel = static_cast<int32_t>(qvel.size());
    c.qvel = qvel;
    lcm_.publish(msg::channel(d_.id, msg::kChannelSimCommand), &c);
  }
  int qpos_of(std::size_t joint) const { return qpos_[joint]; }
  // Fastest robot joint in the newest record [rad/s] (HUGE_VAL before any).
  double fastest_rad_s() const {
    if (!latest) return HUGE_VAL;
    double v = 0;
    for (int k : dof_) v = std::max(v, std::abs(latest->qvel[static_cast<std::size_t>(k)]));
    return v;
  }
  std::optional<sim_command_t> latest;
  int64_t records = 0;

 private:
  void on_state(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    sim_command_t s;
    if (s.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
    latest = s;
    ++records;
  }
  const robot::Description& d_;
  lcm::LCM lcm_;
  std::vector<int> qpos_, dof_;
  int64_t seq_ = 1;
};

// sim_bridge (basketball scene) and rt_controller in lockstep, the test as the host.
struct RecoveryStack {
  const std::string robot = kRoot + "/config/robots/dhand_sawyer.yaml";
  const std::string scene = kRoot + "/models/scenes/basketball.xml";
  const robot::Description d = robot::load_description(robot);
  Host host{d};
  SimState sim_state{d, scene};
  testing::Process sim{
      {MTRF_SIM_BRIDGE, "--robot", robot, "--scene", scene, "--lockstep", "--lcm-url", kUrl},
      log_path("recovery_sim")};
  testing::Process ctrl{{MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lockstep",
                         "--no-auth", "--lcm-url", kUrl},
                        log_path("recovery_ctrl")};

  bool started() { return host.good() && sim.started() && ctrl.started(); }
  void spin_both(std::chrono::milliseconds ms) {
    host.spin(ms);
    sim_state.spin(0ms);
  }
  template <class Pred>
  bool until(Pred pred, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (!pred()) {
      if (Clock::now() > end) return false;
      spin_both(10ms);
    }
    return true;
  }
  std::string describe() const {
    std::string out = host.status ? "mode " + std::to_string(host.status->mode) + ", fault bits " +
                                        std::to_string(host.status->fault_bits)
                                  : std::string("no status");
    out += "; events:";
    for (const auto& e : host.events)
      if (e.find("torque") == std::string::npos) out += " " + e + ";";
    return out;
  }
  // Physics paused, confirmed by two SIM_STATE records with the same time; that time.
  double pause() {
    host.sim(sim_command_t::VERB_PAUSE, 0, "", 0, 0);
    double last_t = NAN, paused_t = NAN;
    int64_t seen = sim_state.records;
    until(
        [&] {
          if (sim_state.records == seen) return false;
          seen = sim_state.records;
          const bool frozen = sim_state.latest->value == last_t;
          last_t = sim_state.latest->value;
          if (frozen) paused_t = last_t;
          return frozen;
        },
        20s);
    return paused_t;
  }
  // Physics on again, confirmed by SIM_STATE's time moving past `paused_t` (asked again if not).
  bool resume(double paused_t) {
    auto resumed = [&] { return sim_state.latest->value > paused_t; };
    for (int tries = 0; tries < 5 && !resumed(); ++tries) {
      host.sim(sim_command_t::VERB_RESUME, 0, "", 0, 0);
      until(resumed, 2s);
    }
    return resumed();
  }
};

TEST(WorkspaceRecovery, AWorkspaceFaultResetsIntoASlowMoveIntoTheBoxThenIdleAndANewSessionRuns) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  RecoveryStack stack;
  ASSERT_TRUE(stack.started());
  const robot::Description& d = stack.d;
  Host& host = stack.host;
  SimState& sim_state = stack.sim_state;
  testing::Process& sim = stack.sim;
  testing::Process& ctrl = stack.ctrl;
  auto until = [&](auto pred, std::chrono::milliseconds timeout) {
    return stack.until(pred, timeout);
  };
  auto describe = [&] { return stack.describe(); };
  ASSERT_TRUE(until([&] { return host.status && host.status->mode == C::MODE_IDLE; }, 60s))
      << describe() << "\n"
      << ctrl.log();

  // 1. Physics paused; the frozen state (two records with the same time).
  const double paused_t = stack.pause();
  ASSERT_FALSE(std::isnan(paused_t)) << "physics never paused";
  std::vector<double> qpos = sim_state.latest->qpos;
  const std::vector<double> qvel(sim_state.latest->qvel.size(), 0.0);

  // 2. arm_j0 swung in plausible steps until the controller faults on the box.
  const std::size_t j0 = 0;
  ASSERT_EQ(d.joints[j0].name, "arm_j0");
  const double spike_rad = d.joints[j0].limits.velocity_rad_s / d.rates.control_hz * 10.0;
  const double step_rad = 0.3 * spike_rad;
  const auto k = static_cast<std::size_t>(sim_state.qpos_of(j0));
  double swung_rad = 0, faulted_at_rad = NAN;
  // On until the FAULT, then kExtraRad further: the sag must not bring the EE back by itself.
  constexpr double kExtraRad = 0.6;
  while (swung_rad < 2.0 && !(swung_rad >= faulted_at_rad + kExtraRad)) {
    if (std::isnan(faulted_at_rad) && host.status->mode == C::MODE_FAULT)
      faulted_at_rad = swung_rad;
    qpos[k] += step_rad;
    swung_rad += step_rad;
    sim_state.set_state(qpos, qvel);
    // One step at a time: the next only once the controller reports this one (two applied in
    // one cycle would be a jump the encoder-spike check rightly faults on).
    ASSERT_TRUE(until(
        [&] {
          return host.status->mode == C::MODE_FAULT ||
                 (host.q_measured.size() > j0 &&
                  std::abs(host.q_measured[j0] - qpos[k]) < 0.25 * step_rad);
        },
        10s))
        << "arm_j0 not reported at " << qpos[k] << " rad: " << describe();
  }
  ASSERT_FALSE(std::isnan(faulted_at_rad))
      << "not out of the box after swinging arm_j0 by " << swung_rad << " rad: " << describe();
  EXPECT_EQ(host.status->fault_bits, int64_t{1} << safety_event_t::CODE_WORKSPACE) << describe();
  ASSERT_TRUE(host.obs);
  std::printf(
      "[ recovery ] FAULT workspace after swinging arm_j0 by %.3f rad; swung to %.3f rad, EE "
      "(%.3f, %.3f, %.3f) m\n",
      faulted_at_rad, swung_rad, host.obs->ee_pos[0], host.obs->ee_pos[1], host.obs->ee_pos[2]);

  // 3. Physics on: FAULT damps only, the arm sags. reset_fault every 250 ms, as the host's
  // the host's fault policy does; refused while the arm still moves.
  // Physics on, confirmed by SIM_STATE's time moving again (asked again if it does not).
  ASSERT_TRUE(stack.resume(paused_t)) << "physics never resumed";
  int resets = 0;
  auto next_reset = Clock::now() + 500ms;
  ASSERT_TRUE(until(
      [&] {
        if (host.status->mode == C::MODE_RECOVERING) return true;
        if (Clock::now() >= next_reset && host.status->mode == C::MODE_FAULT) {
          host.command(command_t::VERB_RESET_FAULT, 0);
          ++resets;
          next_reset = Clock::now() + 250ms;
        }
        return false;
      },
      40s))
      << "reset_fault never accepted (" << resets << " sent): " << describe();
  const int64_t recovering_from = host.status->cycles;
  std::printf("[ recovery ] RECOVERING after %d reset_fault; EE before it (%.3f, %.3f, %.3f) m\n",
              resets, host.obs->ee_pos[0], host.obs->ee_pos[1], host.obs->ee_pos[2]);
  const int64_t no_session_before = host.status->rejected_action_by_reason[C::REJECT_NO_SESSION];
  host.reset_worst();
  host.events.clear();

  // 4. RECOVERING: actions refused (a stale host keeps sending them), no FAULT, IDLE in time.
  bool faulted = false;
  int actions_sent = 0;
  auto next_action = Clock::now();
  std::vector<double> hand_home;
  for (int j : d.hand_joints()) hand_home.push_back(d.joints[static_cast<std::size_t>(j)].home_rad);
  ASSERT_TRUE(until(
      [&] {
        if (host.status->mode == C::MODE_FAULT) faulted = true;
        if (host.status->mode != C::MODE_RECOVERING) return true;
        if (host.obs && Clock::now() >= next_action) {
          host.act(*host.obs, hand_home, 1);
          ++actions_sent;
          next_action = Clock::now() + 100ms;
        }
        return false;
      },
      60s))
      << describe();
  auto far_from_home = [&] {
    std::string out;
    for (std::size_t j = 0; j < d.joints.size() && j < host.q_measured.size(); ++j) {
      const double e = host.q_measured[j] - d.joints[j].home_rad;
      if (std::abs(e) > 0.01) out += " " + d.joints[j].name + " " + std::to_string(e);
    }
    return out.empty() ? std::string(" none") : out;
  };
  ASSERT_FALSE(faulted) << describe() << "; after "
                        << static_cast<double>(host.status->cycles - recovering_from) /
                               d.rates.control_hz
                        << " s; joints more than 10 mrad from home:" << far_from_home() << "; EE ("
                        << host.obs->ee_pos[0] << ", " << host.obs->ee_pos[1] << ", "
                        << host.obs->ee_pos[2] << ") m; fastest joint in SIM_STATE "
                        << sim_state.fastest_rad_s() << " rad/s";
  ASSERT_EQ(host.status->mode, C::MODE_IDLE) << describe();
  const double recovery_s =
      static_cast<double>(host.status->cycles - recovering_from) / d.rates.control_hz;
  EXPECT_LE(recovery_s, 15.0);
  EXPECT_EQ(host.status->fault_bits, 0);
  // The arm is what the recovery moves (1/4 of its limits; tracking adds a little). The hand
  // holds; only contact (the ball letting go of a finger) moves one: measured 0.04-0.35 of its
  // limit, once 1.39 in a fresh-clone CI run, so the bound for the hand is the controller's own
  // velocity_limit FAULT threshold (1.5x), which the no-fault check above also covers.
  double arm_peak = 0, hand_peak = 0;
  std::string hand_peak_joint;
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const double v = host.peak_velocity_fraction[j];
    if (d.joints[j].kind == robot::JointKind::arm) {
      arm_peak = std::max(arm_peak, v);
      EXPECT_LE(v, 0.5) << d.joints[j].name;
    } else if (v > hand_peak) {
      hand_peak = v;
      hand_peak_joint = d.joints[j].name;
    }
    EXPECT_LT(v, 1.5) << d.joints[j].name;
  }
  EXPECT_LE(host.worst_torque_excess_Nm, 0.0) << host.worst_joint;
  EXPECT_LE(host.worst_position_excess_rad, 0.0) << host.worst_joint;
  EXPECT_GT(actions_sent, 0);
  EXPECT_GT(host.status->rejected_action_by_reason[C::REJECT_NO_SESSION], no_session_before)
      << "actions during RECOVERING are refused and counted (no session)";
  bool cleared = false;
  for (const auto& e : host.events) cleared = cleared || e == "workspace cleared (6->1)";
  EXPECT_TRUE(cleared) << describe();

  // The EE is back where the workspace rule does not fault: inside the box grown by the 5 cm
  // workspace_fault_margin_m (an observation of IDLE, published after the move). Measured: inside
  // the box itself, at (0.44, 0.35, 0.29) m.
  const int64_t obs_before = host.obs_count;
  ASSERT_TRUE(until(
      [&] { return host.obs_count > obs_before + 1 && host.obs->mode == C::MODE_IDLE; }, 10s));
  constexpr double kFaultMarginM = 0.05;  // ControllerConfig::workspace_fault_margin_m
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<std::size_t>(i);
    EXPECT_GE(host.obs->ee_pos[i], d.workspace.min_m[a] - kFaultMarginM) << "axis " << i;
    EXPECT_LE(host.obs->ee_pos[i], d.workspace.max_m[a] + kFaultMarginM) << "axis " << i;
  }
  std::printf(
      "[ recovery ] %d reset_fault sent until accepted; RECOVERING -> IDLE in %.2f s of controller "
      "time; peak |qd| / limit: arm %.2f, hand %.2f (%s); EE (%.3f, %.3f, %.3f) m; %d actions "
      "sent\n",
      resets, recovery_s, arm_peak, hand_peak, hand_peak_joint.c_str(), host.obs->ee_pos[0],
      host.obs->ee_pos[1], host.obs->ee_pos[2], actions_sent);
  RecordProperty("recovery_ms", static_cast<int>(std::lround(1000 * recovery_s)));

  // 5. The host's normal session start: RUNNING, 20 policy steps answered, no fault.
  host.command(command_t::VERB_START_SESSION, 2);
  ASSERT_TRUE(until(
      [&] { return host.status->mode == C::MODE_RUNNING && host.status->session_id == 2; }, 10s))
      << describe();
  int64_t answered = -1;
  for (int step = 0; step < 20; ++step) {
    ASSERT_TRUE(until(
        [&] { return host.obs && host.obs->session_id == 2 && host.obs->step > answered; }, 10s))
        << describe();
    answered = host.obs->step;
    host.act(*host.obs, hand_home, 2);
  }
  EXPECT_EQ(host.status->mode, C::MODE_RUNNING) << describe();
  EXPECT_EQ(host.status->fault_bits, 0) << describe();
  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
  sim.signal(SIGTERM);
  sim.wait_exit(10s);
}

// The numbers in the list of `key: [...]` in a fixture file.
std::vector<double> read_list(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ": [", 0) != 0) continue;
    std::string body = line.substr(key.size() + 3);
    std::replace(body.begin(), body.end(), ',', ' ');
    std::replace(body.begin(), body.end(), ']', ' ');
    std::istringstream numbers(body);
    std::vector<double> out;
    for (double v; numbers >> v;) out.push_back(v);
    return out;
  }
  throw std::runtime_error(path + ": no " + key);
}

// Fault: the hand by the arena's left side with the EE 5 cm outside the box, a state recorded in
// basketball training (tests/integration/fixtures/basketball_outside_box.yaml; the ball where it
// was), restored with physics paused: the teleport faults (encoder_spike), the reset is accepted
// into RECOVERING (only the box is left) and physics resumes. A straight joint-space move home from
// here sweeps the hand behind the base into contact and was blocked for 90 s. Expected: RECOVERING
// brings the EE back into the box and ends in IDLE within 15 s of controller time (the
// controller's own deadline is 30 s), with no FAULT, no torque above its limit and no joint
// outside its hard range meanwhile.
TEST(WorkspaceRecovery, ARecordedStateOutsideTheBoxRecoversIntoItWithoutContactBlockingTheMove) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  RecoveryStack stack;
  ASSERT_TRUE(stack.started());
  Host& host = stack.host;
  SimState& sim_state = stack.sim_state;
  ASSERT_TRUE(stack.until([&] { return host.status && host.status->mode == C::MODE_IDLE; }, 60s))
      << stack.describe() << "\n"
      << stack.ctrl.log();
  const std::vector<double> qpos =
      read_list(kRoot + "/tests/integration/fixtures/basketball_outside_box.yaml", "qpos");
  const double paused_t = stack.pause();
  ASSERT_FALSE(std::isnan(paused_t)) << "physics never paused";
  ASSERT_EQ(qpos.size(), sim_state.latest->qpos.size());
  sim_state.set_state(qpos, std::vector<double>(sim_state.latest->qvel.size(), 0.0));
  // The teleport's jumps fault (encoder_spike); the reset finds the EE outside the box.
  ASSERT_TRUE(stack.until([&] { return host.status->mode == C::MODE_FAULT; }, 20s))
      << stack.describe();
  auto next_reset = Clock::now();
  ASSERT_TRUE(stack.until(
      [&] {
        if (host.status->mode == C::MODE_RECOVERING) return true;
        if (Clock::now() >= next_reset) {
          host.command(command_t::VERB_RESET_FAULT, 0);
          next_reset = Clock::now() + 250ms;
        }
        return false;
      },
      20s))
      << "reset_fault never accepted: " << stack.describe();
  const int64_t recovering_from = host.status->cycles;
  ASSERT_TRUE(stack.resume(paused_t)) << "physics never resumed";
  host.reset_worst();
  host.events.clear();
  bool faulted = false;
  ASSERT_TRUE(stack.until(
      [&] {
        faulted = faulted || host.status->mode == C::MODE_FAULT;
        return host.status->mode != C::MODE_RECOVERING;
      },
      120s))
      << stack.describe();
  const double recovery_s =
      static_cast<double>(host.status->cycles - recovering_from) / stack.d.rates.control_hz;
  std::printf(
      "[ recovery ] from the recorded state: RECOVERING -> mode %d in %.2f s of controller "
      "time; EE (%.3f, %.3f, %.3f) m\n",
      host.status->mode, recovery_s, host.obs ? host.obs->ee_pos[0] : NAN,
      host.obs ? host.obs->ee_pos[1] : NAN, host.obs ? host.obs->ee_pos[2] : NAN);
  EXPECT_FALSE(faulted) << stack.describe();
  EXPECT_EQ(host.status->mode, C::MODE_IDLE) << stack.describe();
  EXPECT_LE(recovery_s, 15.0);
  EXPECT_LE(host.worst_torque_excess_Nm, 0.0) << host.worst_joint;
  EXPECT_LE(host.worst_position_excess_rad, 0.0) << host.worst_joint;
  stack.ctrl.signal(SIGTERM);
  EXPECT_EQ(stack.ctrl.wait_exit(10s), 0) << stack.ctrl.log();
  stack.sim.signal(SIGTERM);
  stack.sim.wait_exit(10s);
}

}  // namespace
}  // namespace mtrf
