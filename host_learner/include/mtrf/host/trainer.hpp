#pragma once
// `host_learner train`: reset-free training of a task family on one or more robots over LCM,
// by one of the four methods (schedule.hpp). Per policy step and robot: read the next
// observation, compute the slot's reward (task reward or RND novelty), store the transition in
// that slot's replay buffer — unless the step is not learnable (controller not RUNNING before
// and after, or the object pose stale: docs/design.md §6) — end the phase every T steps (metrics, a
// training_stats_t, the schedule picks the next slot from the state reached), act with the
// running slot's policy and send the action; then, while the robot executes it, run the
// gradient updates the stored transition earned (pipelined: the action comes from the policy
// as it was before those updates). No simulator reset is ever used. With share_data the
// transition is stored for every task-reward slot (relabelled) and each of them trains.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mtrf/host/robot_env.hpp"

namespace mtrf::host {

struct TrainOptions {
  std::string family = "pincer";
  std::string method = "mtrf";
  std::string task;  // --method sac: the task it trains ("": the family's forward task)
  std::string run_dir;
  std::string config_dir;           // family YAML folder
  std::string source_dir;           // resolves the family's robot_file
  std::string sac_config;           // SAC hyperparameters YAML ("": the released MTRF values)
  std::vector<std::string> robots;  // robot ids (""/empty: the family robot's own id)
  std::string lcm_url, key_path;
  bool no_auth = false;
  // Set: each robot is simulated in this process (robot_env.hpp); empty: robots over LCM.
  LocalRobotFactory local_robot;
  std::int64_t steps = 3000;  // policy steps of all robots together
  std::uint64_t seed = 1;
  // The run-level warm-up (the default): the run's first random_steps policy steps act
  // uniformly at random, whichever task runs, and no policy waits for a warm-up of its own (the
  // SAC config's initial_random_steps is then 0): after them every policy acts from its network
  // the first time it is chosen and trains as soon as its pool holds a batch. -1: a warm-up per
  // policy instead (softlearning's single-task order, per policy): each policy's own first
  // initial_random_steps stored transitions random and untrained (a policy first chosen late
  // waits for them then).
  std::int64_t random_steps = 1000;
  std::int64_t initial_random_steps = -1;  // per policy, with random_steps -1; -1: the SAC config's
  // Data sharing (beyond the paper; off: each policy learns only from its own phases, as in the
  // paper). On: every stored transition also goes to every other policy that learns from a
  // family task reward (not RND novelty), relabelled with that policy's own reward of the state
  // reached and its action re-expressed through the tasks' boxes (TaskFamily::relabel_action:
  // not shared where that task could not have commanded it); every policy that stored it
  // trains its owed updates that step, so the ones not acting keep learning.
  bool share_data = false;
  // An experiment with resets, not reset-free training: every phase starts from a start state of
  // its task drawn uniformly from the state archive in this folder (a run's `archive/`), put in
  // place through evaluation's restore path (sim only) and counted in resets_used. "": none.
  std::string reset_archive;
  // The SAC config's initial temperature and the temperature's Adam learning rate, overridden
  // when >= 0 (and then validated: > 0); negative: the config's.
  double initial_alpha = -1;
  double alpha_lr = -1;
  std::int64_t checkpoint_every = 1000;
  std::int64_t summary_every = 500;
  std::int64_t replay_capacity = 200'000;  // per policy; fixed for a run folder
  int success_window = 20;                 // phases per task in the success rate of the progress
  // reset_controller: abort a forward phase when min Q of the reset policy falls below this.
  double abort_q = -std::numeric_limits<double>::infinity();
  std::chrono::milliseconds timeout{10'000};
  // How long a silent controller (restarted, or its session ended) is waited for before the run
  // stops; a FAULT stops it at once.
  std::chrono::seconds reconnect_s{120};
  // The fault policy (fault_policy.hpp): a FAULT whose every latched cause the policy resets,
  // within its budget, is reset: the host checkpoints, waits the policy's back-off for the cause
  // to pass, sends reset_fault every 250 ms while the controller refuses it (docs/safety.md
  // "Leaving FAULT"), for up to reconnect_s, then continues the same task in a new session. Any
  // other FAULT stops the run with a checkpoint, naming the code and what a person must do.
  // Empty: every FAULT stops the run.
  std::string fault_policy;
  // Threads of the SAC matrix products. 1 by default: in sim the simulator and the controller
  // share the machine, and a descheduled OpenMP worker stalls every product (docs/sac.md).
  int threads = 1;
  // Evaluation during training (evaluator.hpp): a pass at the first phase boundary after every
  // eval_every steps (0: never), up to eval_trials rollouts per task.
  std::int64_t eval_every = 0;
  int eval_trials = 5;
  // Set from outside (host_learner's SIGTERM/SIGINT handler): training stops after the current
  // policy step with a checkpoint, a summary and a `stopped` line, and train() returns 0.
  const std::atomic<bool>* stop_requested = nullptr;
};

// Trains until `steps` policy steps; resumes from the run folder's newest checkpoint. Returns
// 0 when done (or stopped on request, TrainOptions::stop_requested); throws on set-up errors;
// a robot that faults (unless reset_faults) or goes silent stops training after a checkpoint,
// with the reason on stderr and in metrics.jsonl (exit status 3).
int train(const TrainOptions& options);

}  // namespace mtrf::host
