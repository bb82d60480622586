// The controller killed while it drives the robot (issue 8, docs/safety.md "Motor side"):
// realtime mode (the sim paced by the wall clock; lockstep would stop the sim's clock with the
// controller), dhand_sawyer (23 motors on 3 buses), real processes over the shared-memory buses,
// the test as the host over UDP multicast in a private namespace (scripts/netns-run).
//
// Fault: rt_controller SIGKILLed while it holds the robot RUNNING.
// Expected reaction: the motor firmware's command watchdog: every motor latches COMMAND_TIMEOUT
// and applies zero torque when no command arrived for motor_timeout_ms = 25 ms. Deadline judged
// from sim_bridge's own report ("motor 'X' latched COMMAND_TIMEOUT at t = ..., ... ms after its
// last command at t = ..."): in the motors' clock (the sim's time), the latch comes no earlier
// than 25 ms and within 25 ms + one physics step (1 ms: the watchdog is checked every step, the
// resolution of the report). Then, once the limp robot lies still on its stops (RestWatch), a
// restarted controller clears the latches (ENABLE) and reaches IDLE with no fault and no
// reset_fault, and a new session runs on it; no STATE shows a joint beyond its hard range
// (1 mrad of stop compliance).
//
// Robust to this VM (no PREEMPT_RT, 2 shared vCPUs, wake-ups up to ~20 ms late): the deadline is
// judged in sim time, which advances one period per sim cycle whatever the scheduling (a late
// sim catches up, its motors never see a gap that the wire did not have); the wall clock only
// bounds loosely that the latches follow the kill. Widened, because they are not under test
// and a 20 ms stall trips them with FAULT: the controller's reply and overrun watchdogs, and the
// host action timeouts (this test's host is a normal-priority process). The motor timeout,
// which is under test, keeps its 25 ms. A motor timeout before the kill (a controller stall of
// more than 25 ms: the watchdog doing its job, but not the fault under test) restarts the
// attempt, at most twice, reported.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <mujoco/mujoco.h>

#include "host_fixture.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"
#include "robot_file.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Clock;
using testing::Host;
using testing::kUrl;
using testing::log_path;
using C = controller_status_t;

const std::string kRoot = MTRF_SOURCE_DIR;

// dhand_sawyer.yaml with the watchdogs that are not under test widened (see the header): the
// timing ones (robot_file.hpp) and the host's action timeouts; the motor watchdog keeps its 25 ms.
std::string robot_file_for_kill_test(const fs::path& dir) {
  return testing::robot_file_with_wide_timing(
      kRoot, dir,
      {{"action_hold_ms: 200", "action_hold_ms: 2000"},
       {"action_safe_idle_ms: 2000", "action_safe_idle_ms: 10000"}});
}

struct Latch {
  double at_s = NAN, after_ms = NAN, last_command_s = NAN;
  long long utime = 0;
};

// sim_bridge's COMMAND_TIMEOUT lines, per joint, the first after `from_offset` in its log.
std::map<std::string, Latch> latches(const std::string& log, std::size_t from_offset) {
  static const std::regex kLine(
      "motor '([^']+)' latched COMMAND_TIMEOUT at t = ([0-9.]+) s, ([0-9.]+) ms after its last "
      "command at t = ([0-9.]+) s \\(utime ([0-9]+)\\)");
  std::map<std::string, Latch> out;
  const std::string tail = from_offset < log.size() ? log.substr(from_offset) : std::string();
  for (auto it = std::sregex_iterator(tail.begin(), tail.end(), kLine);
       it != std::sregex_iterator(); ++it) {
    const std::string joint = (*it)[1].str();
    if (out.count(joint) != 0) continue;
    out[joint] = {std::stod((*it)[2].str()), std::stod((*it)[3].str()), std::stod((*it)[4].str()),
                  std::stoll((*it)[5].str())};
  }
  return out;
}

