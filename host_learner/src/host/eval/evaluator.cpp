#include "mtrf/host/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mtrf/host/policies.hpp"
#include "mtrf/host/sim_restore.hpp"
#include "mtrf/msg/utime.hpp"

namespace mtrf::host {
namespace fs = std::filesystem;
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

void append_line(const fs::path& path, const std::string& json) {
  std::ofstream out(path, std::ios::app);
  out << json << '\n';
  out.flush();
  if (!out) throw std::runtime_error("cannot append to '" + path.string() + "' (disk full?)");
}

// Session ids must increase on the controller; the trainer derives them from the wall clock in
// seconds, so follow it where possible and count up from the current one otherwise.
std::int64_t next_session(const RobotEnv& env) {
  return std::max(env.session_id() + 1, msg::utime_now() / 1'000'000);
}

}  // namespace

ConfidenceInterval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  // Wilson (1927); e.g. Brown, Cai & DasGupta (2001), "Interval estimation for a binomial
  // proportion", eq. (4).
  const double n = trials;
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::vector<std::size_t> spread_indices(std::size_t size, std::size_t n) {
  std::vector<std::size_t> out;
  if (size == 0 || n == 0) return out;
  if (n >= size) {
    for (std::size_t i = 0; i < size; ++i) out.push_back(i);
    return out;
  }
  if (n == 1) return {size - 1};  // the newest
  for (std::size_t k = 0; k < n; ++k)
    out.push_back(static_cast<std::size_t>(std::llround(
        static_cast<double>(k) * static_cast<double>(size - 1) / static_cast<double>(n - 1))));
  return out;
}

Evaluator::Evaluator(const TaskFamily& family, const Schedule& schedule,
                     std::vector<sac::SacLearner*> learners, int phase_steps, fs::path run_dir)
    : family_(&family),
      schedule_(&schedule),
      learners_(std::move(learners)),
      phase_steps_(phase_steps),
      run_dir_(std::move(run_dir)),
      archive_(run_dir_ / "archive") {
  if (learners_.size() != schedule.slots().size())
    throw std::invalid_argument("Evaluator: one learner per slot needed");
  if (phase_steps_ < 1) throw std::invalid_argument("Evaluator: phase_steps must be >= 1");
}

std::vector<TaskEval> Evaluator::run(RobotEnv& env, int trials, std::int64_t env_step,
                                     const sim_command_t& return_to, observation_t* resume) {
  SimRestore restore(env);
  std::vector<TaskEval> results;
  std::vector<float> f(static_cast<std::size_t>(family_->obs_dim()));
  std::vector<float> a(static_cast<std::size_t>(family_->act_dim()));
  fs::create_directories(run_dir_ / "eval");
  const fs::path trials_path = run_dir_ / "eval" / "trials.jsonl";
  const auto& slots = schedule_->slots();
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const PolicySlot& slot = slots[s];
    if (slot.novelty || family_->is_perturbation(slot.reward_task)) continue;
    TaskEval r;
    r.task = slot.name;
    const std::int64_t restores_before = restore.restores();
    const std::vector<ArchivedState> starts = archive_.load(slot.name);
    for (std::size_t i : spread_indices(starts.size(), static_cast<std::size_t>(trials))) {
      observation_t obs = restore.restore_and_start(starts[i].state, next_session(env));
      const std::vector<double> start_q = obs.q;
      TaskState state = family_->state(obs, env.bodies());
      double ret = 0;
      for (int step = 0; step < phase_steps_; ++step) {
        family_->features(state, f);
        learners_[s]->act_deterministic(f, a);
        env.send_action(obs, family_->action(slot.action_task, obs, a, step));
        obs = env.next_observation();
        state = family_->state(obs, env.bodies());
        state.prev_action.assign(a.begin(), a.end());
        ret += family_->reward(slot.reward_task, state);
      }
      const bool success = family_->success(slot.reward_task, state);
      r.successes += success ? 1 : 0;
      ++r.trials;
      std::ostringstream o;
      o << "{\"env_step\": " << env_step << ", \"task\": \"" << slot.name
        << "\", \"trial\": " << r.trials - 1 << ", \"archive_env_step\": " << starts[i].env_step
        << ", \"success\": " << (success ? "true" : "false") << ", \"return\": " << number(ret)
        << ", \"start_q\": [";
      for (std::size_t j = 0; j < start_q.size(); ++j) o << (j ? ", " : "") << number(start_q[j]);
      o << "]}";
      append_line(trials_path, o.str());
    }
    r.rate = r.trials > 0 ? static_cast<double>(r.successes) / r.trials : NAN;
    r.ci = wilson_interval(r.successes, r.trials);
    r.restores = restore.restores() - restores_before;
    results.push_back(r);
  }
  // Back to where the pass found the simulator.
  if (resume != nullptr) {
    *resume = restore.restore_and_start(return_to, next_session(env));
  } else {
    restore.restore_and_idle(return_to);
  }
  if (!results.empty()) results.back().restores += 1;
  for (const TaskEval& r : results) {
    std::ostringstream o;
    o << "{\"type\": \"eval\", \"env_step\": " << env_step << ", \"task\": \"" << r.task
      << "\", \"successes\": " << r.successes << ", \"trials\": " << r.trials
      << ", \"rate\": " << number(r.rate) << ", \"ci_lo\": " << number(r.ci.lo)
      << ", \"ci_hi\": " << number(r.ci.hi) << ", \"restores\": " << r.restores << "}";
    append_line(run_dir_ / "metrics.jsonl", o.str());
  }
  return results;
}

