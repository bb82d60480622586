// Sim-in-the-loop end to end, real processes over real transports: sim_bridge (MuJoCo + virtual
// motor firmware) and rt_controller (unchanged) meet on the shared-memory buses in lockstep; this
// test is the host, over real UDP multicast inside a private network namespace (CTest runs it
// through scripts/netns-run). It checks the behaviours docs/design.md §4 and §6 promise a host,
// with deadlines, and that a killed sim_bridge faults the controller.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "host_fixture.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"
#include "support/notify_socket.hpp"

namespace mtrf {
namespace {

using namespace std::chrono_literals;
using testing::Clock;
using testing::Host;
using testing::kUrl;
using testing::log_path;

// Records the controller's first reply_timeout event and its first FAULT status (every message
// queued, in arrival order), to put numbers on the "FAULT within 5 cycles" deadline.
struct FaultRecorder {
  explicit FaultRecorder(const robot::Description& d)
      : layout(robot::to_message_layout(d)), lcm(kUrl) {
    lcm.subscribe(msg::channel(d.id, msg::kChannelSafetyEvent), &FaultRecorder::on_event, this)
        ->setQueueCapacity(10000);
    lcm.subscribe(msg::channel(d.id, msg::kChannelControllerStatus), &FaultRecorder::on_status,
                  this)
        ->setQueueCapacity(10000);
  }
  void on_event(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    safety_event_t e;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout,
                                 e) &&
        armed && !reply_timeout && e.code == safety_event_t::CODE_REPLY_TIMEOUT && e.active)
      reply_timeout = e;
  }
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    controller_status_t s;
    if (!msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout,
                                  s) ||
        first_fault)
      return;
    if (s.mode != controller_status_t::MODE_FAULT) {
      before_fault = s;  // the newest status before the fault (also from before the kill)
    } else if (armed) {
      first_fault = s;
    }
  }
  void drain() {
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  msg::Layout layout;
  lcm::LCM lcm;
  bool armed = false;  // the event and the FAULT status count from the kill on
  std::optional<safety_event_t> reply_timeout;
  std::optional<controller_status_t> before_fault, first_fault;
};

