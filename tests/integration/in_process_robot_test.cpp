// The in-process simulated robot (sim_robot/) and pipelined training on it.
//
// Behaviours:
// - for the same scene, seed and actions, the in-process robot's joint trajectories are
//   bit-identical to those of the three-process lockstep stack (sim_bridge + rt_controller +
//   the host over UDP multicast): observed q and qd compared exactly, step by step, on the
//   23-joint hand-arm robot with both hand targets and arm (IK) targets moving;
// - `host_learner train --stack in-process` run twice with the same seed stores identical
//   transitions and ends with identical weights (pipelined training is deterministic);
// - while it trains, its STATE, CTRL_STATUS, OBS and TRAINING reach a listener on the UDP
//   multicast group (what lcm-spy and lcm-log see), and none of its ACTION, COMMAND or
//   SIM_COMMAND do;
// - by default (the run-level warm-up) a policy trains from its first batch instead of waiting
//   for a warm-up of its own (--random-steps -1);
// - with --share-data every task's policy stores every learnable transition (the same
//   observations, its own rewards) and trains on it every step, deterministically for a seed,
//   and a resumed run keeps each buffer at one transition per learned step.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "host_fixture.hpp"
#include "mtrf/host/in_process_robots.hpp"
#include "mtrf/host/robot_env.hpp"
#include "mtrf/host/run_folder.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/msg/messages.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/replay_buffer.hpp"
#include "process.hpp"
#include "run_dir.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kRoot = MTRF_SOURCE_DIR;
constexpr int kSteps = 30;

// q and qd of every observation of a session driven by a scripted host: hand joints follow a
// sinusoid around their observed positions, the end effector a small circle around its own.
std::vector<std::vector<double>> scripted_run(const robot::Description& d, host::RobotEnv& env) {
  env.start_session(1);
  const std::size_t n_hand = d.hand_joints().size();
  std::vector<std::vector<double>> trajectory;
  for (int k = 0; k < kSteps; ++k) {
    const observation_t& obs = env.next_observation();
    std::vector<double> sample(obs.q.begin(), obs.q.end());
    sample.insert(sample.end(), obs.qd.begin(), obs.qd.end());
    trajectory.push_back(sample);
    action_t a = msg::make_action(robot::to_message_layout(d));
    const std::vector<int> hand = d.hand_joints();
    for (std::size_t h = 0; h < n_hand; ++h) {
      a.hand_q_target[h] = obs.q[static_cast<std::size_t>(hand[h])] +
                           0.05 * std::sin(0.7 * static_cast<double>(k) + static_cast<double>(h));
    }
    std::copy(std::begin(obs.ee_pos), std::end(obs.ee_pos), a.ee_pos_target);
    a.ee_pos_target[0] += 0.01 * std::cos(0.5 * static_cast<double>(k));
    a.ee_pos_target[1] += 0.01 * std::sin(0.5 * static_cast<double>(k));
    std::copy(std::begin(obs.ee_quat), std::end(obs.ee_quat), a.ee_quat_target);
    env.send_action(obs, a);
  }
  return trajectory;
}

host::RobotEnvConfig env_config(const robot::Description& d) {
  host::RobotEnvConfig c;
  c.robot_id = d.id;
  c.lcm_url = testing::kUrl;
  c.timeout = 30s;
  return c;
}

TEST(InProcessRobot, JointTrajectoriesBitIdenticalToTheThreeProcessLockstepStack) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const robot::Description d = robot::load_description(kRoot + "/config/robots/dhand_sawyer.yaml");
  const std::string scene = kRoot + "/models/scenes/valve.xml";

  std::vector<std::vector<double>> processes;
  {
    testing::Process sim({MTRF_SIM_BRIDGE, "--robot", d.source_path, "--scene", scene, "--lockstep",
                          "--seed", "7", "--lcm-url", testing::kUrl},
                         testing::log_path("inproc_sim"));
    testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", d.source_path, "--bus", "shm",
                           "--lockstep", "--no-auth", "--lcm-url", testing::kUrl},
                          testing::log_path("inproc_ctrl"));
    host::RobotEnv env(robot::to_message_layout(d), env_config(d));
    processes = scripted_run(d, env);
  }
  host::RobotEnvConfig local = env_config(d);
  local.local_robot = host::in_process_robots(testing::kUrl);
  local.local_spec = {d.source_path, scene, 7};
  host::RobotEnv env(robot::to_message_layout(d), local);
  const auto in_process = scripted_run(d, env);

  ASSERT_EQ(processes.size(), static_cast<std::size_t>(kSteps));
  ASSERT_EQ(in_process.size(), processes.size());
  for (std::size_t k = 0; k < processes.size(); ++k) {
    for (std::size_t i = 0; i < processes[k].size(); ++i) {
      ASSERT_EQ(in_process[k][i], processes[k][i])
          << "step " << k << ", value " << i << " differs";  // exact
    }
  }
  // The robot did move, arm and hand: the comparison is not of two resting trajectories.
  double arm = 0, hand = 0;
  for (int j : d.arm_joints()) {
    const auto i = static_cast<std::size_t>(j);
    arm = std::max(arm, std::abs(processes.back()[i] - processes[0][i]));
  }
  for (int j : d.hand_joints()) {
    const auto i = static_cast<std::size_t>(j);
    hand = std::max(hand, std::abs(processes.back()[i] - processes[0][i]));
  }
  EXPECT_GT(arm, 0.005);
  EXPECT_GT(hand, 0.01);
}

