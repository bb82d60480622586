// Reset-free training end to end (issue 7): sim_bridge + rt_controller (lockstep) + the real
// `host_learner train` process over UDP multicast, inside a private network namespace.
//
// Behaviours:
// - a pincer MTRF run follows only declared task-graph edges, uses no simulator reset (the host's
//   count and sim_bridge's own count of set_state both 0), commits a checkpoint, and a second
//   host process resumes it: the replay buffers hold every transition of the first run (counts
//   before == after) and the counters continue instead of restarting;
// - a full disk while checkpointing stops the run with the reason and loses no checkpoint;
// - an operator's hold and e-stop latch until the operator releases them;
// - every method (mtrf, sac, reset_controller, perturbation) runs end to end on the pincer and
//   every family runs MTRF phases in its own scene.

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <sys/mount.h>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "host_fixture.hpp"
#include "mtrf/host/run_folder.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/checkpoint.hpp"
#include "mtrf/sac/replay_buffer.hpp"
#include "process.hpp"
#include "run_dir.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kRoot = MTRF_SOURCE_DIR;

std::string family_key(const std::string& family, const std::string& key) {
  return YAML::LoadFile(kRoot + "/host_learner/config/families/" + family + ".yaml")[key]
      .as<std::string>();
}

std::vector<YAML::Node> metrics(const fs::path& run, const std::string& type) {
  std::vector<YAML::Node> out;
  std::ifstream in(run / "metrics.jsonl");
  for (std::string line; std::getline(in, line);) {
    YAML::Node n = YAML::Load(line);
    if (n["type"].as<std::string>() == type) out.push_back(n);
  }
  return out;
}

std::vector<std::string> with_id(std::vector<std::string> argv, const std::string& id) {
  if (!id.empty()) argv.insert(argv.end(), {"--robot-id", id});
  return argv;
}

// The sim stack of one family's scene, up for the whole test (host processes come and go).
class Stack {
 public:
  // `robot_id` "": the description's own id.
  explicit Stack(const std::string& family, const std::string& robot_id = "")
      : robot_(kRoot + "/" + family_key(family, "robot_file")),
        sim_(with_id({MTRF_SIM_BRIDGE, "--robot", robot_, "--scene",
                      kRoot + "/" + family_key(family, "scene_file"), "--lockstep", "--seed", "3",
                      "--lcm-url", testing::kUrl},
                     robot_id),
             testing::log_path("train_sim_" + family + robot_id)),
        ctrl_(with_id({MTRF_RT_CONTROLLER, "--robot", robot_, "--bus", "shm", "--lockstep",
                       "--no-auth", "--lcm-url", testing::kUrl},
                      robot_id),
              testing::log_path("train_ctrl_" + family + robot_id)) {}
  ~Stack() {
    ctrl_.signal(SIGTERM);
    ctrl_.wait_exit(5s);
    sim_.signal(SIGTERM);
    sim_.wait_exit(5s);
  }
  // Runs `host_learner train` to completion; returns its exit status (log in *log).
  // Starts `host_learner train` (options of the tests: small networks, checkpoints every 100).
  static std::unique_ptr<testing::Process> start_train(const std::string& family,
                                                       const std::string& method,
                                                       const fs::path& run, int steps,
                                                       const std::string& robots = "") {
    std::vector<std::string> argv = {MTRF_HOST_LEARNER,
                                     "train",
                                     "--family",
                                     family,
                                     "--method",
                                     method,
                                     "--run-dir",
                                     run.string(),
                                     "--steps",
                                     std::to_string(steps),
                                     "--random-steps",
                                     "50",
                                     "--checkpoint-every",
                                     "100",
                                     "--summary-every",
                                     "100",
                                     "--replay-capacity",
                                     "5000",
                                     "--no-auth",
                                     "--lcm-url",
                                     testing::kUrl,
                                     "--sac-config",
                                     kRoot + "/tests/integration/fixtures/small_sac.yaml"};
    if (!robots.empty()) argv.insert(argv.end(), {"--robots", robots});
    return std::make_unique<testing::Process>(
        argv, testing::log_path("train_host_" + family + "_" + method));
  }
  // Runs `host_learner train` to completion; returns its exit status (log in *log).
  int train(const std::string& family, const std::string& method, const fs::path& run, int steps,
            std::string* log, const std::string& robots = "") {
    auto host = start_train(family, method, run, steps, robots);
    const int rc = host->wait_exit(180s);
    *log = host->log();
    return rc;
  }
  std::string sim_log() {
    sim_.signal(SIGTERM);
    sim_.wait_exit(5s);
    return sim_.log();
  }