TEST(SimInTheLoop, LockstepHomesFollowsActionsHoldsAndFaultsWhenTheSimDies) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr)
    GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  const std::string root = MTRF_SOURCE_DIR;
  const std::string robot = root + "/config/robots/dhand_sawyer.yaml";
  const robot::Description d = robot::load_description(robot);
  Host host(d);
  ASSERT_TRUE(host.good());
  FaultRecorder recorder(d);  // from the start: the status before the fault may precede the kill

  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene",
                        root + "/models/scenes/valve.xml", "--lockstep", "--lcm-url", kUrl},
                       log_path("sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lockstep",
                         "--no-auth", "--lcm-url", kUrl},
                        log_path("ctrl"));
  ASSERT_TRUE(sim.started() && ctrl.started());

  // Homing: INIT -> IDLE (status at 100 Hz of virtual time).
  ASSERT_TRUE(host.spin_until(
      [&] { return host.status && host.status->mode == controller_status_t::MODE_IDLE; }, 30s))
      << ctrl.log();

  host.command(command_t::VERB_START_SESSION, 1);
  ASSERT_TRUE(host.spin_until(
      [&] { return host.status && host.status->mode == controller_status_t::MODE_RUNNING; }, 10s))
      << ctrl.log();

  // 30 policy steps (3 s of sim time), each answered: ff_j1 (hand joint 1) to home + 0.3 rad.
  const std::vector<int> hand = d.hand_joints();
  ASSERT_EQ(hand.size(), 16U);
  std::vector<double> targets(hand.size());
  for (std::size_t h = 0; h < hand.size(); ++h) {
    targets[h] = d.joints[static_cast<std::size_t>(hand[h])].home_rad + (h == 1 ? 0.3 : 0.0);
  }
  int64_t answered = -1;
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(host.spin_until(
        [&] {
          return host.obs && host.obs->step > answered &&
                 host.obs->mode == controller_status_t::MODE_RUNNING;
        },
        10s))
        << "no observation for step " << k << "\n"
        << ctrl.log();
    answered = host.obs->step;
    host.act(*host.obs, targets, 1);
  }
  ASSERT_TRUE(host.spin_until([&] { return host.obs && host.obs->step > answered; }, 10s));
  const auto j1 = static_cast<std::size_t>(hand[1]);
  EXPECT_NEAR(host.obs->q[j1], targets[1], 0.02) << "the finger followed the actions";
  EXPECT_EQ(host.status->rejected_action, 0) << host.status->last_reject_reason;
  // Every bus carries one command and one reply frame per cycle: the worst-case load of the
  // default layout, 33.8 % (docs/bus_budget.md), measured on virtual time.
  ASSERT_EQ(host.status->n_buses, 3);
  for (int b = 0; b < 3; ++b) {
    EXPECT_GT(host.status->bus_frames_tx[b], 1000);
    EXPECT_EQ(host.status->bus_state[b], controller_status_t::BUS_ERROR_ACTIVE);
    EXPECT_NEAR(host.status->bus_load[b], 0.338, 0.05) << host.status->bus_name[b];
  }
  EXPECT_GT(host.status->cycles, 3000);

  // The host goes silent: HOLD after 200 ms of sim time = the 2nd unanswered policy step.
  const int64_t silent_from = host.obs->step;
  ASSERT_TRUE(host.spin_until(
      [&] { return host.obs && host.obs->mode == controller_status_t::MODE_HOLD; }, 20s))
      << ctrl.log();
  EXPECT_LE(host.obs->step - silent_from, 3)
      << "HOLD within 200 ms (+ one policy step) of sim time";

  // sim_bridge killed: the controller stops getting replies and faults at the 5th consecutive
  // cycle without them (docs/safety.md code 10), in numbers: the reply_timeout event carries the
  // controller's own count of missing cycles (measured) against its limit, and the statuses
  // around the fault show the worst reply age below 5 cycles before it and at most 5 cycles plus
  // the 10 cycles between two statuses at the first FAULT status.
  recorder.drain();
  recorder.armed = true;
  sim.signal(SIGKILL);
  ASSERT_TRUE(host.spin_until(
      [&] { return host.status && host.status->mode == controller_status_t::MODE_FAULT; }, 10s))
      << ctrl.log();
  EXPECT_NE(host.status->fault_bits & (int64_t{1} << safety_event_t::CODE_REPLY_TIMEOUT), 0);
  const auto until = Clock::now() + 5s;
  while (!(recorder.reply_timeout && recorder.first_fault) && Clock::now() < until)
    recorder.lcm.handleTimeout(20);
  ASSERT_TRUE(recorder.reply_timeout && recorder.first_fault && recorder.before_fault)
      << "event " << recorder.reply_timeout.has_value() << ", first FAULT status "
      << recorder.first_fault.has_value() << ", status before "
      << recorder.before_fault.has_value();
  const int missing_limit = d.watchdogs.reply_missing_cycles;
  ASSERT_EQ(missing_limit, 5);
  EXPECT_EQ(recorder.reply_timeout->measured, missing_limit) << "FAULT at the 5th missing cycle";
  EXPECT_EQ(recorder.reply_timeout->limit, missing_limit);
  EXPECT_EQ(recorder.reply_timeout->mode_after, controller_status_t::MODE_FAULT);
  const int64_t cycle_us = 1'000'000 / d.rates.control_hz;
  const int64_t status_cycles = d.rates.control_hz / d.rates.status_hz;
  EXPECT_LT(recorder.before_fault->worst_reply_age_us, missing_limit * cycle_us);
  EXPECT_GE(recorder.first_fault->worst_reply_age_us, missing_limit * cycle_us);
  EXPECT_LT(recorder.first_fault->worst_reply_age_us, (missing_limit + status_cycles) * cycle_us);
  std::printf(
      "[ sim died ] reply_timeout FAULT at %g missing cycles (limit %g); worst reply age "
      "%lld us in the last status before, %lld us in the first FAULT status\n",
      recorder.reply_timeout->measured, recorder.reply_timeout->limit,
      static_cast<long long>(recorder.before_fault->worst_reply_age_us),
      static_cast<long long>(recorder.first_fault->worst_reply_age_us));

  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
}

// sim_bridge on `scene` and rt_controller (no auth) for `robot`, both in lockstep, each logging
// under `tag`.
struct LockstepPair {
  LockstepPair(const std::string& robot, const std::string& scene, const std::string& tag)
      : sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene", scene, "--lockstep", "--lcm-url", kUrl},
            log_path(tag + "_sim")),
        ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lockstep", "--no-auth",
              "--lcm-url", kUrl},
             log_path(tag + "_ctrl")) {}
  testing::Process sim;
  testing::Process ctrl;
};

