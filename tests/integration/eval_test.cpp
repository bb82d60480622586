// Evaluation end to end (issue 7, docs/training.md "Evaluation"): sim_bridge + rt_controller
// (lockstep) + `host_learner train` with a periodic evaluation + `host_learner eval`, over UDP
// multicast inside a private network namespace.
//
// Behaviours:
// - training archives the SIM_STATE seen at each phase start under the new phase's task, and
//   stays reset-free: resets_used is 0 in every phase and summary line, also around the
//   periodic evaluation pass it ran (--eval-every);
// - `host_learner eval --trials 3` writes one eval line per non-perturbation task with
//   trials <= 3 and 0 <= ci_lo <= rate <= ci_hi <= 1;
// - every restore is accounted for: sim_bridge's own set_state count equals the restores the
//   eval lines report;
// - each rollout starts at its archived joint positions (MuJoCo qpos of the robot joints vs the
//   rollout's first observation, within the encoders' quantization), and restoring never trips
//   a limit: the only FAULT the controller reports is the restore protocol's own estop, no
//   joint goes past its hard range and no measured torque past its limit.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include "host_fixture.hpp"
#include "mtrf/host/state_archive.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kRoot = MTRF_SOURCE_DIR;

std::vector<YAML::Node> lines(const fs::path& file, const std::string& type = "") {
  std::vector<YAML::Node> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    YAML::Node n = YAML::Load(line);
    if (type.empty() || n["type"].as<std::string>() == type) out.push_back(n);
  }
  return out;
}

// Runs `argv` to completion (up to `timeout`) while the host fixture listens to the robot.
int run_listening(testing::Host& host, std::vector<std::string> argv, const std::string& log_name,
                  std::chrono::seconds timeout, std::string* log) {
  testing::Process p(std::move(argv), testing::log_path(log_name));
  const auto until = testing::Clock::now() + timeout;
  while (p.running() && testing::Clock::now() < until) host.spin(20ms);
  const int rc = p.wait_exit(1s);
  *log = p.log();
  return rc;
}

