// Training throughput, in one run, per family (default: pincer and basketball), measured side by
// side on this machine:
//   update alone  SacLearner's work per environment step with nothing else running: store one
//                 transition, one SAC update (released MTRF settings: 256x256, batch 256, the
//                 minibatch sampled from a full replay buffer) and the acting snapshot's refresh;
//                 one thread, as training runs it;
//   stack alone   policy steps/s of the simulated robot answered by a trivial policy (uniform
//                 random actions through the family's action mapping), no learning: on the
//                 in-process robot, and on sim_bridge + rt_controller (lockstep) over UDP;
//   training      `host_learner train` (host::train, MTRF, one update per step) on both stacks:
//                 the median steps/s of the summary intervals that ran one update per step,
//                 and where a step's time went (waiting for the robot, updating, the rest).
// The three are measured one right after the other ("alone" ones: medians of 5 chunks), and
// that --repeats times (default 3). One JSON line per family and stack, medians over the
// repetitions:
//   {"bench": "training_throughput", "family", "stack", "repeats", "update_only_per_s",
//    "stack_only_per_s", "steps_per_s", "ratio" (steps_per_s / min(update_only_per_s,
//    stack_only_per_s), per repetition), "updates_per_step", "step_ms": {robot, update,
//    other}, "checkpoint_ms", "eval_s_per_pass"}
// The periodic evaluation (5 trials per task at the end) and the checkpoints run in the
// training measurement; their costs are reported from the trainer's own summary lines.
// Needs the multicast route of scripts/netns-run (the three-process stack speaks UDP, and the
// in-process robot mirrors its telemetry). Usage:
//   scripts/netns-run build/bench/training_throughput/mtrf_bench_training_throughput
//       [--families pincer,basketball] [--steps 3000] [--stack-steps 1000] [--repeats 3]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <memory>
#include <signal.h>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "mtrf/host/in_process_robots.hpp"
#include "mtrf/host/robot_env.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/host/trainer.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/rng.hpp"
#include "mtrf/sac/sac_learner.hpp"
#include "mtrf/sac/threads.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace mtrf;
using Clock = std::chrono::steady_clock;

const std::string kRoot = MTRF_SOURCE_DIR;
const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";
// The "alone" figures are medians over this many equal chunks: a shared VM slows down for
// seconds at a time, and one slow stretch should not set the figure.
constexpr int kChunks = 5;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// A child process (sim_bridge, rt_controller) with its stderr in a log file; SIGTERM on exit.
class Child {
 public:
  Child(std::vector<std::string> argv, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0)
      throw std::runtime_error("cannot start " + argv[0]);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

 private:
  pid_t pid_ = -1;
};

// sim_bridge + rt_controller in lockstep over the shared-memory buses, as scripts/run-sim
// --stack processes starts them.
struct ProcessStack {
  ProcessStack(const std::string& robot, const std::string& scene, const fs::path& logs)
      : sim({MTRF_SIM_BRIDGE, "--robot", robot, "--scene", scene, "--lockstep", "--seed", "1",
             "--lcm-url", kUrl},
            logs / "sim_bridge.log"),
        ctrl({MTRF_RT_CONTROLLER, "--robot", robot, "--bus", "shm", "--lockstep", "--no-auth",
              "--lcm-url", kUrl},
             logs / "rt_controller.log") {}
  Child sim, ctrl;
};