// Counts the messages per channel on the UDP multicast group until stopped.
class Listener {
 public:
  Listener() : lcm_(testing::kUrl) {
    lcm_.subscribe(".*", &Listener::on_message, this)->setQueueCapacity(10000);
    thread_ = std::thread([this] {
      while (!stop_.load()) lcm_.handleTimeout(20);
    });
  }
  ~Listener() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  // After stop().
  int count(const std::string& channel) const {
    const auto it = counts_.find(channel);
    return it == counts_.end() ? 0 : it->second;
  }

 private:
  void on_message(const lcm::ReceiveBuffer* /*rbuf*/, const std::string& channel) {
    ++counts_[channel];
  }
  lcm::LCM lcm_;
  std::map<std::string, int> counts_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

int train_in_process(const fs::path& run, const std::string& log_name,
                     std::vector<std::string> extra = {"--random-steps", "50"},
                     const std::string& steps = "300") {
  std::vector<std::string> argv = {MTRF_HOST_LEARNER,
                                   "train",
                                   "--family",
                                   "pincer_arm",
                                   "--method",
                                   "mtrf",
                                   "--run-dir",
                                   run.string(),
                                   "--steps",
                                   steps,
                                   "--seed",
                                   "5",
                                   "--checkpoint-every",
                                   "300",
                                   "--summary-every",
                                   "100",
                                   "--no-auth",
                                   "--lcm-url",
                                   testing::kUrl,
                                   "--stack",
                                   "in-process",
                                   "--sac-config",
                                   kRoot + "/tests/integration/fixtures/small_sac.yaml"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  testing::Process host(argv, testing::log_path(log_name));
  const int rc = host.wait_exit(180s);
  if (rc != 0) ADD_FAILURE() << host.log();
  return rc;
}

TEST(InProcessRobot, PipelinedTrainingIsDeterministicAndItsTelemetryIsOnLcm) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const fs::path a = testing::fresh_run_dir("inproc_a"), b = testing::fresh_run_dir("inproc_b");
  Listener listener;
  ASSERT_EQ(train_in_process(a, "inproc_train_a"), 0);
  listener.stop();
  ASSERT_EQ(train_in_process(b, "inproc_train_b"), 0);

  // Identical transitions (every task's replay file) and identical weights (the checkpoint).
  int replay_files = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    if (entry.path().extension() != ".replay") continue;
    ++replay_files;
    const std::string bytes = file_bytes(entry.path());
    EXPECT_GT(bytes.size(), 0U);
    EXPECT_TRUE(bytes == file_bytes(b / entry.path().filename()))
        << entry.path().filename() << " differs between the two runs";
  }
  EXPECT_GE(replay_files, 1);
  EXPECT_GE(testing::committed_transitions(a, 200'000), 250);
  const fs::path checkpoint = fs::path("checkpoints") / "LATEST";
  ASSERT_TRUE(fs::exists(a / checkpoint) && fs::exists(b / checkpoint));
  int agents = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a / "checkpoints")) {
    if (entry.path().extension() != ".agent") continue;
    ++agents;
    EXPECT_TRUE(file_bytes(entry.path()) == file_bytes(b / fs::relative(entry.path(), a)))
        << fs::relative(entry.path(), a) << " differs between the two runs";
  }
  EXPECT_GE(agents, 3);  // the pincer's three tasks

  // What lcm-spy shows: the run's telemetry, live on the multicast group (10 s of simulated
  // time: STATE and CTRL_STATUS at the status rate, OBS at the policy rate, TRAINING per phase).
  const robot::Description d = robot::load_description(kRoot + "/config/robots/pincer_arm.yaml");
  const auto on = [&](std::string_view name) { return listener.count(msg::channel(d.id, name)); };
  EXPECT_GE(on(msg::kChannelState), 300);
  EXPECT_GE(on(msg::kChannelControllerStatus), 300);
  EXPECT_GE(on(msg::kChannelObservation), 300);
  EXPECT_GE(on(msg::kChannelTraining), 3);
  EXPECT_EQ(on(msg::kChannelAction), 0);
  EXPECT_EQ(on(msg::kChannelCommand), 0);
  EXPECT_EQ(on(msg::kChannelSimCommand), 0);
}

// updates_per_step of every summary line of a run.
std::vector<double> updates_per_step(const fs::path& run) {
  std::vector<double> out;
  std::ifstream in(run / "metrics.jsonl");
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("\"updates_per_step\": ");
    if (line.find("\"type\": \"summary\"") == std::string::npos || at == std::string::npos)
      continue;
    out.push_back(std::atof(line.c_str() + at + 20));
  }
  return out;
}