 private:
  std::string robot_;
  testing::Process sim_, ctrl_;
};

// The tests' runs use --replay-capacity 5000.
std::int64_t replay_transitions(const fs::path& run) {
  return testing::committed_transitions(run, 5000);
}

fs::path fresh_run_dir(const std::string& name) {
  return testing::fresh_run_dir("train_" + name);
}

TEST(Training, PincerMtrfFollowsDeclaredEdgesUsesNoResetsAndResumesWithBuffersIntact) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const auto family = host::make_family("pincer_arm", kRoot + "/host_learner/config/families");
  const fs::path run = fresh_run_dir("resume");
  Stack stack("pincer_arm");
  std::string log;
  ASSERT_EQ(stack.train("pincer_arm", "mtrf", run, 300, &log), 0) << log;

  const auto phases = metrics(run, "phase");
  ASSERT_EQ(phases.size(), 3U) << log;  // 300 steps of 100-step phases
  for (const auto& p : phases) {
    const std::string prev = p["prev_task"].as<std::string>();
    const int to = family->task_index(p["task"].as<std::string>());
    if (!prev.empty()) {
      EXPECT_TRUE(family->graph().has_edge(family->task_index(prev), to))
          << prev << " -> " << p["task"].as<std::string>() << " is not a declared edge";
    }
    EXPECT_EQ(p["resets_used"].as<int>(), 0);
  }
  const auto latest = host::RunFolder(run).latest_checkpoint();
  ASSERT_TRUE(latest.has_value());
  const host::RunState first = host::RunFolder::load_state(*latest);
  EXPECT_EQ(first.env_steps, 300);
  const std::int64_t committed = replay_transitions(run);
  EXPECT_EQ(committed, first.learned_transitions);
  EXPECT_GT(committed, 250);  // nearly every step is learnable in a healthy run

  // A second host process continues the run: nothing committed is lost, counters go on.
  ASSERT_EQ(stack.train("pincer_arm", "mtrf", run, 500, &log), 0) << log;
  EXPECT_NE(log.find("resumed from"), std::string::npos) << log;
  const host::RunState second =
      host::RunFolder::load_state(*host::RunFolder(run).latest_checkpoint());
  EXPECT_EQ(second.env_steps, 500);
  EXPECT_EQ(second.phases, 5);
  EXPECT_EQ(replay_transitions(run), second.learned_transitions);
  EXPECT_GE(second.learned_transitions, committed + 150);
  EXPECT_EQ(second.resets_used, 0);
  for (const auto& s : metrics(run, "summary")) EXPECT_EQ(s["resets_used"].as<int>(), 0);

  const std::string sim = stack.sim_log();
  EXPECT_NE(sim.find(" 0 set_state used"), std::string::npos) << sim;
}

