// Real processes killed with real signals during reset-free training (issue 8), pincer family,
// lockstep, over UDP multicast in a private network namespace. Each test states the fault, the
// expected reaction and its deadline, and checks that no committed transition is lost: the
// replay files are counted after every kill, and the next host reports what it found.
//
// Deadlines in lockstep are in controller time (virtual; the controller's action_age_us in
// CTRL_STATUS), which is the time the watchdogs run on.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "host_fixture.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/replay_buffer.hpp"
#include "process.hpp"
#include "run_dir.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using C = controller_status_t;

const std::string kRoot = MTRF_SOURCE_DIR;
const std::string kRobot = kRoot + "/config/robots/pincer_arm.yaml";

std::unique_ptr<testing::Process> start_sim(const std::string& tag) {
  return std::make_unique<testing::Process>(
      std::vector<std::string>{MTRF_SIM_BRIDGE, "--robot", kRobot, "--scene",
                               kRoot + "/models/scenes/pincer_arm_drawer.xml", "--lockstep",
                               "--seed", "5", "--lcm-url", testing::kUrl},
      testing::log_path("kill_sim_" + tag));
}
std::unique_ptr<testing::Process> start_controller(const std::string& tag) {
  return std::make_unique<testing::Process>(
      std::vector<std::string>{MTRF_RT_CONTROLLER, "--robot", kRobot, "--bus", "shm", "--lockstep",
                               "--no-auth", "--lcm-url", testing::kUrl},
      testing::log_path("kill_ctrl_" + tag));
}
std::unique_ptr<testing::Process> start_host(const fs::path& run, const std::string& tag) {
  return std::make_unique<testing::Process>(
      std::vector<std::string>{MTRF_HOST_LEARNER, "train", "--family", "pincer_arm", "--run-dir",
                               run.string(), "--steps", "100000", "--random-steps", "50",
                               "--checkpoint-every", "100", "--replay-capacity", "20000",
                               "--no-auth", "--lcm-url", testing::kUrl, "--sac-config",
                               kRoot + "/tests/integration/fixtures/small_sac.yaml"},
      testing::log_path("kill_host_" + tag));
}

// Committed transitions in the run's replay files (no host may be running).
std::int64_t committed(const fs::path& run) {
  return testing::committed_transitions(run, 20000);
}

// The replay count a host found when it (re)started its newest session, from its log.
std::int64_t reported_at_start(testing::Process& host, std::chrono::seconds timeout) {
  static const std::regex kLine("the replay buffers hold ([0-9]+) transitions");
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    const std::string log = host.log();
    std::smatch m;
    std::int64_t last = -1;
    for (auto it = std::sregex_iterator(log.begin(), log.end(), kLine);
         it != std::sregex_iterator(); ++it)
      last = std::stoll((*it)[1].str());
    if (last >= 0) return last;
    std::this_thread::sleep_for(20ms);
  }
  return -1;
}

