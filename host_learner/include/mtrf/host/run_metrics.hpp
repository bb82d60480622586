#pragma once
// metrics.jsonl of a training run (one JSON object per line, appended, flushed per line) and the
// progress line on stderr. Line types:
//   {"type":"phase", robot, env_step, phase, task, task_id, prev_task, return, success, steps,
//    aborted, resets_used}                                   one per phase
//   {"type":"summary", env_step, elapsed_s, steps_per_s (since the last summary),
//    step_ms{robot, update, other}, updates_per_step, checkpoint_ms, eval_s (StepTimeSplit),
//    resets_used, reconnects,
//    learned, skipped, link{observations_missed, observation_duplicates, actions_not_applied,
//    resumes}, tasks,
//    success_rate{task: rate over the last `window` phases}, task_frequency{task: share of the
//    phases since the last summary}, buffer{task: transitions}, alpha{task: temperature}}
//                                                             every summary_every steps
//   {"type":"stopped", env_step, reason}                     a robot faulted or went silent
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

#include "mtrf/host/robot_env.hpp"
#include "mtrf/host/run_folder.hpp"

namespace mtrf::host {

struct PhaseRecord {
  std::string robot;
  std::int64_t env_step = 0;  // at the end of the phase
  std::int64_t phase = 0;
  int slot = 0;
  std::string prev_task;  // "" for a run's (or a resumed run's) first phase
  double ret = 0;         // sum of the slot's rewards over the phase
  bool success = false;   // the slot's success predicate on the phase's final state
  int steps = 0;
  bool aborted = false;  // ended early (reset controller)
};

// Where the wall time went since the previous summary. Per policy step [ms]: waiting for the
// robot's observation, the gradient updates, and the rest, with the SAC updates run per step
// (NaN: no step). Within the rest: the mean checkpoint [ms] (NaN: none) and the periodic
// evaluations [s].
struct StepTimeSplit {
  double robot_ms = NAN, update_ms = NAN, other_ms = NAN;
  double updates_per_step = NAN;
  double checkpoint_ms = NAN, eval_s = 0;
};

class RunMetrics {
 public:
  RunMetrics(const std::string& path, std::vector<std::string> slot_names, int window,
             std::int64_t target_steps, std::int64_t start_steps);

  void phase(const PhaseRecord& p, std::int64_t resets_used);
  // `link`: every robot's LinkCounts summed, `resumes`: HOLDs resumed (robot_env.hpp),
  // `alphas`: each slot's SAC temperature (empty: none written; else one per slot).
  void summary(const RunState& s, const std::vector<std::int64_t>& buffer_sizes,
               const LinkCounts& link = {}, std::int64_t resumes = 0,
               const StepTimeSplit& split = {}, const std::vector<double>& alphas = {});
  void stopped(std::int64_t env_step, const std::string& reason);
  // One line on stderr: steps, steps/s, current task, per-task success over the window, ETA.
  void progress(std::int64_t env_step, int current_slot) const;

  double success_rate(int slot) const;  // over the last `window` phases of the slot (NaN: none)

 private:
  void line(const std::string& json);

  std::ofstream out_;
  std::string path_;
  std::vector<std::string> names_;
  int window_;
  std::int64_t target_, start_steps_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::vector<std::deque<bool>> recent_;     // per slot, the last `window` outcomes
  std::vector<std::int64_t> since_summary_;  // per slot, phases since the last summary
  std::int64_t last_summary_step_ = 0;
  std::chrono::steady_clock::time_point last_summary_time_ = start_;
};

}  // namespace mtrf::host