// An operator's hold and e-stop latch until the operator releases them (docs/safety.md "Holds"
// and "What a person must do"). Sent by `host_learner operator` while a host trains with the
// shipped fault policy: for 3 s after each, the controller is never RUNNING (the host neither
// resumes the hold, through its decay to SAFE_IDLE, nor resets the e-stop) and CTRL_STATUS says
// what a person must do; once the operator releases it, training goes on and completes.
TEST(Training, AnOperatorsHoldAndEstopLatchUntilTheOperatorReleasesThem) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  using S = controller_status_t;
  const fs::path run = fresh_run_dir("operator");
  const std::string robot_file = kRoot + "/" + family_key("pincer", "robot_file");
  const robot::Description d = robot::load_description(robot_file);
  Stack stack("pincer");
  testing::Host watch(d);
  auto host = Stack::start_train("pincer", "mtrf", run, 400);
  auto op = [&](const std::string& verb) {
    testing::Process p({MTRF_HOST_LEARNER, "operator", verb, "--robot", robot_file, "--no-auth",
                        "--lcm-url", testing::kUrl},
                       testing::log_path("operator_" + verb));
    const int rc = p.wait_exit(10s);
    return rc == 0 ? std::string() : "exit " + std::to_string(rc) + ": " + p.log();
  };
  auto mode_is = [&](int8_t mode) { return watch.status && watch.status->mode == mode; };
  // Every status for 3 s after the first that shows `latched`: none RUNNING, each `latched`.
  auto held_for_3s = [&](auto latched, std::string* attention) {
    if (!watch.spin_until([&] { return watch.status && latched(*watch.status); }, 5s))
      return std::string("never latched");
    std::string broken;
    const auto until = std::chrono::steady_clock::now() + 3s;
    watch.spin_until(
        [&] {
          if (watch.status->mode == S::MODE_RUNNING) broken = "RUNNING again";
          if (!latched(*watch.status)) broken = "released";
          *attention = watch.status->attention;
          return !broken.empty() || std::chrono::steady_clock::now() > until;
        },
        4s);
    return broken;
  };
  ASSERT_TRUE(watch.spin_until([&] { return mode_is(S::MODE_RUNNING); }, 60s)) << host->log();

  ASSERT_EQ(op("hold"), "");
  std::string attention;
  EXPECT_EQ(held_for_3s([](const S& s) { return s.held_by_command != 0; }, &attention), "");
  EXPECT_NE(attention.find("held by an operator"), std::string::npos) << attention;
  ASSERT_EQ(op("resume"), "");
  ASSERT_TRUE(watch.spin_until([&] { return mode_is(S::MODE_RUNNING); }, 20s)) << host->log();
  EXPECT_NE(host->log().find("held by an operator (a commanded HOLD)"), std::string::npos)
      << host->log();

  ASSERT_EQ(op("estop"), "");
  EXPECT_EQ(held_for_3s(
                [](const S& s) {
                  return s.mode == S::MODE_FAULT &&
                         ((s.fault_bits >> safety_event_t::CODE_ESTOP) & 1) != 0;
                },
                &attention),
            "");
  EXPECT_NE(attention.find("estop: release the e-stop"), std::string::npos) << attention;
  EXPECT_NE(host->log().find("waiting for a person to reset it"), std::string::npos)
      << host->log();
  ASSERT_EQ(op("reset_fault"), "");
  ASSERT_TRUE(watch.spin_until([&] { return mode_is(S::MODE_RUNNING); }, 30s)) << host->log();
  EXPECT_EQ(host->wait_exit(180s), 0) << host->log();
  EXPECT_NE(host->log().find("reset by a person"), std::string::npos) << host->log();
}

TEST(Training, EveryMethodRunsEndToEndOnThePincer) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  Stack stack("pincer_arm");
  const std::map<std::string, std::vector<std::string>> slots = {
      {"sac", {"fill_drawer"}},
      {"reset_controller", {"fill_drawer", "reset"}},
      {"perturbation", {"fill_drawer", "perturb"}}};
  for (const auto& [method, names] : slots) {
    const fs::path run = fresh_run_dir(method);
    std::string log;
    ASSERT_EQ(stack.train("pincer_arm", method, run, 200, &log), 0) << method << ":\n" << log;
    const auto phases = metrics(run, "phase");
    ASSERT_EQ(phases.size(), 2U) << method;
    for (const auto& p : phases) {
      const std::string task = p["task"].as<std::string>();
      EXPECT_NE(std::find(names.begin(), names.end(), task), names.end()) << method << ": " << task;
    }
    // Two-policy baselines alternate their policies phase by phase.
    if (names.size() == 2) {
      EXPECT_NE(phases[0]["task"].as<std::string>(), phases[1]["task"].as<std::string>());
    }
  }
}