// Watches sim_bridge's SIM_STATE (the whole MuJoCo state, 10 Hz) for the robot's joints coming
// to rest: the limp robot falls onto its stops, and a controller started while a joint still
// moves faster than 1.5 x its velocity limit FAULTs (velocity_limit: the documented reaction,
// "reset_fault once still"), which is not what this test is about.
class RestWatch {
 public:
  RestWatch(const robot::Description& d, const std::string& scene) : lcm_(kUrl) {
    char error[1000] = "";
    mjModel* m = mj_loadXML(scene.c_str(), nullptr, error, sizeof error);
    if (m == nullptr) throw std::runtime_error(scene + ": " + error);
    for (const auto& j : d.joints) {
      const int id = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
      if (id < 0) throw std::runtime_error(scene + " has no joint " + j.name);
      dof_.push_back(m->jnt_dofadr[id]);
      limit_.push_back(j.limits.velocity_rad_s);
    }
    mj_deleteModel(m);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelSimState), &RestWatch::on_state, this)
        ->setQueueCapacity(100);
  }
  // Waits until every robot joint is below `fraction` of its velocity limit in `records`
  // consecutive SIM_STATE records; returns the seconds it took (-1: not within the timeout).
  // Only records of sim time after `after_s` count (older ones may still be queued).
  double wait_still(double fraction, int records, double after_s, std::chrono::seconds timeout) {
    const auto t0 = Clock::now();
    fraction_ = fraction;
    after_s_ = after_s;
    still_ = 0;
    while (still_ < records) {
      if (Clock::now() - t0 > timeout) return -1;
      lcm_.handleTimeout(20);
    }
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

 private:
  void on_state(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    sim_command_t s;
    if (s.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0 || s.value <= after_s_)
      return;
    bool still = true;
    for (std::size_t j = 0; j < dof_.size(); ++j) {
      const int k = dof_[j];
      if (k >= s.n_qvel || std::abs(s.qvel[static_cast<std::size_t>(k)]) > fraction_ * limit_[j])
        still = false;
    }
    still_ = still ? still_ + 1 : 0;
  }
  lcm::LCM lcm_;
  std::vector<int> dof_;
  std::vector<double> limit_;
  double fraction_ = 0.2, after_s_ = 0;
  int still_ = 0;
};

std::unique_ptr<testing::Process> start_controller(const std::string& robot,
                                                   const std::string& tag) {
  return std::make_unique<testing::Process>(
      std::vector<std::string>{MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--no-auth",
                               "--lcm-url", kUrl},
      log_path("kill_limp_ctrl_" + tag));
}

