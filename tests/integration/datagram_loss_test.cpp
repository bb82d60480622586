// Lost and duplicated LCM datagrams in lockstep (issue 8), end to end with real processes:
// sim_bridge + rt_controller (lockstep, pincer) serve robot id kRobotId; `host_learner train`
// drives robot id kHostId; tools/datagram_relay sits between them over real UDP multicast (in
// scripts/netns-run's private namespace) and really drops and duplicates OBS and ACTION
// datagrams on the way, seeded, counting what it did.
//
// Fault: 5 % of the OBS and 5 % of the ACTION datagrams dropped, 5 % of each duplicated (the copy
// 3 ms behind its original), over policy steps [1, kFaultToStep) of the session.
// Expected reaction (docs/sim_bridge.md "Lockstep: who waits for whom", docs/training.md "Lost and
// duplicated datagrams"):
//  - nobody deadlocks: the controller waits at most 1 s (wall) for an answer, then goes on in
//    controller time; a step without a valid action for action_hold_ms makes it HOLD, which the
//    host resumes; training completes kSteps steps within kDeadline;
//  - a duplicated ACTION is refused as replayed: controller_status_t counts it under
//    REJECT_REPLAYED, nothing else is refused;
//  - the host counts what it can see: every duplicated OBS (exactly the relay's count), every
//    step it never saw (>= the relay's OBS drops), every answer not applied (>= the relay's
//    ACTION drops). An excess over the relay's count is a datagram that arrived later than the
//    other side waited, or a copy that LCM's latest-value ACTION queue (capacity 1, comms.hpp)
//    merged with its original: both allowed by the protocol, reported, and bounded here;
//  - no FAULT, no joint beyond its hard range (1 mrad of MuJoCo stop compliance).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "host_fixture.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"
#include "run_dir.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using C = controller_status_t;

const std::string kRoot = MTRF_SOURCE_DIR;
const std::string kRobotFile = kRoot + "/config/robots/pincer_arm.yaml";
const std::string kRobotId = "pincer_arm0";  // the controller and the sim
const std::string kHostId = "relayed0";      // the host; the relay joins the two
constexpr int kSteps = 200;                  // policy steps the host trains
constexpr int kFaultToStep = 150;  // faults on session steps [1, 150): all seen by both ends
constexpr auto kDeadline = 50s;    // wall clock for the whole training run

// "relay: OBS forwarded=1 dropped=2 ..." -> {forwarded: 1, dropped: 2, ...}
std::map<std::string, long long> relay_counts(const std::string& log, const std::string& lane) {
  std::map<std::string, long long> c;
  const std::regex line("relay: " + lane + " ([^\n]*)");
  std::smatch m;
  if (!std::regex_search(log, m, line)) return c;
  const std::string fields = m[1].str();
  static const std::regex kv("([a-z]+)=([0-9]+)");
  for (auto it = std::sregex_iterator(fields.begin(), fields.end(), kv);
       it != std::sregex_iterator(); ++it)
    c[(*it)[1].str()] = std::stoll((*it)[2].str());
  return c;
}