// store + one update + snapshot refresh per call, from a full buffer of random transitions.
double update_only_per_s(const host::TaskFamily& family, int updates) {
  sac::SacConfig c = sac::SacConfig::released_mtrf(family.obs_dim(), family.act_dim());
  c.initial_random_steps = 0;
  sac::SacLearner learner(c, sac::ReplayBuffer::in_memory(c.obs_dim, c.act_dim, 20'000));
  sac::Rng rng(7);
  std::vector<float> o(static_cast<std::size_t>(c.obs_dim)), a(static_cast<std::size_t>(c.act_dim)),
      next(o.size());
  auto random = [&](std::vector<float>& v) {
    for (float& x : v) x = rng.uniform(-1.0f, 1.0f);
  };
  for (int i = 0; i < 20'000; ++i) {
    random(o), random(a), random(next);
    learner.replay().append(o, a, -1.0f, next, false);
  }
  for (int i = 0; i < 5; ++i) {  // warm-up: every workspace sized
    learner.store(o, a, -1.0f, next, false);
    learner.train();
  }
  std::vector<double> rates;
  for (int chunk = 0; chunk < kChunks; ++chunk) {
    const auto t0 = Clock::now();
    for (int i = 0; i < updates / kChunks; ++i) {
      random(o), random(a), random(next);
      learner.store(o, a, -1.0f, next, false);
      learner.train();
    }
    rates.push_back((updates / kChunks) / seconds_since(t0));
  }
  return median(rates);
}

// Policy steps/s of a session answered at once by uniform random actions.
double stack_only_per_s(const host::TaskFamily& family, const robot::Description& d,
                        host::RobotEnvConfig env_config, int steps) {
  host::RobotEnv env(robot::to_message_layout(d), env_config);
  env.start_session(1);
  sac::Rng rng(3);
  std::vector<float> a(static_cast<std::size_t>(family.act_dim()));
  const observation_t* obs = &env.next_observation();
  std::vector<double> rates;
  for (int chunk = 0; chunk < kChunks; ++chunk) {
    const auto t0 = Clock::now();
    for (int k = 0; k < steps / kChunks; ++k) {
      for (float& x : a) x = rng.uniform(-1.0f, 1.0f);
      env.send_action(*obs, family.action(0, *obs, a, k % 100));
      obs = &env.next_observation();
    }
    rates.push_back((steps / kChunks) / seconds_since(t0));
  }
  return median(rates);
}

struct Training {
  double steps_per_s = NAN, updates_per_step = NAN, robot_ms = NAN, update_ms = NAN, other_ms = NAN,
         checkpoint_ms = NAN, eval_s_per_pass = NAN;
};

// host::train, MTRF, the released SAC settings; the figures from its summary lines.
Training train(const std::string& family, const fs::path& run, int steps,
               host::LocalRobotFactory local) {
  fs::remove_all(run);
  host::TrainOptions o;
  o.family = family;
  o.method = "mtrf";
  o.run_dir = run.string();
  o.config_dir = kRoot + "/host_learner/config/families";
  o.source_dir = kRoot;
  o.lcm_url = kUrl;
  o.no_auth = true;
  o.steps = steps;
  // Every step acts from its network (what the figures measure) and updates from the 256th
  // transition of each task on: no warm-up of either kind.
  o.random_steps = -1;
  o.initial_random_steps = 0;
  o.summary_every = 250;
  o.checkpoint_every = 1000;
  o.eval_every = steps;  // one pass at the end, 5 trials per task
  o.local_robot = std::move(local);
  if (host::train(o) != 0) throw std::runtime_error("training on " + family + " stopped");
  Training t;
  std::vector<double> rates, robot, update, other, checkpoints;
  std::ifstream in(run / "metrics.jsonl");
  double eval_s = 0;
  int evals = 0;
  for (std::string line; std::getline(in, line);) {
    const YAML::Node n = YAML::Load(line);
    const std::string type = n["type"].as<std::string>();
    if (type == "eval") continue;
    if (type != "summary") continue;
    auto value = [&](const YAML::Node& v) { return v.IsNull() ? NAN : v.as<double>(); };
    if (value(n["eval_s"]) > 0) {
      eval_s += value(n["eval_s"]);
      ++evals;
    }
    if (std::isfinite(value(n["checkpoint_ms"]))) checkpoints.push_back(value(n["checkpoint_ms"]));
    // Intervals with one update per step (a task's first 256 transitions earn none) and no
    // evaluation: the steady rate of training.
    if (value(n["updates_per_step"]) < 0.99 || value(n["eval_s"]) > 0) continue;
    rates.push_back(value(n["steps_per_s"]));
    robot.push_back(value(n["step_ms"]["robot"]));
    update.push_back(value(n["step_ms"]["update"]));
    other.push_back(value(n["step_ms"]["other"]));
    t.updates_per_step = value(n["updates_per_step"]);
  }
  t.steps_per_s = median(rates);
  t.robot_ms = median(robot);
  t.update_ms = median(update);
  t.other_ms = median(other);
  t.checkpoint_ms = median(checkpoints);
  t.eval_s_per_pass = evals > 0 ? eval_s / evals : NAN;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"training throughput: update alone, stack alone and training, both stacks"};
  std::string families = "pincer,basketball";
  int steps = 3000, stack_steps = 1000, updates = 500, repeats = 3;
  app.add_option("--families", families, "comma-separated families")->capture_default_str();
  app.add_option("--steps", steps, "training steps per run")->capture_default_str();
  app.add_option("--stack-steps", stack_steps, "policy steps of each stack-alone run")
      ->capture_default_str();
  app.add_option("--updates", updates, "updates of the update-alone measurement")
      ->capture_default_str();
  app.add_option("--repeats", repeats, "repetitions of the three measurements (medians)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (std::getenv("MTRF_IN_NETNS") == nullptr) {
    std::fprintf(stderr, "training_throughput: run it inside scripts/netns-run\n");
    return 2;
  }
  sac::set_num_threads(1);
  const fs::path work =
      fs::temp_directory_path() / ("mtrf_training_throughput_" + std::to_string(getpid()));
  fs::create_directories(work);
  std::stringstream list(families);
  for (std::string name; std::getline(list, name, ',');) {
    const auto family = host::make_family(name, kRoot + "/host_learner/config/families");
    const std::string robot_path = kRoot + "/" + family->robot_file();
    const std::string scene_path = kRoot + "/" + family->scene_file();
    const robot::Description d = robot::load_description(robot_path);
    for (const bool in_process : {true, false}) {
      // Each repetition measures the three figures one right after the other; the ratio is
      // taken per repetition, so a slow stretch of the VM moves all three or none.
      std::vector<double> update_rates, stack_rates, ratios;
      std::vector<Training> runs;
      for (int rep = 0; rep < repeats; ++rep) {
        const fs::path logs =
            work / (name + (in_process ? "_in_process_" : "_processes_") + std::to_string(rep));
        fs::create_directories(logs);
        update_rates.push_back(update_only_per_s(*family, updates));
        host::RobotEnvConfig env;
        env.robot_id = d.id;
        env.lcm_url = kUrl;
        env.timeout = std::chrono::seconds(30);
        if (in_process) {
          env.local_robot = host::in_process_robots(kUrl);
          env.local_spec = {robot_path, scene_path, 1};
          stack_rates.push_back(stack_only_per_s(*family, d, env, stack_steps));
          runs.push_back(train(name, logs / "run", steps, host::in_process_robots(kUrl)));
        } else {
          {
            ProcessStack stack(robot_path, scene_path, logs);
            stack_rates.push_back(stack_only_per_s(*family, d, env, stack_steps));
          }
          ProcessStack stack(robot_path, scene_path, logs);
          runs.push_back(train(name, logs / "run", steps, {}));
        }
        ratios.push_back(runs.back().steps_per_s /
                         std::min(update_rates.back(), stack_rates.back()));
      }
      auto med = [&](double Training::*field) {
        std::vector<double> v;
        for (const Training& t : runs) v.push_back(t.*field);
        return median(v);
      };
      std::printf(
          "{\"bench\": \"training_throughput\", \"family\": \"%s\", \"stack\": \"%s\", "
          "\"repeats\": %d, \"update_only_per_s\": %s, \"stack_only_per_s\": %s, "
          "\"steps_per_s\": %s, \"ratio\": %s, \"updates_per_step\": %s, \"step_ms\": "
          "{\"robot\": %s, \"update\": %s, \"other\": %s}, \"checkpoint_ms\": %s, "
          "\"eval_s_per_pass\": %s}\n",
          name.c_str(), in_process ? "in-process" : "processes", repeats,
          number(median(update_rates)).c_str(), number(median(stack_rates)).c_str(),
          number(med(&Training::steps_per_s)).c_str(), number(median(ratios)).c_str(),
          number(med(&Training::updates_per_step)).c_str(),
          number(med(&Training::robot_ms)).c_str(), number(med(&Training::update_ms)).c_str(),
          number(med(&Training::other_ms)).c_str(), number(med(&Training::checkpoint_ms)).c_str(),
          number(med(&Training::eval_s_per_pass)).c_str());
      std::fflush(stdout);
    }
  }
  fs::remove_all(work);
  return 0;
}
