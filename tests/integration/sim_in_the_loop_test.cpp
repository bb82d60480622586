// Sim-in-the-loop end to end, real processes over real transports: sim_bridge (MuJoCo + virtual
// motor firmware) and rt_controller (unchanged) meet on the shared-memory buses in lockstep; this
// test is the host, over real UDP multicast inside a private network namespace (CTest runs it
// through scripts/netns-run). It checks the behaviours DESIGN.md §4 and §6 promise a host, with
// deadlines, and that a killed sim_bridge faults the controller.

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

class Host {
 public:
  explicit Host(const robot::Description& d) : d_(d), layout_(robot::to_message_layout(d)), lcm_(kUrl) {
    lcm_.subscribe(msg::channel(d.id, msg::kChannelControllerStatus), &Host::on_status, this);
    lcm_.subscribe(msg::channel(d.id, msg::kChannelObservation), &Host::on_obs, this);
  }
  bool good() { return lcm_.good(); }
  void spin(std::chrono::milliseconds for_at_most) { lcm_.handleTimeout(static_cast<int>(for_at_most.count())); }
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
  std::optional<observation_t> obs;
  int64_t obs_count = 0;

 private:
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    controller_status_t s;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, s)) status = s;
  }
  void on_obs(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    observation_t o;
    if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), layout_, o)) {
      obs = o;
      ++obs_count;
    }
  }
  const robot::Description& d_;
  msg::Layout layout_;
  lcm::LCM lcm_;
  int64_t command_seq_ = 0;
  int64_t action_seq_ = 0;
};

std::string log_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mtrf_" + name + "_" + std::to_string(getpid()) + ".log")).string();
}

TEST(SimInTheLoop, LockstepHomesFollowsActionsHoldsAndFaultsWhenTheSimDies) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run: no multicast on the host network";
  const std::string root = MTRF_SOURCE_DIR;
  const std::string robot = root + "/config/robots/dhand_sawyer.yaml";
  const robot::Description d = robot::load_description(robot);
  Host host(d);
  ASSERT_TRUE(host.good());

  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene", root + "/models/scenes/valve.xml",
                        "--lockstep", "--lcm-url", kUrl},
                       log_path("sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lockstep", "--no-auth",
                         "--lcm-url", kUrl},
                        log_path("ctrl"));
  ASSERT_TRUE(sim.started() && ctrl.started());

  // Homing: INIT -> IDLE (status at 100 Hz of virtual time).
  ASSERT_TRUE(host.spin_until([&] { return host.status && host.status->mode == controller_status_t::MODE_IDLE; }, 30s))
      << ctrl.log();

  host.command(command_t::VERB_START_SESSION, 1);
  ASSERT_TRUE(host.spin_until([&] { return host.status && host.status->mode == controller_status_t::MODE_RUNNING; }, 10s))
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
    ASSERT_TRUE(host.spin_until([&] { return host.obs && host.obs->step > answered && host.obs->mode == controller_status_t::MODE_RUNNING; }, 10s))
        << "no observation for step " << k << "\n" << ctrl.log();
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
  ASSERT_TRUE(host.spin_until([&] { return host.obs && host.obs->mode == controller_status_t::MODE_HOLD; }, 20s))
      << ctrl.log();
  EXPECT_LE(host.obs->step - silent_from, 3) << "HOLD within 200 ms (+ one policy step) of sim time";

  // sim_bridge killed: the controller stops getting replies and faults (5 missing cycles).
  sim.signal(SIGKILL);
  ASSERT_TRUE(host.spin_until([&] { return host.status && host.status->mode == controller_status_t::MODE_FAULT; }, 10s))
      << ctrl.log();
  EXPECT_NE(host.status->fault_bits & (int64_t{1} << safety_event_t::CODE_REPLY_TIMEOUT), 0);

  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
}

}  // namespace
}  // namespace mtrf