// The pincer's joints are all commanded by hand_q_target (config/robots/pincer_arm.yaml): an action
// holding the arm at home and the opening (the last target) at 0.7 rad opens the pincer from home
// (0.4 rad) to 0.7 rad within 2 s of sim time.
TEST(SimInTheLoop, PincerOpensToTheHandTargetOfItsActions) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr)
    GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  const std::string root = MTRF_SOURCE_DIR;
  const std::string robot = root + "/config/robots/pincer_arm.yaml";
  const robot::Description d = robot::load_description(robot);
  ASSERT_EQ(d.hand_joints(), (std::vector<int>{0, 1, 2, 3}));
  std::vector<double> targets;
  for (const robot::Joint& j : d.joints) targets.push_back(j.home_rad);
  Host host(d);
  LockstepPair stack(robot, root + "/models/scenes/pincer_arm_drawer.xml", "pincer");
  testing::Process& ctrl = stack.ctrl;
  ASSERT_TRUE(host.spin_until(
      [&] { return host.status && host.status->mode == controller_status_t::MODE_IDLE; }, 30s))
      << ctrl.log();
  host.command(command_t::VERB_START_SESSION, 1);
  const double open_rad = 0.7;
  targets.back() = open_rad;
  int64_t answered = -1;
  for (int k = 0; k < 20; ++k) {  // 2 s of sim time
    ASSERT_TRUE(host.spin_until(
        [&] {
          return host.obs && host.obs->step > answered &&
                 host.obs->mode == controller_status_t::MODE_RUNNING;
        },
        10s))
        << "no observation for step " << k << "\n"
        << ctrl.log();
    answered = host.obs->step;
    host.act(*host.obs, targets, 1);
  }
  ASSERT_TRUE(host.spin_until([&] { return host.obs && host.obs->step > answered; }, 10s));
  EXPECT_NEAR(host.obs->q[3], open_rad, 0.02) << "the pincer opened to the hand target";
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(host.obs->q[j], targets[j], 0.02) << d.joints[j].name << " held at home";
  }
  EXPECT_EQ(host.status->rejected_action, 0) << host.status->last_reject_reason;
  EXPECT_LE(host.worst_position_excess_rad, 1e-3) << host.worst_joint;
  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
}

// The 2D pincer in lockstep (sim_bridge + rt_controller), brought to IDLE; serve() answers
// RUNNING observations of session 1 with `targets` (home unless changed).
struct ServedPincer {
  explicit ServedPincer(const std::string& tag)
      : d(robot::load_description(robot_file)),
        host(d),
        stack(robot_file, root + "/models/scenes/pincer_drawer.xml", tag) {
    for (const robot::Joint& j : d.joints) targets.push_back(j.home_rad);
  }
  bool idle() {
    return host.spin_until(
        [&] { return host.status && host.status->mode == controller_status_t::MODE_IDLE; }, 30s);
  }
  // Answers the next `steps` RUNNING observations; false if one does not come within 10 s.
  bool serve(int steps) {
    for (int k = 0; k < steps; ++k) {
      if (!host.spin_until(
              [&] {
                return host.obs && host.obs->step > answered &&
                       host.obs->mode == controller_status_t::MODE_RUNNING;
              },
              10s)) {
        return false;
      }
      answered = host.obs->step;
      host.act(*host.obs, targets, 1);
    }
    return true;
  }
  bool in_mode(int8_t mode, std::chrono::milliseconds timeout) {
    return host.spin_until([&] { return host.status && host.status->mode == mode; }, timeout);
  }

  const std::string root = MTRF_SOURCE_DIR;
  const std::string robot_file = root + "/config/robots/pincer.yaml";
  robot::Description d;
  Host host;
  LockstepPair stack;
  std::vector<double> targets;
  int64_t answered = -1;
};

