#pragma once
// Evaluation as in the MTRF paper (docs/training.md "Evaluation"): each task's policy is rolled
// out, deterministically (tanh of the mean), from the start states that the tasks leading into
// it reached during training (state_archive.hpp), for T = rates.task_phase_steps policy steps;
// a trial succeeds when the family's success predicate holds on the final state. Per task: the
// success rate with its Wilson score 95 % interval. Nothing is learned from evaluation rollouts.
//
// Trials are spread evenly over the task's archive (the newest `keep` records): consecutive
// phases of a task often start from nearly the same state (a failed grasp is retried from where
// it failed), so the newest N records would be N correlated samples of one situation.
//
// Results are appended to RUN_DIR/metrics.jsonl, one line per evaluated task:
//   {"type": "eval", "env_step": N, "task": "grasp", "successes": 4, "trials": 10, "rate": 0.4,
//    "ci_lo": 0.168, "ci_hi": 0.687, "restores": 11}
// (rate null when trials = 0: no archived start state yet). `restores` counts the simulator
// set_state commands of that task's trials; the pass's last line also counts the restore of the
// state the pass started from, so a pass's restores sum to what sim_bridge counted for it.
// Per trial, RUN_DIR/eval/trials.jsonl gets {"env_step", "task", "trial", "archive_env_step",
// "success", "return", "start_q": [the first observation's joint positions]}.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mtrf/host/robot_env.hpp"
#include "mtrf/host/schedule.hpp"
#include "mtrf/host/state_archive.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/sac/sac_learner.hpp"

namespace mtrf::host {

class Policies;

struct ConfidenceInterval {
  double lo = 0, hi = 1;
};
// Wilson score interval of `successes` out of `trials` (z = 1.96: 95 %); [0, 1] for no trials.
ConfidenceInterval wilson_interval(int successes, int trials, double z = 1.959963984540054);

// Indices of `n` records spread evenly over `size` (oldest to newest; all when n >= size).
std::vector<std::size_t> spread_indices(std::size_t size, std::size_t n);

struct TaskEval {
  std::string task;
  int successes = 0, trials = 0;
  double rate = 0;  // NaN when trials = 0
  ConfidenceInterval ci;
  std::int64_t restores = 0;
};

class Evaluator {
 public:
  // `learners[slot]` acts for each slot of `schedule` (only act_deterministic is called).
  // Perturbation slots (novelty, or the family's perturbation task) are not evaluated.
  Evaluator(const TaskFamily& family, const Schedule& schedule,
            std::vector<sac::SacLearner*> learners, int phase_steps, std::filesystem::path run_dir);

  // One pass on `env` at training step `env_step`: up to `trials` rollouts per task, then the
  // simulator is put back into `return_to`. With `resume` the robot is left RUNNING in a new
  // session and *resume gets its first observation; without, IDLE holding `return_to`.
  // Throws RobotError when the robot faults or goes silent.
  std::vector<TaskEval> run(RobotEnv& env, int trials, std::int64_t env_step,
                            const sim_command_t& return_to, observation_t* resume);

  // The results as a fixed-width table (one line per task, then the pass's wall time).
  static std::string table(const std::vector<TaskEval>& results, double seconds);

 private:
  const TaskFamily* family_;
  const Schedule* schedule_;
  std::vector<sac::SacLearner*> learners_;
  int phase_steps_;
  std::filesystem::path run_dir_;
  StateArchive archive_;
};

// `train --eval-every STEPS --eval-trials K`: at the first phase boundary after every STEPS
// training steps, remember the simulator state, evaluate, restore it and let training go on (in
// a new session). Training's resets_used is untouched; the eval lines carry their own restores.
// Without SIM_STATE (a real robot) it warns once and skips.
class PeriodicEval {
 public:
  PeriodicEval(const TaskFamily& family, const Schedule& schedule, Policies& policies,
               int phase_steps, std::filesystem::path run_dir, std::int64_t every, int trials,
               std::int64_t start_step);
  // Called at a phase boundary with the observation the next phase starts from; when a pass
  // ran, `obs` is replaced by the first observation of training's new session and true returned.
  bool maybe_run(RobotEnv& env, std::int64_t env_step, observation_t& obs);

 private:
  Evaluator evaluator_;
  std::int64_t every_, next_;
  int trials_;
  bool warned_ = false;
};

// `host_learner eval --run-dir DIR ...`: evaluates a run folder's newest checkpoint on the
// running sim stack of the run's (first) robot and puts the simulator back where it found it.
struct EvalCommandOptions {
  std::string run_dir;
  std::string config_dir;  // family YAML folder
  std::string source_dir;  // resolves the family's robot_file
  std::string sac_config;  // "": RUN_DIR/sac_config.yaml if present, else the released values
  std::string lcm_url, key_path;
  bool no_auth = false;
  LocalRobotFactory local_robot;  // set: the robot is simulated in this process
  int trials = 10;
  std::chrono::milliseconds timeout{10'000};
};
// 0 done; 3 the robot faulted or went silent (reason on stderr). Throws on set-up errors.
int evaluate_run(const EvalCommandOptions& options);

}  // namespace mtrf::host