TEST(ControllerKill, RealtimeMotorsGoLimpWithin25msOfTheLastCommandAndARestartReachesIdle) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const fs::path dir = fs::temp_directory_path() / ("mtrf_kill_limp_" + std::to_string(getpid()));
  const std::string robot = robot_file_for_kill_test(dir);
  ASSERT_FALSE(robot.empty()) << "dhand_sawyer.yaml's watchdogs changed: update this test";
  const robot::Description d = robot::load_description(robot);
  ASSERT_EQ(d.watchdogs.motor_timeout_ms, 25) << "the motor watchdog is under test: not widened";
  const double physics_step_s = 1.0 / d.rates.control_hz;  // models: timestep 1 ms = 1 period
  Host host(d);
  ASSERT_TRUE(host.good());
  RestWatch rest(d, kRoot + "/models/scenes/valve.xml");

  int attempts = 0;
  std::unique_ptr<testing::Process> sim, ctrl;
  int64_t killed_utime = 0;
  std::size_t log_at_kill = 0;
  auto describe = [&] {
    std::string out = host.status ? "mode " + std::to_string(host.status->mode) + ", fault bits " +
                                        std::to_string(host.status->fault_bits)
                                  : std::string("no status");
    out += "; events:";
    for (const auto& e : host.events)
      if (e.find("torque_rate_clamp") == std::string::npos) out += " " + e + ";";
    return out;
  };
  // Up to the kill, anything going wrong is not the fault under test (a start-up or a stall of
  // more than 25 ms on this VM): the attempt is reported and the stack restarted, at most twice.
  for (; attempts < 3; ++attempts) {
    ctrl.reset();  // SIGKILL and reap the previous attempt's processes first
    sim.reset();
    host.status.reset();
    host.events.clear();
    sim = std::make_unique<testing::Process>(
        std::vector<std::string>{MTRF_SIM_BRIDGE, "--robot", robot, "--scene",
                                 kRoot + "/models/scenes/valve.xml", "--lcm-url", kUrl},
        log_path("kill_limp_sim"));
    std::this_thread::sleep_for(500ms);  // the sim's buses and motors up before the controller
    ctrl = start_controller(robot, "first");
    if (!host.spin_until([&] { return host.status && host.status->mode == C::MODE_IDLE; }, 30s)) {
      std::printf("[ kill limp] attempt %d: not IDLE after start-up (%s)\n", attempts + 1,
                  describe().c_str());
      continue;
    }
    const int64_t session = 10 + attempts;
    host.command(command_t::VERB_START_SESSION, session);
    if (!host.spin_until(
            [&] {
              return host.status->mode == C::MODE_RUNNING && host.status->session_id == session;
            },
            5s)) {
      std::printf("[ kill limp] attempt %d: not RUNNING (%s)\n", attempts + 1, describe().c_str());
      continue;
    }
    // One second of RUNNING, every observation answered with the home targets (the arm holds).
    std::vector<double> targets;
    for (int j : d.hand_joints()) targets.push_back(d.joints[static_cast<std::size_t>(j)].home_rad);
    int64_t answered = -1;
    const auto until = Clock::now() + 1s;
    while (Clock::now() < until) {
      host.spin(10ms);
      if (host.obs && host.obs->session_id == session && host.obs->step > answered) {
        answered = host.obs->step;
        host.act(*host.obs, targets, session);
      }
    }
    host.spin(20ms);
    if (host.status->mode == C::MODE_RUNNING && host.status->fault_bits == 0) {
      log_at_kill = sim->log().size();
      killed_utime = msg::utime_now();
      ctrl->signal(SIGKILL);
      break;
    }
    std::printf("[ kill limp] attempt %d: not RUNNING before the kill (%s)\n", attempts + 1,
                describe().c_str());
  }
  ASSERT_LT(attempts, 3) << "never RUNNING without a fault for 1 s: " << describe() << "\n"
                         << (ctrl ? ctrl->log() : std::string());
  RecordProperty("attempts", attempts + 1);
  ASSERT_EQ(ctrl->wait_exit(5s), 128 + SIGKILL);

  // Every motor reports its latch (lines after the kill only).
  std::map<std::string, Latch> seen;
  const auto deadline = Clock::now() + 5s;
  while (Clock::now() < deadline) {
    seen = latches(sim->log(), log_at_kill);
    if (seen.size() == d.joints.size()) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(seen.size(), d.joints.size()) << sim->log();
  double worst_after_ms = 0, best_after_ms = 1e9, worst_wall_ms = 0, first_cmd = 1e18,
         last_cmd = -1;
  for (const auto& j : d.joints) {
    ASSERT_EQ(seen.count(j.name), 1U) << j.name << " did not latch\n" << sim->log();
    const Latch& l = seen[j.name];
    // In the motors' clock: after 25 ms without a command, and within one physics step of it.
    // (The sim's clock sums 1 ms steps in floating point, so "more than 25 ms" trips at the
    // step 25 ms or 26 ms after the command; the report has µs resolution.)
    EXPECT_GE(l.after_ms, d.watchdogs.motor_timeout_ms - 1e-3) << j.name;
    EXPECT_LE(l.after_ms, d.watchdogs.motor_timeout_ms + 1000.0 * physics_step_s + 1e-3) << j.name;
    // The wall clock, loosely: the latch follows the kill (nothing latched before it), within
    // 25 ms plus the sim's lag behind the wall clock.
    const double wall_ms = static_cast<double>(l.utime - killed_utime) / 1000.0;
    EXPECT_GT(wall_ms, 0.0) << j.name;
    EXPECT_LT(wall_ms, 25.0 + 200.0) << j.name;
    worst_after_ms = std::max(worst_after_ms, l.after_ms);
    best_after_ms = std::min(best_after_ms, l.after_ms);
    worst_wall_ms = std::max(worst_wall_ms, wall_ms);
    first_cmd = std::min(first_cmd, l.last_command_s);
    last_cmd = std::max(last_cmd, l.last_command_s);
  }
  // The controller commanded every motor up to its end: their last commands are of one cycle or
  // two (the buses' batches of the last cycle).
  EXPECT_LE(last_cmd - first_cmd, 2 * physics_step_s + 1e-9);
  std::printf(
      "[ kill limp] %zu motors latched COMMAND_TIMEOUT %.3f..%.3f ms (sim time) after "
      "their last command (spread of the last commands %.1f ms); wall clock: latest "
      "report %.1f ms after the kill; attempts %d\n",
      seen.size(), best_after_ms, worst_after_ms, 1000.0 * (last_cmd - first_cmd), worst_wall_ms,
      attempts + 1);
  RecordProperty("worst_latch_after_last_command_us",
                 static_cast<int>(std::lround(1000.0 * worst_after_ms)));

  // A restarted controller enables the motors again (clearing the latches) and reaches IDLE,
  // started once the limp robot lies still on its stops (an operator's restart; see RestWatch).
  double latest_latch_s = 0;
  for (const auto& [joint, l] : seen) latest_latch_s = std::max(latest_latch_s, l.at_s);
  const double rest_s = rest.wait_still(0.2, 3, latest_latch_s, 20s);
  ASSERT_GE(rest_s, 0.0) << "the limp robot did not come to rest within 20 s";
  auto restart = Clock::now();
  // A restart whose first fault is deadline_miss met one of this VM's multi-period wake-up stalls
  // (docs/performance.md), not the start-up rule under test: it is reported and the controller
  // restarted, at most twice. So is one whose first fault is a measurement fault in INIT
  // (velocity_limit, encoder_spike): a joint of the limp robot that the rest watch took for
  // still, read moving by the controller; seen twice in full-suite runs and never in 8 runs of
  // this test alone, not yet root-caused (docs/experiments/README.md). Any other fault fails.
  int stalled_restarts = 0;
  for (;;) {
    restart = Clock::now();
    host.events.clear();
    ctrl = start_controller(robot, "restarted");
    host.status.reset();
    ASSERT_TRUE(host.spin_until(
        [&] {
          return host.status &&
                 (host.status->mode == C::MODE_IDLE || host.status->mode == C::MODE_FAULT);
        },
        30s))
        << "restarted controller: " << describe() << "\n"
        << ctrl->log();
    const auto first_fault_is = [&](const char* code) {
      return host.status->mode == C::MODE_FAULT && !host.events.empty() &&
             host.events.front().rfind(code, 0) == 0;
    };
    const bool stalled = first_fault_is("deadline_miss") || first_fault_is("velocity_limit") ||
                         first_fault_is("encoder_spike");
    if (!stalled || stalled_restarts == 2) break;
    ++stalled_restarts;
    std::printf("[ kill limp] restarted controller met a stall (%s); restarting it (%d)\n",
                describe().c_str(), stalled_restarts);
    ctrl.reset();
    ASSERT_GE(rest.wait_still(0.2, 3, 0.0, 20s), 0.0) << "the limp robot did not come to rest";
  }
  RecordProperty("stalled_restarts", stalled_restarts);
  // No reset_fault: the restarted controller leaves start-up only on a clean reply from every
  // motor after its ENABLE ack (docs/can_protocol.md §8), so a reply still carrying the latched
  // COMMAND_TIMEOUT cannot fault it (it did, 1 run in ~10 under ctest -j2, before that rule).
  ASSERT_EQ(host.status->mode, C::MODE_IDLE) << "restarted controller: " << describe() << "\n"
                                             << ctrl->log();
  EXPECT_EQ(host.status->fault_bits, 0);
  const double idle_s = std::chrono::duration<double>(Clock::now() - restart).count();
  std::printf(
      "[ kill limp] limp robot at rest %.1f s after the latches; restarted controller "
      "IDLE after %.1f s, no reset_fault\n",
      rest_s, idle_s);
  // ... and a new session runs on it, without a fault, for half a second.
  const int64_t session = 20;
  host.command(command_t::VERB_START_SESSION, session);
  ASSERT_TRUE(host.spin_until(
      [&] { return host.status->mode == C::MODE_RUNNING && host.status->session_id == session; },
      5s))
      << "restarted controller: " << describe();
  std::vector<double> targets;
  for (int j : d.hand_joints()) targets.push_back(d.joints[static_cast<std::size_t>(j)].home_rad);
  int64_t answered = -1;
  const auto until = Clock::now() + 500ms;
  while (Clock::now() < until) {
    host.spin(10ms);
    if (host.obs && host.obs->session_id == session && host.obs->step > answered) {
      answered = host.obs->step;
      host.act(*host.obs, targets, session);
    }
  }
  EXPECT_EQ(host.status->mode, C::MODE_RUNNING) << describe();
  EXPECT_EQ(host.status->fault_bits, 0) << describe();
  EXPECT_GT(host.states, 0) << host.state_rejected;
  EXPECT_LE(host.worst_position_excess_rad, 1e-3) << host.worst_joint;
  ctrl->signal(SIGTERM);
  EXPECT_EQ(ctrl->wait_exit(10s), 0) << ctrl->log();
  sim->signal(SIGTERM);
  sim->wait_exit(10s);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mtrf
