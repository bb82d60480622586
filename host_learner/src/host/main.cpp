// host_learner: the learning host (docs/design.md §9).
//
//   host_learner train --family pincer --method mtrf --steps 3000 --run-dir runs/r1 --no-auth
//   host_learner graph --family valve --dot
//   host_learner reward --family valve --task lift --states states.csv
//   host_learner eval --run-dir runs/r1 --trials 10 --no-auth
//
// `train` runs reset-free multi-task training (trainer.hpp) on robots over LCM, or with
// --stack in-process on robots simulated in this process (sim_robot/); `graph` and
// `reward` evaluate a family's task graph and rewards on tables of states (tools.hpp); `eval`
// measures a run's success rate per task from its archived start states (evaluator.hpp).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "mtrf/host/evaluator.hpp"
#include "mtrf/host/in_process_robots.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/host/tools.hpp"
#include "mtrf/host/trainer.hpp"

#ifndef MTRF_SOURCE_DIR
#error "MTRF_SOURCE_DIR must name the source tree (host_learner/CMakeLists.txt sets it)"
#endif

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int /*signal*/) {
  g_stop.store(true);
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

const std::map<std::string, bool> kStacks = {{"lcm", false}, {"in-process", true}};
constexpr const char* kStackHelp =
    "where the robot is: lcm (a robot, or sim_bridge + rt_controller, over LCM) or in-process "
    "(the simulated robot in this process; its telemetry still goes out on LCM)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"host_learner: the learning host (reset-free multi-task RL over LCM)"};
  app.require_subcommand(1);
  const std::string config_dir = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families";

  mtrf::host::TrainOptions o;
  o.config_dir = config_dir;
  o.source_dir = MTRF_SOURCE_DIR;
  std::string robots;
  bool resume = false;
  CLI::App* t = app.add_subcommand("train", "reset-free training of a task family, sim or robot");
  t->add_option("--family", o.family, "task family: valve, pipe, lightbulb, basketball, pincer")
      ->capture_default_str();
  t->add_option("--method", o.method, "mtrf, sac, reset_controller or perturbation")
      ->capture_default_str();
  t->add_option("--run-dir", o.run_dir,
                "run folder: config, replay, checkpoints, metrics.jsonl (resumed if present)")
      ->required();
  t->add_option("--steps", o.steps, "policy steps to train in total (all robots)")
      ->capture_default_str();
  t->add_option("--seed", o.seed, "seed of the run")->capture_default_str();
  t->add_flag("--resume", resume,
              "continue the run in --run-dir (a run folder with a checkpoint is always resumed; "
              "with --resume, one without is an error)");
  t->add_option("--robots", robots, "robot ids, comma separated (default: the family robot's id)");
  t->add_option("--config-dir", o.config_dir, "family YAML folder")->capture_default_str();
  t->add_option("--lcm-url", o.lcm_url, "LCM URL");
  bool train_in_process = false;
  t->add_option("--stack", train_in_process, kStackHelp)
      ->transform(CLI::CheckedTransformer(kStacks))
      ->default_str("lcm");
  t->add_option("--auth-key", o.key_path, "HMAC key file (mode 0600)");
  t->add_flag("--no-auth", o.no_auth, "send unauthenticated messages (sim only)");
  t->add_option("--random-steps", o.random_steps,
                "run-level warm-up: uniform random actions for the run's first N steps, whatever "
                "task runs; then every policy acts from its network the first time it is chosen "
                "and trains once its pool holds a batch. -1: the per-policy warm-up instead (each "
                "policy's own first --initial-random-steps transitions random and untrained)")
      ->capture_default_str();
  t->add_option("--initial-random-steps", o.initial_random_steps,
                "per-policy warm-up, with --random-steps -1 only: random transitions per policy "
                "before it acts and trains (-1: the SAC config's)");
  t->add_option("--task", o.task,
                "--method sac only: the one task trained (default the family's forward task)");
  t->add_option("--reset-from-archive", o.reset_archive,
                "an experiment with resets, not reset-free: every phase starts from a start state "
                "of its task drawn from this state archive (a run's archive/ folder), restored in "
                "the simulator and counted in resets_used");
  t->add_flag("--share-data", o.share_data,
              "every transition also trains every other task-reward policy, relabelled with its "
              "own reward (and its action through the tasks' boxes); off: each policy learns "
              "only from its own phases, as in the paper");
  t->add_option("--initial-alpha", o.initial_alpha,
                "initial SAC temperature of every policy (default: the SAC config's)");
  t->add_option("--alpha-lr", o.alpha_lr,
                "Adam learning rate of the temperature (default: the SAC config's)");
  t->add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints")
      ->capture_default_str();
  t->add_option("--summary-every", o.summary_every, "steps between summary lines")
      ->capture_default_str();
  t->add_option("--replay-capacity", o.replay_capacity, "transitions per policy (0: SAC config's)")
      ->capture_default_str();
  t->add_option("--sac-config", o.sac_config,
                "SAC hyperparameters YAML (default: the released MTRF values)");
  t->add_option("--threads", o.threads, "threads of the SAC matrix products")
      ->capture_default_str();
  std::int64_t reconnect_s = o.reconnect_s.count();
  t->add_option("--reconnect-s", reconnect_s,
                "how long to wait for a silent or restarted controller before stopping")
      ->capture_default_str();
  o.fault_policy = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/fault_policy.yaml";
  t->add_option("--fault-policy", o.fault_policy,
                "which FAULTs the host resets by itself, how often (docs/safety.md)")
      ->capture_default_str();
  bool stop_on_fault = false;
  t->add_flag("--stop-on-fault", stop_on_fault, "stop the run on every FAULT (no fault policy)");
  t->add_option("--abort-q", o.abort_q,
                "reset_controller: abort a forward phase when the reset policy's Q is below this");
  t->add_option("--eval-every", o.eval_every,
                "evaluate at the first phase boundary after every N steps (0: never; sim only)")
      ->capture_default_str();
  t->add_option("--eval-trials", o.eval_trials, "rollouts per task in each periodic evaluation")
      ->capture_default_str();

  mtrf::host::EvalCommandOptions eo;
  eo.config_dir = config_dir;
  eo.source_dir = MTRF_SOURCE_DIR;
  CLI::App* ev = app.add_subcommand(
      "eval", "success rate per task from archived start states, on the run's running sim stack");
  ev->add_option("--run-dir", eo.run_dir, "run folder of a training run (its newest checkpoint)")
      ->required();
  ev->add_option("--trials", eo.trials, "rollouts per task (at most; from its archived states)")
      ->capture_default_str();
  ev->add_option("--config-dir", eo.config_dir, "family YAML folder")->capture_default_str();
  ev->add_option(
      "--sac-config", eo.sac_config,
      "SAC config of the run (default: RUN_DIR/sac_config.yaml, else the released values)");
  ev->add_option("--lcm-url", eo.lcm_url, "LCM URL");
  bool eval_in_process = false;
  ev->add_option("--stack", eval_in_process, kStackHelp)
      ->transform(CLI::CheckedTransformer(kStacks))
      ->default_str("lcm");
  ev->add_option("--auth-key", eo.key_path, "HMAC key file (mode 0600)");
  ev->add_flag("--no-auth", eo.no_auth, "send unauthenticated messages (sim only)");
  mtrf::host::add_graph_command(app, config_dir);
  mtrf::host::add_reward_command(app, config_dir);
  mtrf::host::add_operator_command(app);
  CLI11_PARSE(app, argc, argv);

  if (ev->parsed()) {
    if (eo.no_auth == !eo.key_path.empty()) {
      std::fprintf(stderr, "host_learner eval: choose --auth-key FILE or, for sim, --no-auth\n");
      return 2;
    }
    if (eval_in_process) eo.local_robot = mtrf::host::in_process_robots(eo.lcm_url);
    try {
      return mtrf::host::evaluate_run(eo);
    } catch (const std::exception& ex) {
      std::fprintf(stderr, "host_learner eval: %s\n", ex.what());
      return 1;
    }
  }
  if (!t->parsed()) return 0;  // the tools ran in their callbacks
  if (o.no_auth == !o.key_path.empty()) {
    std::fprintf(stderr, "host_learner: choose --auth-key FILE or, for sim, --no-auth\n");
    return 2;
  }
  if (o.random_steps >= 0 && o.initial_random_steps > 0) {
    std::fprintf(stderr,
                 "host_learner: --initial-random-steps is the per-policy warm-up: it needs "
                 "--random-steps -1 (the run-level warm-up is --random-steps %lld)\n",
                 static_cast<long long>(o.random_steps));
    return 2;
  }
  o.robots = split_commas(robots);
  if (train_in_process) o.local_robot = mtrf::host::in_process_robots(o.lcm_url);
  o.reconnect_s = std::chrono::seconds(reconnect_s);
  if (stop_on_fault) o.fault_policy.clear();
  try {
    if (resume &&
        !std::filesystem::exists(std::filesystem::path(o.run_dir) / "checkpoints" / "LATEST")) {
      std::fprintf(stderr, "host_learner: --resume: '%s' has no checkpoint to resume\n",
                   o.run_dir.c_str());
      return 2;
    }
    // SIGTERM/SIGINT end training after the current step with a checkpoint (exit 0).
    o.stop_requested = &g_stop;
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);
    return mtrf::host::train(o);
  } catch (const mtrf::host::FamilyError& e) {
    // A family file that does not validate: a usage error (2), which supervisors do not retry.
    std::fprintf(stderr, "host_learner: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "host_learner: %s\n", e.what());
    return 1;
  }
}