// A shutdown command while a session runs is refused: the controller stays RUNNING and keeps
// following the host's actions for another second of sim time (it would otherwise stop under a
// robot in motion). Held first, the same command is accepted: the process stops within 2 s (wall
// clock, with slack for this VM's stalls) and exits with status 5, a failure for systemd's
// Restart=on-failure, so that a remote shutdown never leaves the robot without a controller.
TEST(SimInTheLoop, ShutdownIsRefusedWhileRunningAndExitsNonZeroOnceHeld) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr)
    GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  ServedPincer p("shutdown");
  testing::Process& ctrl = p.stack.ctrl;
  ASSERT_TRUE(p.idle()) << ctrl.log();
  p.host.command(command_t::VERB_START_SESSION, 1);
  ASSERT_TRUE(p.serve(5)) << ctrl.log();
  p.host.command(command_t::VERB_SHUTDOWN, 1);
  EXPECT_TRUE(p.serve(10)) << "still RUNNING a second of sim time after the refused shutdown\n"
                           << ctrl.log();
  p.host.command(command_t::VERB_HOLD, 1);
  ASSERT_TRUE(p.in_mode(controller_status_t::MODE_HOLD, 10s)) << ctrl.log();
  p.host.command(command_t::VERB_SHUTDOWN, 1);
  EXPECT_EQ(ctrl.wait_exit(2s), 5) << ctrl.log();
}

// SIGTERM to a RUNNING controller (systemd stop, an operator's kill). Expected (docs/safety.md
// "Stopping the controller"): a controlled stop, not a drop: CTRL_STATUS shows HOLD, and the
// process exits 0 within 5 s saying it stopped in HOLD with the robot at rest (every
// |qd| <= 0.05 rad/s, the setpoint still); only then the motors are disabled.
TEST(SimInTheLoop, SigtermWhileRunningHoldsThenExits) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr)
    GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  ServedPincer p("sigterm");
  testing::Process& ctrl = p.stack.ctrl;
  p.targets[0] += 1.0;  // the x drive moves 5 cm: it is moving when the signal comes
  ASSERT_TRUE(p.idle()) << ctrl.log();
  p.host.command(command_t::VERB_START_SESSION, 1);
  ASSERT_TRUE(p.serve(3)) << ctrl.log();
  ctrl.signal(SIGTERM);
  EXPECT_TRUE(p.in_mode(controller_status_t::MODE_HOLD, 5s)) << ctrl.log();
  EXPECT_EQ(ctrl.wait_exit(5s), 0) << ctrl.log();
  EXPECT_NE(ctrl.log().find("in mode HOLD"), std::string::npos) << ctrl.log();
  EXPECT_NE(ctrl.log().find("the robot at rest"), std::string::npos)
      << "the stop ended by its time limit, not with the robot at rest\n"
      << ctrl.log();
}

}  // namespace
}  // namespace mtrf

namespace mtrf {
namespace {

// The controller under systemd (config/systemd/mtrf-rt-controller.service: Type=notify,
// WatchdogSec): realtime with the sim, it says READY=1 once its RT loop runs, pings WATCHDOG=1
// at half the watchdog interval (here 200 ms: every 100 ms, at least 5 in 2 s allowing for
// this VM's stalls) while the RT loop runs, and says STOPPING=1 on SIGTERM.
TEST(SimInTheLoop, RealtimeControllerTellsSystemdItRunsAndPingsItsWatchdog) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr)
    GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  const std::string root = MTRF_SOURCE_DIR;
  const std::string robot = root + "/config/robots/pincer.yaml";
  test::NotifySocket systemd("mtrf-notify-" + std::to_string(::getpid()));
  ASSERT_TRUE(systemd.bound());
  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene",
                        root + "/models/scenes/pincer_drawer.xml", "--lcm-url", kUrl},
                       log_path("notify_sim"));
  ::setenv("NOTIFY_SOCKET", systemd.address().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "200000", 1);
  testing::Process ctrl(
      {MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--no-auth", "--lcm-url", kUrl},
      log_path("notify_ctrl"));
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  const std::vector<std::string> first = systemd.receive_for(3000ms);
  ASSERT_FALSE(first.empty()) << "nothing from the controller in 3 s\n" << ctrl.log();
  EXPECT_EQ(first.front(), "READY=1") << ctrl.log();
  const std::vector<std::string> pings = systemd.receive_for(2000ms);
  EXPECT_GE(std::count(pings.begin(), pings.end(), "WATCHDOG=1"), 5) << ctrl.log();
  ctrl.signal(SIGTERM);
  const std::vector<std::string> last = systemd.receive_for(3000ms);
  EXPECT_NE(std::find(last.begin(), last.end(), "STOPPING=1"), last.end()) << ctrl.log();
  EXPECT_EQ(ctrl.wait_exit(5s), 0) << ctrl.log();
  sim.signal(SIGTERM);
  sim.wait_exit(5s);
}

}  // namespace
}  // namespace mtrf