TEST(Evaluation, RestoresArchivedStartsSafelyAndReportsEveryRestore) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const std::string robot_file = kRoot + "/config/robots/pincer_arm.yaml";
  const std::string scene = kRoot + "/models/scenes/pincer_arm_drawer.xml";
  const robot::Description d = robot::load_description(robot_file);
  const auto family = host::make_family("pincer_arm", kRoot + "/host_learner/config/families");
  const fs::path run = fs::temp_directory_path() / ("mtrf_eval_" + std::to_string(getpid()));
  fs::remove_all(run);

  testing::Process sim({MTRF_SIM_BRIDGE, "--robot", robot_file, "--scene", scene, "--lockstep",
                        "--seed", "3", "--lcm-url", testing::kUrl},
                       testing::log_path("eval_sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", robot_file, "--bus", "shm", "--lockstep",
                         "--no-auth", "--lcm-url", testing::kUrl},
                        testing::log_path("eval_ctrl"));
  testing::Host host(d);
  ASSERT_TRUE(host.good());

  // Training: 300 steps = 3 phases; a periodic pass (one trial per task) at the boundary at 200.
  std::string log;
  ASSERT_EQ(run_listening(host,
                          {MTRF_HOST_LEARNER,
                           "train",
                           "--family",
                           "pincer_arm",
                           "--method",
                           "mtrf",
                           "--run-dir",
                           run.string(),
                           "--steps",
                           "300",
                           "--random-steps",
                           "50",
                           "--checkpoint-every",
                           "100",
                           "--summary-every",
                           "100",
                           "--replay-capacity",
                           "5000",
                           "--eval-every",
                           "200",
                           "--eval-trials",
                           "1",
                           "--no-auth",
                           "--lcm-url",
                           testing::kUrl,
                           "--sac-config",
                           kRoot + "/tests/integration/fixtures/small_sac.yaml"},
                          "eval_train", 120s, &log),
            0)
      << log;
  const fs::path metrics = run / "metrics.jsonl";
  const auto phases = lines(metrics, "phase");
  ASSERT_EQ(phases.size(), 3U) << log;
  for (const auto& p : phases) EXPECT_EQ(p["resets_used"].as<int>(), 0);
  const auto periodic = lines(metrics, "eval");
  ASSERT_FALSE(periodic.empty()) << "no periodic evaluation pass:\n" << log;
  for (const auto& e : periodic) {
    EXPECT_EQ(e["env_step"].as<int>(), 200);
    EXPECT_LE(e["trials"].as<int>(), 1);
  }

  // Every phase start after the first is archived under the task that ran next.
  host::StateArchive archive(run / "archive");
  std::map<std::int64_t, host::ArchivedState> archived;  // by env_step
  std::size_t total = 0;
  for (int t = 0; t < family->num_tasks(); ++t) {
    for (auto& s : archive.load(family->task_name(t))) {
      archived[s.env_step] = s;
      ++total;
    }
  }
  EXPECT_EQ(total, phases.size()) << "one archived start state per phase boundary";

  // The evaluation proper, on the same stack.
  ASSERT_EQ(run_listening(host,
                          {MTRF_HOST_LEARNER, "eval", "--run-dir", run.string(), "--trials", "3",
                           "--no-auth", "--lcm-url", testing::kUrl},
                          "eval_eval", 120s, &log),
            0)
      << log;
  std::vector<YAML::Node> final_pass;
  for (const auto& e : lines(metrics, "eval"))
    if (e["env_step"].as<int>() == 300) final_pass.push_back(e);
  std::vector<std::string> evaluated;
  int trials = 0;
  for (const auto& e : final_pass) {
    evaluated.push_back(e["task"].as<std::string>());
    const int n = e["trials"].as<int>();
    trials += n;
    EXPECT_LE(n, 3);
    EXPECT_LE(e["successes"].as<int>(), n);
    const double lo = e["ci_lo"].as<double>(), hi = e["ci_hi"].as<double>();
    EXPECT_LE(0.0, lo);
    EXPECT_LE(hi, 1.0);
    if (n > 0) {
      const double rate = e["rate"].as<double>();
      EXPECT_LE(lo, rate);
      EXPECT_LE(rate, hi);
      EXPECT_DOUBLE_EQ(rate, e["successes"].as<double>() / n);
    } else {
      EXPECT_TRUE(e["rate"].IsNull());  // no archived start state for it yet
    }
  }
  std::vector<std::string> expected;
  for (int t = 0; t < family->num_tasks(); ++t)
    if (!family->is_perturbation(t)) expected.push_back(family->task_name(t));
  EXPECT_EQ(evaluated, expected);
  int expected_trials = 0;
  for (const std::string& task : expected)
    expected_trials += static_cast<int>(std::min<std::size_t>(archive.load(task).size(), 3));
  EXPECT_EQ(trials, expected_trials) << "each task uses up to 3 of its archived states";
  EXPECT_GT(trials, 0);

  // Training stayed reset-free; the restores are all evaluation's, and all reported.
  for (const auto& s : lines(metrics, "summary")) EXPECT_EQ(s["resets_used"].as<int>(), 0);
  std::int64_t reported = 0;
  for (const auto& e : lines(metrics, "eval")) reported += e["restores"].as<std::int64_t>();
  ctrl.signal(SIGTERM);
  ctrl.wait_exit(5s);
  sim.signal(SIGTERM);
  ASSERT_EQ(sim.wait_exit(5s), 0);
  const std::string sim_log = sim.log();
  const auto at = sim_log.find(" set_state used");
  ASSERT_NE(at, std::string::npos) << sim_log;
  const auto from = sim_log.rfind(", ", at);
  EXPECT_EQ(std::stoll(sim_log.substr(from + 2, at - from - 2)), reported) << sim_log;
  EXPECT_GE(reported, trials + 2);  // the trials, and each pass's return to where it started

  // Each rollout started at its archived joint positions.
  char error[512] = "";
  mjModel* m = mj_loadXML(scene.c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  std::vector<int> qpos_adr;
  for (const auto& j : d.joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
    ASSERT_GE(id, 0) << j.name;
    qpos_adr.push_back(m->jnt_qposadr[id]);
  }
  mj_deleteModel(m);
  const auto rollouts = lines(run / "eval" / "trials.jsonl");
  std::size_t all_trials = 0;
  for (const auto& e : lines(metrics, "eval")) all_trials += e["trials"].as<std::size_t>();
  ASSERT_EQ(rollouts.size(), all_trials);
  double worst_start_error = 0;
  for (const auto& r : rollouts) {
    const auto it = archived.find(r["archive_env_step"].as<std::int64_t>());
    ASSERT_NE(it, archived.end());
    const auto start_q = r["start_q"].as<std::vector<double>>();
    ASSERT_EQ(start_q.size(), d.joints.size());
    for (std::size_t j = 0; j < start_q.size(); ++j) {
      const double want = it->second.state.qpos[static_cast<std::size_t>(qpos_adr[j])];
      worst_start_error = std::max(worst_start_error, std::abs(start_q[j] - want));
    }
  }
  EXPECT_LT(worst_start_error, 3e-3) << "rad";
  std::printf("worst start error %.2e rad over %zu rollouts, %lld restores\n", worst_start_error,
              rollouts.size(), static_cast<long long>(reported));

  // No limit was exceeded, and the only fault was the restores' own estop.
  EXPECT_LE(host.worst_position_excess_rad, 0.0) << host.worst_joint;
  EXPECT_LE(host.worst_torque_excess_Nm, 1e-6) << host.worst_joint;
  for (const std::string& e : host.events) {
    // "<detail> (<mode before>-><mode after>)": an event that put the controller into FAULT.
    if (e.find("->5)") != std::string::npos && e.find("(5->5)") == std::string::npos) {
      EXPECT_EQ(e.rfind("estop", 0), 0U) << e;
    }
  }
  fs::remove_all(run);
}

}  // namespace
}  // namespace mtrf