TEST(Training, TwoRobotsFeedTheSameBuffersEachWithItsOwnTaskGraphState) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const auto family = host::make_family("pincer_arm", kRoot + "/host_learner/config/families");
  Stack a("pincer_arm", "pincer_arm0"), b("pincer_arm", "pincer_arm1");
  const fs::path run = fresh_run_dir("two_robots");
  std::string log;
  ASSERT_EQ(a.train("pincer_arm", "mtrf", run, 400, &log, "pincer_arm0,pincer_arm1"), 0) << log;
  std::map<std::string, std::vector<YAML::Node>> by_robot;
  for (const auto& p : metrics(run, "phase")) by_robot[p["robot"].as<std::string>()].push_back(p);
  ASSERT_EQ(by_robot.size(), 2U);
  for (const auto& [robot, phases] : by_robot) {
    ASSERT_EQ(phases.size(), 2U) << robot;  // 400 steps over two robots of 100-step phases
    // Each robot's graph state is its own: its second phase follows its own first one.
    EXPECT_EQ(phases[1]["prev_task"].as<std::string>(), phases[0]["task"].as<std::string>())
        << robot;
  }
  const host::RunState s = host::RunFolder::load_state(*host::RunFolder(run).latest_checkpoint());
  EXPECT_EQ(s.env_steps, 400);
  EXPECT_EQ(replay_transitions(run), s.learned_transitions);  // one set of buffers
  EXPECT_GT(s.learned_transitions, 350);
}

// Fault: the run folder's file system fills up (a small tmpfs) after the first checkpoint.
// Expected: the host stops with a message that says why (no space), within the next checkpoint
// interval; LATEST still names a complete, loadable checkpoint; the replay files are intact
// (reserved at creation, so a full disk cannot SIGBUS an append).
TEST(Training, DiskFullWhileCheckpointingKeepsThePreviousCheckpointAndSaysWhy) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const fs::path run = fresh_run_dir("disk_full");
  fs::create_directories(run);
  // scripts/netns-run gives the test its own mount namespace: this tmpfs is private to it.
  ASSERT_EQ(::mount("tmpfs", run.c_str(), "tmpfs", 0, "size=8m"), 0) << std::strerror(errno);
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{run};
  Stack stack("pincer_arm");
  auto host = Stack::start_train("pincer_arm", "mtrf", run, 3000);
  const fs::path latest = run / "checkpoints" / "LATEST";
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!fs::exists(latest) && host->running() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(fs::exists(latest)) << host->log();
  {  // Fill the file system.
    std::ofstream filler(run / "filler", std::ios::binary);
    const std::vector<char> chunk(64 * 1024, 'x');
    while (filler.write(chunk.data(), static_cast<std::streamsize>(chunk.size())) &&
           filler.flush()) {
    }
  }
  const int rc = host->wait_exit(60s);
  const std::string log = host->log();
  EXPECT_NE(rc, 0) << log;
  EXPECT_NE(rc, -1) << "the host did not stop within 60 s";
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_NE(log.find("the last good checkpoint is step-"), std::string::npos) << log;
  // The newest committed checkpoint is complete: its state and every agent file load.
  fs::remove(run / "filler");
  const auto checkpoint = host::RunFolder(run).latest_checkpoint();
  ASSERT_TRUE(checkpoint.has_value());
  const host::RunState s = host::RunFolder::load_state(*checkpoint);
  EXPECT_GE(s.env_steps, 100);
  for (const auto& entry : fs::directory_iterator(*checkpoint)) {
    if (entry.path().extension() == ".agent") {
      EXPECT_NO_THROW(sac::CheckpointReader::from_file(entry.path().string())) << entry.path();
    }
  }
  EXPECT_GE(replay_transitions(run), s.learned_transitions);
}

class FamilyRun : public ::testing::TestWithParam<std::string> {};

TEST_P(FamilyRun, RunsMtrfPhasesInItsScene) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const std::string family = GetParam();
  Stack stack(family);
  const fs::path run = fresh_run_dir(family);
  std::string log;
  ASSERT_EQ(stack.train(family, "mtrf", run, 200, &log), 0) << log;
  const auto phases = metrics(run, "phase");
  ASSERT_EQ(phases.size(), 2U);
  const auto summary = metrics(run, "summary");
  ASSERT_FALSE(summary.empty());
  EXPECT_GE(summary.back()["learned"].as<int>(), 150) << log;  // the robot stayed RUNNING
}

INSTANTIATE_TEST_SUITE_P(Families, FamilyRun,
                         ::testing::Values("valve", "pipe", "lightbulb", "basketball"));

}  // namespace
}  // namespace mtrf