std::string Evaluator::table(const std::vector<TaskEval>& results, double seconds) {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%-16s %9s %6s %-15s %8s\n", "task", "successes", "rate",
                "95% CI (Wilson)", "restores");
  out += line;
  int trials = 0;
  for (const TaskEval& r : results) {
    trials += r.trials;
    if (r.trials == 0) {
      std::snprintf(line, sizeof line, "%-16s %6d/%-2d %6s %-15s %8lld  no archived start state\n",
                    r.task.c_str(), 0, 0, "-", "[0.00, 1.00]", static_cast<long long>(r.restores));
    } else {
      char ci[32];
      std::snprintf(ci, sizeof ci, "[%.2f, %.2f]", r.ci.lo, r.ci.hi);
      std::snprintf(line, sizeof line, "%-16s %6d/%-2d %6.2f %-15s %8lld\n", r.task.c_str(),
                    r.successes, r.trials, r.rate, ci, static_cast<long long>(r.restores));
    }
    out += line;
  }
  std::snprintf(line, sizeof line, "%d trials in %.1f s (%.2f s per trial, restores included)\n",
                trials, seconds, trials > 0 ? seconds / trials : 0.0);
  out += line;
  return out;
}

namespace {

std::vector<sac::SacLearner*> learners_of(Policies& policies) {
  std::vector<sac::SacLearner*> out;
  for (int s = 0; s < policies.size(); ++s) out.push_back(&policies.learner(s));
  return out;
}

}  // namespace

PeriodicEval::PeriodicEval(const TaskFamily& family, const Schedule& schedule, Policies& policies,
                           int phase_steps, fs::path run_dir, std::int64_t every, int trials,
                           std::int64_t start_step)
    : evaluator_(family, schedule, learners_of(policies), phase_steps, std::move(run_dir)),
      every_(every),
      next_((start_step / every + 1) * every),
      trials_(trials) {
  if (every_ < 1) throw std::invalid_argument("PeriodicEval: every must be >= 1");
}

bool PeriodicEval::maybe_run(RobotEnv& env, std::int64_t env_step, observation_t& obs) {
  if (env_step < next_) return false;
  next_ = (env_step / every_ + 1) * every_;
  if (!env.sim_state()) {
    if (!warned_) {
      std::fprintf(stderr,
                   "train: --eval-every: no SIM_STATE from the robot (not sim_bridge?): periodic "
                   "evaluation skipped\n");
      warned_ = true;
    }
    return false;
  }
  const sim_command_t here = *env.sim_state();
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<TaskEval> results = evaluator_.run(env, trials_, env_step, here, &obs);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "train: evaluation at step %lld:\n%s", static_cast<long long>(env_step),
               Evaluator::table(results, seconds).c_str());
  return true;
}

}  // namespace mtrf::host