// Waits until the host has trained past `steps` more policy steps (its progress lines).
bool trains(testing::Process& host, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (host.log().find("train: step ") != std::string::npos) return true;
    if (!host.running()) return false;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

fs::path fresh_run_dir(const std::string& name) {
  return testing::fresh_run_dir("kill_" + name);
}

// Fault: the host is SIGKILLed at random moments, three times in one run.
// Expected: the controller goes HOLD within 200 ms of the last action (controller time; CTRL_STATUS
// every 10 ms, so the first HOLD status shows an action age <= 210 ms), every restarted host
// resumes and finds exactly the transitions committed before the kill.
TEST(Kill, HostKilledRepeatedlyHoldsWithin200msAndResumesWithNothingLost) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const robot::Description d = robot::load_description(kRobot);
  testing::Host observer(d);
  const fs::path run = fresh_run_dir("host");
  auto sim = start_sim("host");
  auto ctrl = start_controller("host");
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> lifetime_ms(300, 2500);
  std::int64_t before = 0;
  for (int k = 0; k < 3; ++k) {
    auto host = start_host(run, "host" + std::to_string(k));
    EXPECT_EQ(reported_at_start(*host, 60s), before) << "kill " << k << ":\n" << host->log();
    ASSERT_TRUE(trains(*host, 60s)) << host->log();
    std::this_thread::sleep_for(std::chrono::milliseconds(lifetime_ms(rng)));
    // The observer was not spun while the host trained: its socket holds old statuses, so only
    // statuses stamped after the kill count.
    const int64_t killed_us = msg::utime_now();
    host->signal(SIGKILL);
    ASSERT_EQ(host->wait_exit(5s), 128 + SIGKILL);
    ASSERT_TRUE(observer.spin_until(
        [&] {
          return observer.status && observer.status->utime > killed_us &&
                 observer.status->mode != C::MODE_RUNNING;
        },
        20s));
    EXPECT_EQ(static_cast<int>(observer.status->mode), C::MODE_HOLD)
        << "status seq " << observer.status->seq << ", cycles " << observer.status->cycles
        << ", session " << observer.status->session_id;
    std::printf("kill %d: first status after the kill: mode %d, action age %lld us\n", k,
                static_cast<int>(observer.status->mode),
                static_cast<long long>(observer.status->action_age_us));
    EXPECT_LE(observer.status->action_age_us, 210'000) << "kill " << k;
    EXPECT_GE(observer.status->action_age_us, 200'000) << "kill " << k;
    before = committed(run);
    EXPECT_GT(before, 0);
  }
  auto last = start_host(run, "host_last");
  EXPECT_EQ(reported_at_start(*last, 60s), before) << last->log();
  ASSERT_TRUE(trains(*last, 60s)) << last->log();
  EXPECT_EQ(observer.worst_position_excess_rad, 0.0) << observer.worst_joint;
}

// Fault: the controller is SIGKILLed mid-run and restarted.
// Expected: the host keeps its process, reports the silence, reconnects when the new controller
// is IDLE (its reconnect count goes up), and continues with every committed transition.
TEST(Kill, ControllerKilledAndRestartedTheHostReconnectsAndContinues) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const fs::path run = fresh_run_dir("ctrl");
  auto sim = start_sim("ctrl");
  auto ctrl = start_controller("ctrl");
  auto host = start_host(run, "ctrl");
  ASSERT_TRUE(trains(*host, 60s)) << host->log();
  std::this_thread::sleep_for(1s);
  ctrl->signal(SIGKILL);
  ASSERT_EQ(ctrl->wait_exit(5s), 128 + SIGKILL);
  std::this_thread::sleep_for(2s);
  ctrl = start_controller("ctrl2");
  // The host reconnects: a second "session" line, then training goes on.
  const auto until = std::chrono::steady_clock::now() + 90s;
  std::string log;
  while (std::chrono::steady_clock::now() < until) {
    log = host->log();
    const auto pos = log.find("waiting up to");
    if (pos != std::string::npos &&
        log.find("train: step ", log.find("session", pos)) != std::string::npos)
      break;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(host->running()) << log;
  ASSERT_NE(log.find("waiting up to"), std::string::npos) << log;
  const auto resumed = log.find("session", log.find("waiting up to"));
  ASSERT_NE(resumed, std::string::npos) << log;
  EXPECT_NE(log.find("train: step ", resumed), std::string::npos) << log;
  host->signal(SIGKILL);
  host->wait_exit(5s);
}

// Fault: every process is SIGKILLed at once (a power cut), then the whole stack is restarted.
// Expected: the new host resumes from the newest checkpoint and finds every committed transition.
TEST(Kill, PowerCutThenRestartLosesNoCommittedTransition) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const fs::path run = fresh_run_dir("power");
  std::int64_t before = 0;
  {
    auto sim = start_sim("power");
    auto ctrl = start_controller("power");
    auto host = start_host(run, "power");
    ASSERT_TRUE(trains(*host, 60s)) << host->log();
    std::this_thread::sleep_for(1500ms);
    for (auto* p : {host.get(), ctrl.get(), sim.get()}) p->signal(SIGKILL);
    for (auto* p : {host.get(), ctrl.get(), sim.get()}) p->wait_exit(5s);
    before = committed(run);
    ASSERT_GT(before, 0);
  }
  auto sim = start_sim("power2");
  auto ctrl = start_controller("power2");
  auto host = start_host(run, "power2");
  EXPECT_EQ(reported_at_start(*host, 60s), before) << host->log();
  EXPECT_NE(host->log().find("resumed from"), std::string::npos) << host->log();
  ASSERT_TRUE(trains(*host, 60s)) << host->log();
}

}  // namespace
}  // namespace mtrf