TEST(DatagramLoss, LockstepTrainingRidesThroughDroppedAndDuplicatedObsAndActions) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const robot::Description d = robot::with_id(robot::load_description(kRobotFile), kRobotId);
  testing::Host observer(d);  // on the controller's side of the relay: what really happened
  const fs::path run = testing::fresh_run_dir("dgram");

  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", kRobotFile, "--robot-id", kRobotId, "--scene",
                        kRoot + "/models/scenes/pincer_arm_drawer.xml", "--lockstep", "--seed", "5",
                        "--lcm-url", testing::kUrl},
                       testing::log_path("dgram_sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", kRobotFile, "--robot-id", kRobotId, "--bus",
                         "shm", "--lockstep", "--no-auth", "--lcm-url", testing::kUrl},
                        testing::log_path("dgram_ctrl"));
  testing::Process relay(
      {MTRF_DATAGRAM_RELAY, "--lcm-url", testing::kUrl, "--host-id", kHostId, "--robot-id",
       kRobotId, "--drop", "0.05", "--dup", "0.05", "--dup-delay-ms", "3", "--from-step", "1",
       "--to-step", std::to_string(kFaultToStep), "--seed", "8"},
      testing::log_path("dgram_relay"));
  ASSERT_TRUE(sim.started() && ctrl.started() && relay.started());
  ASSERT_TRUE(observer.spin_until(
      [&] { return observer.status && observer.status->mode == C::MODE_IDLE; }, 30s))
      << ctrl.log();

  const auto t0 = std::chrono::steady_clock::now();
  testing::Process host({MTRF_HOST_LEARNER,
                         "train",
                         "--family",
                         "pincer_arm",
                         "--robots",
                         kHostId,
                         "--run-dir",
                         run.string(),
                         "--steps",
                         std::to_string(kSteps),
                         "--random-steps",
                         "50",
                         "--checkpoint-every",
                         "1000",
                         "--replay-capacity",
                         "20000",
                         "--no-auth",
                         "--lcm-url",
                         testing::kUrl,
                         "--sac-config",
                         kRoot + "/tests/integration/fixtures/small_sac.yaml"},
                        testing::log_path("dgram_host"));
  ASSERT_TRUE(host.started());
  bool faulted = false;
  while (host.running() && std::chrono::steady_clock::now() - t0 < kDeadline) {
    observer.spin(20ms);
    if (observer.status && observer.status->mode == C::MODE_FAULT) faulted = true;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(host.running()) << "no deadlock: " << kSteps << " steps within " << kDeadline.count()
                               << " s\n"
                               << host.log();
  ASSERT_EQ(host.wait_exit(1s), 0) << host.log();
  const std::string host_log = host.log();
  EXPECT_NE(host_log.find("train: done: " + std::to_string(kSteps) + " steps"), std::string::npos)
      << host_log;

  // What the relay did (it stops cleanly on SIGTERM and prints its counts).
  relay.signal(SIGTERM);
  ASSERT_EQ(relay.wait_exit(5s), 0) << relay.log();
  const auto obs = relay_counts(relay.log(), "OBS");
  const auto act = relay_counts(relay.log(), "ACTION");
  ASSERT_FALSE(obs.empty() || act.empty()) << relay.log();

  // What the host saw (train's last line).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      host_log, m,
      std::regex("train: link: ([0-9]+) observations missed, ([0-9]+) duplicate observations "
                 "ignored, ([0-9]+) actions not applied, ([0-9]+) HOLDs resumed")))
      << host_log;
  const long long missed = std::stoll(m[1]), obs_dups = std::stoll(m[2]),
                  not_applied = std::stoll(m[3]), resumed = std::stoll(m[4]);

  // What the controller refused: a fresh status after the relay has stopped.
  const int64_t seq = observer.status->seq;
  ASSERT_TRUE(observer.spin_until([&] { return observer.status->seq > seq + 2; }, 10s));
  const C& s = *observer.status;
  const long long replayed = s.rejected_action_by_reason[C::REJECT_REPLAYED];

  std::printf(
      "[ datagram ] %d steps in %.1f s; relay OBS: forwarded %lld dropped %lld duplicated %lld "
      "(cancelled %lld); ACTION: forwarded %lld dropped %lld duplicated %lld (cancelled %lld)\n"
      "[ datagram ] host: %lld observations missed, %lld duplicate observations, %lld actions not "
      "applied, %lld HOLDs resumed; controller: %lld actions refused as replayed, %lld refused "
      "in all\n",
      kSteps, seconds, obs.at("forwarded"), obs.at("dropped"), obs.at("duplicated"),
      obs.at("cancelled"), act.at("forwarded"), act.at("dropped"), act.at("duplicated"),
      act.at("cancelled"), missed, obs_dups, not_applied, resumed, replayed,
      static_cast<long long>(s.rejected_action));

  // The faults really happened (seeded: the same draws every run).
  EXPECT_GT(obs.at("dropped"), 0);
  EXPECT_GT(obs.at("duplicated"), 0);
  EXPECT_GT(act.at("dropped"), 0);
  EXPECT_GT(act.at("duplicated"), 0);
  EXPECT_GE(obs.at("forwarded") + obs.at("dropped"), kFaultToStep - 1);

  // Duplicated OBS: every copy reaches the host (its queue holds 4) and is ignored, counted.
  EXPECT_EQ(obs_dups, obs.at("duplicated"));
  // Lost OBS / ACTION: each is a step the host never saw / an answer never applied.
  EXPECT_GE(missed, obs.at("dropped"));
  EXPECT_GE(not_applied, act.at("dropped"));
  // Duplicated ACTION: refused as replayed (none acted on twice), nothing else refused.
  EXPECT_LE(replayed, act.at("duplicated"));
  EXPECT_EQ(s.rejected_action, replayed) << s.last_reject_reason;
  // Late or merged datagrams beyond the relay's own faults (see the header): reported, few.
  const long long excess = (missed - obs.at("dropped")) + (not_applied - act.at("dropped")) +
                           (act.at("duplicated") - replayed);
  RecordProperty("late_or_merged", static_cast<int>(excess));
  EXPECT_LE(excess, 3) << "late or merged datagrams beyond what the relay did";
  // A lost datagram costs at most one HOLD, which the host resumed.
  EXPECT_LE(resumed, obs.at("dropped") + act.at("dropped") + excess);

  // Safety: no FAULT at any time, no joint past its hard range.
  EXPECT_FALSE(faulted);
  EXPECT_EQ(s.fault_bits, 0);
  EXPECT_GT(observer.states, 0) << observer.state_rejected;
  EXPECT_LE(observer.worst_position_excess_rad, 1e-3) << observer.worst_joint;
  EXPECT_LE(observer.worst_torque_excess_Nm, 0.0) << observer.worst_joint;
  ctrl.signal(SIGTERM);
  EXPECT_EQ(ctrl.wait_exit(10s), 0) << ctrl.log();
}

}  // namespace
}  // namespace mtrf