// By default the run's first 1000 steps are random (the whole 300-step run here), and no policy
// waits for a warm-up of its own: each trains from its first batch (32 transitions here). With
// the per-policy warm-up (--random-steps -1 --initial-random-steps 1000) it would wait the whole
// run.
TEST(InProcessRobot, RunLevelWarmUpByDefaultLetsAPolicyTrainFromItsFirstBatch) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const fs::path own = testing::fresh_run_dir("inproc_own"),
                 run = testing::fresh_run_dir("inproc_run");
  ASSERT_EQ(train_in_process(own, "inproc_own",
                             {"--random-steps", "-1", "--initial-random-steps", "1000"}),
            0);
  ASSERT_EQ(train_in_process(run, "inproc_run", {}), 0);
  const std::vector<double> waited = updates_per_step(own), trained = updates_per_step(run);
  ASSERT_EQ(waited.size(), 3U);
  ASSERT_EQ(trained.size(), 3U);
  for (double u : waited) EXPECT_EQ(u, 0.0) << "a policy trained inside its own warm-up";
  // From the 32nd transition of a task's pool on, each of its steps earns an update.
  for (double u : trained) EXPECT_GT(u, 0.5) << "the policy did not train from its first batch";
}

// Every task's replay buffer of a pincer run (the run's default capacity).
std::vector<sac::ReplayBuffer> task_buffers(const fs::path& run, const host::TaskFamily& f) {
  std::vector<sac::ReplayBuffer> out;
  for (int t = 0; t < f.num_tasks(); ++t) {
    out.push_back(sac::ReplayBuffer::open_file((run / (f.task_name(t) + ".replay")).string(),
                                               f.obs_dim(), f.act_dim(), 200'000));
  }
  return out;
}

std::int64_t learned_transitions(const fs::path& run) {
  return host::RunFolder::load_state(*host::RunFolder(run).latest_checkpoint()).learned_transitions;
}

// --share-data on the pincer (its tasks share one action box, so every transition is every
// task's): every task's buffer holds every learned transition, the same observations in the same
// order, each with its own task's reward; every policy trains every step (about one update per
// task and step once the pools hold a batch); two runs of a seed store and learn the same; a
// resumed run goes on with one transition per learned step in each buffer.
TEST(InProcessRobot, SharedDataTrainsEveryTaskPolicyOnEveryTransition) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const auto family = host::make_family("pincer_arm", kRoot + "/host_learner/config/families");
  const fs::path a = testing::fresh_run_dir("inproc_share_a"),
                 b = testing::fresh_run_dir("inproc_share_b");
  const std::vector<std::string> share = {"--random-steps", "50", "--share-data"};
  ASSERT_EQ(train_in_process(a, "inproc_share_a", share, "200"), 0);
  ASSERT_EQ(train_in_process(b, "inproc_share_b", share, "200"), 0);

  const fs::path checkpoint_a = *host::RunFolder(a).latest_checkpoint(),
                 checkpoint_b = *host::RunFolder(b).latest_checkpoint();
  for (int t = 0; t < family->num_tasks(); ++t) {
    const std::string replay = family->task_name(t) + ".replay";
    EXPECT_TRUE(file_bytes(a / replay) == file_bytes(b / replay)) << replay << " differs";
    const std::string agent = family->task_name(t) + ".agent";
    EXPECT_TRUE(file_bytes(checkpoint_a / agent) == file_bytes(checkpoint_b / agent))
        << agent << " differs";
  }
  const std::int64_t learned = learned_transitions(a);
  EXPECT_GT(learned, 150);
  {
    const std::vector<sac::ReplayBuffer> buffers = task_buffers(a, *family);
    bool relabelled = false;
    for (const sac::ReplayBuffer& r : buffers) ASSERT_EQ(r.size(), learned) << r.path();
    for (std::int64_t i = 0; i < learned; ++i) {
      const sac::TransitionView first = buffers[0].at(i);
      for (std::size_t t = 1; t < buffers.size(); ++t) {
        const sac::TransitionView other = buffers[t].at(i);
        ASSERT_TRUE(
            std::equal(first.obs.begin(), first.obs.end(), other.obs.begin()) &&
            std::equal(first.next_obs.begin(), first.next_obs.end(), other.next_obs.begin()) &&
            std::equal(first.action.begin(), first.action.end(), other.action.begin()))
            << "transition " << i << " of task " << t;
        relabelled = relabelled || other.reward != first.reward;
      }
    }
    EXPECT_TRUE(relabelled) << "every task stored the same rewards";
  }
  const std::vector<double> updates = updates_per_step(a);
  ASSERT_EQ(updates.size(), 2U);
  EXPECT_GT(updates.back(), family->num_tasks() - 0.5) << "not every policy trained every step";

  ASSERT_EQ(train_in_process(a, "inproc_share_resumed", share, "300"), 0);
  const std::int64_t resumed = learned_transitions(a);
  EXPECT_GT(resumed, learned + 50);
  for (const sac::ReplayBuffer& r : task_buffers(a, *family))
    EXPECT_EQ(r.size(), resumed) << r.path();
}

}  // namespace
}  // namespace mtrf
