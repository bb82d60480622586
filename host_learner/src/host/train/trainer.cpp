#include "mtrf/host/trainer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "mtrf/host/evaluator.hpp"
#include "mtrf/host/fault_policy.hpp"
#include "mtrf/host/policies.hpp"
#include "mtrf/host/robot_env.hpp"
#include "mtrf/host/run_folder.hpp"
#include "mtrf/host/run_metrics.hpp"
#include "mtrf/host/schedule.hpp"
#include "mtrf/host/sim_restore.hpp"
#include "mtrf/host/state_archive.hpp"
#include "mtrf/host/task_family.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/rng.hpp"
#include "mtrf/sac/threads.hpp"

namespace mtrf::host {
namespace fs = std::filesystem;
namespace {

// One robot's place in the run: its connection, the slot it runs and the phase so far.
struct RobotRun {
  std::string id;
  std::unique_ptr<RobotEnv> env;
  int slot = 0;
  int prev_slot = -1;
  int phase_step = 0;
  double phase_return = 0;
  observation_t obs;
  bool answered = false;  // r.a was sent in answer to r.obs
  TaskState state;
  std::vector<float> f, f_next, a, a_probe;
  std::vector<int> owed_slots;  // slots that stored the last transition: their updates are owed
};

// Where a step's wall time goes (summed between summaries): waiting for the robot's next
// observation, the gradient updates (SAC and RND), and everything else (features, rewards,
// selection, acting, metrics, checkpoints, evaluations).
struct StepTimes {
  using Clock = std::chrono::steady_clock;
  double robot_s = 0, update_s = 0, total_s = 0;
  std::int64_t steps = 0, updates = 0;
  double checkpoint_s = 0, eval_s = 0;  // included in total_s
  std::int64_t checkpoints = 0;
  static double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }
};

bool learnable(const observation_t& o) {
  return o.mode == controller_status_t::MODE_RUNNING && o.object_valid != 0;
}

class Trainer {
 public:
  explicit Trainer(const TrainOptions& o);
  int run();

 private:
  void step(RobotRun& r);
  void act(RobotRun& r);
  void train_owed(RobotRun& r);
  void end_phase(RobotRun& r, bool aborted);
  void reset_to_archived_start(RobotRun& r);
  bool should_abort(RobotRun& r);
  void begin_session(RobotRun& r);
  void reconnect(RobotRun& r, const RobotError& why);
  void reset_fault(RobotRun& r, const RobotError& why);
  bool needs_person(RobotRun& r) const;
  void wait_for_person(RobotRun& r, const RobotError& why);
  std::int64_t replay_transitions();
  bool stop_requested() const { return o_.stop_requested != nullptr && o_.stop_requested->load(); }
  void checkpoint();
  void summarise();
  LinkCounts link_counts() const;
  std::int64_t resumes() const;
  void publish_stats(const RobotRun& r, double phase_seconds);

  TrainOptions o_;
  robot::Description robot_;
  msg::Layout layout_;
  std::unique_ptr<TaskFamily> family_;
  std::unique_ptr<Schedule> schedule_;
  RunFolder folder_;
  std::unique_ptr<Policies> policies_;
  RunState state_;
  std::unique_ptr<RunMetrics> metrics_;
  std::unique_ptr<StateArchive> archive_;        // evaluation's start states (state_archive.hpp)
  std::unique_ptr<PeriodicEval> periodic_eval_;  // --eval-every (evaluator.hpp)
  std::vector<std::vector<ArchivedState>> reset_starts_;  // per slot, --reset-from-archive
  std::vector<RobotRun> robots_;
  training_stats_t stats_;
  std::int64_t last_summary_step_ = -1;
  std::int64_t last_session_ = 0;
  FaultPolicy fault_policy_;
  std::int64_t fault_resets_ = 0;  // FAULTs reset in this process
  std::chrono::steady_clock::time_point phase_start_ = std::chrono::steady_clock::now();
  StepTimes times_;
  StepTimes::Clock::time_point step_end_ = StepTimes::Clock::now();
};

Trainer::Trainer(const TrainOptions& o)
    : o_(o),
      folder_(o.run_dir),
      fault_policy_(o.fault_policy.empty() ? FaultPolicy::stop_always()
                                           : FaultPolicy::load(o.fault_policy)) {
  sac::set_num_threads(o_.threads);
  family_ = make_family(o_.family, o_.config_dir);
  robot_ = robot::load_description((fs::path(o_.source_dir) / family_->robot_file()).string());
  layout_ = robot::to_message_layout(robot_);
  schedule_ = std::make_unique<Schedule>(parse_method(o_.method), *family_,
                                         o_.task.empty() ? -1 : family_->task_index(o_.task));
  if (o_.robots.empty()) o_.robots = {robot_.id};

  std::vector<std::string> names;
  for (const auto& s : schedule_->slots()) names.push_back(s.name);
  folder_.init_or_check({o_.family, o_.method, o_.seed, o_.robots, robot_.rates.task_phase_steps,
                         names, family_->constants_json()});

  sac::SacConfig sac =
      o_.sac_config.empty()
          ? sac::SacConfig::released_mtrf(family_->obs_dim(), family_->act_dim())
          : sac::load_sac_config(o_.sac_config, family_->obs_dim(), family_->act_dim());
  sac.seed = o_.seed;
  if (o_.initial_random_steps >= 0) sac.initial_random_steps = o_.initial_random_steps;
  if (o_.random_steps >= 0) sac.initial_random_steps = 0;
  if (o_.replay_capacity > 0) sac.replay_capacity = o_.replay_capacity;
  if (o_.initial_alpha >= 0) sac.initial_alpha = static_cast<float>(o_.initial_alpha);
  if (o_.alpha_lr >= 0) sac.alpha_lr = static_cast<float>(o_.alpha_lr);
  policies_ = std::make_unique<Policies>(*schedule_, folder_, sac, RndConfig{});
  if (auto latest = folder_.latest_checkpoint()) {
    policies_->load(*latest);
    state_ = RunFolder::load_state(*latest);
    std::fprintf(stderr, "train: resumed from %s at step %lld\n", latest->c_str(),
                 static_cast<long long>(state_.env_steps));
  }
  if (o_.random_steps >= 0) {
    std::fprintf(stderr, "train: warm-up: the run's first %lld steps random, none per policy",
                 static_cast<long long>(o_.random_steps));
  } else {
    std::fprintf(stderr, "train: warm-up: each policy's first %lld transitions random",
                 static_cast<long long>(sac.initial_random_steps));
  }
  std::fprintf(stderr, "; data sharing %s; initial alpha %g, alpha lr %g\n",
               o_.share_data ? "on" : "off", static_cast<double>(sac.initial_alpha),
               static_cast<double>(sac.alpha_lr));
  metrics_ = std::make_unique<RunMetrics>(folder_.metrics_path().string(), names, o_.success_window,
                                          o_.steps, state_.env_steps);
  stats_ = msg::make_training_stats(names);
  archive_ = std::make_unique<StateArchive>(folder_.dir() / "archive");
  if (!o_.reset_archive.empty()) {
    const StateArchive starts(o_.reset_archive);
    for (const std::string& name : names) {
      reset_starts_.push_back(starts.load(name));
      if (reset_starts_.back().empty())
        throw std::runtime_error("--reset-from-archive " + o_.reset_archive +
                                 ": no start state of '" + name + "' (" +
                                 starts.path(name).string() + ")");
    }
  }
  if (o_.eval_every > 0) {
    periodic_eval_ = std::make_unique<PeriodicEval>(
        *family_, *schedule_, *policies_, robot_.rates.task_phase_steps, folder_.dir(),
        o_.eval_every, o_.eval_trials, state_.env_steps);
  }
  // `host_learner eval` rebuilds the policies from the same SAC config.
  if (!o_.sac_config.empty())
    fs::copy_file(o_.sac_config, folder_.dir() / "sac_config.yaml",
                  fs::copy_options::overwrite_existing);
  for (std::size_t i = 0; i < names.size(); ++i) {
    stats_.attempts[i] = state_.attempts[names[i]];
    stats_.successes[i] = state_.successes[names[i]];
  }
}

int Trainer::run() {
  StepTimes::Clock::time_point run_start;  // this process's rate: from the first step on
  std::int64_t first_step = 0;
  RobotEnvConfig env_config;
  env_config.lcm_url = o_.lcm_url;
  env_config.timeout = o_.timeout;
  env_config.key = o_.no_auth ? msg::AuthKey::disabled() : msg::AuthKey::load(o_.key_path);
  env_config.local_robot = o_.local_robot;
  env_config.stop_requested = o_.stop_requested;
  env_config.local_spec = {(fs::path(o_.source_dir) / family_->robot_file()).string(),
                           (fs::path(o_.source_dir) / family_->scene_file()).string(), o_.seed};
  for (const std::string& id : o_.robots) {
    RobotRun r;
    r.id = id;
    env_config.robot_id = id;
    r.env = std::make_unique<RobotEnv>(layout_, env_config);
    r.f.resize(static_cast<std::size_t>(family_->obs_dim()));
    r.f_next.resize(r.f.size());
    r.a.resize(static_cast<std::size_t>(family_->act_dim()));
    r.a_probe.resize(r.a.size());
    robots_.push_back(std::move(r));
  }
  try {
    for (RobotRun& r : robots_) {
      try {
        begin_session(r);
      } catch (const RobotError& e) {
        if (e.kind() != RobotError::Kind::Fault) throw;
        reset_fault(r, e);
      }
      // A resumed run continues the task graph from the slot the robot was running.
      const auto saved = state_.robot_slot.find(r.id);
      const int from = saved != state_.robot_slot.end() ? schedule_->slot_index(saved->second) : -1;
      r.prev_slot = from;
      r.slot = schedule_->next(from, r.state);
      std::fprintf(stderr, "train: %s: %s %s from step %lld, first task %s\n", r.id.c_str(),
                   to_string(schedule_->method()), o_.family.c_str(),
                   static_cast<long long>(state_.env_steps),
                   schedule_->slots()[static_cast<std::size_t>(r.slot)].name.c_str());
    }
    step_end_ = StepTimes::Clock::now();
    run_start = step_end_;
    first_step = state_.env_steps;
    while (state_.env_steps < o_.steps && !stop_requested()) {
      for (RobotRun& r : robots_) {
        try {
          step(r);
        } catch (const RobotError& e) {
          if (e.kind() == RobotError::Kind::Fault) {
            reset_fault(r, e);
            continue;
          }
          if (!e.recoverable()) throw;
          reconnect(r, e);
          continue;
        }
        if (state_.env_steps % o_.checkpoint_every == 0) checkpoint();
        if (state_.env_steps % o_.summary_every == 0) summarise();
        if (state_.env_steps >= o_.steps) break;
      }
    }
  } catch (const RobotError& e) {
    // A hard fault or a silent robot: keep what was learned, say why (for a FAULT, with the
    // measured state that shows which joint), stop.
    checkpoint();
    std::string why = e.what();
    if (e.kind() == RobotError::Kind::Fault) {
      for (const RobotRun& r : robots_) {
        if (const auto& seen = r.env->newest_observation())
          why += "; " + r.id + ": " + describe_measured_state(robot_, *seen);
      }
    }
    metrics_->stopped(state_.env_steps, why);
    std::fprintf(stderr, "train: stopped at step %lld: %s\n",
                 static_cast<long long>(state_.env_steps), why.c_str());
    return 3;
  }
  checkpoint();
  summarise();
  if (stop_requested()) {
    // SIGTERM (systemd stop, scripts/soak's end): everything learned so far is checkpointed.
    metrics_->stopped(state_.env_steps, "stop requested (signal)");
    std::fprintf(stderr,
                 "train: stopped on request at step %lld: checkpointed; %lld transitions learned\n",
                 static_cast<long long>(state_.env_steps),
                 static_cast<long long>(state_.learned_transitions));
    return 0;
  }
  const double seconds = StepTimes::since(run_start);
  std::fprintf(
      stderr,
      "train: done: %lld steps (%lld in %.0f s here: %.1f steps/s), %lld resets used, %lld "
      "transitions learned, %lld skipped\n",
      static_cast<long long>(state_.env_steps),
      static_cast<long long>(state_.env_steps - first_step), seconds,
      seconds > 0 ? static_cast<double>(state_.env_steps - first_step) / seconds : 0.0,
      static_cast<long long>(state_.resets_used),
      static_cast<long long>(state_.learned_transitions),
      static_cast<long long>(state_.skipped_transitions));
  const LinkCounts link = link_counts();
  std::fprintf(stderr,
               "train: link: %lld observations missed, %lld duplicate observations ignored, %lld "
               "actions not applied, %lld HOLDs resumed\n",
               static_cast<long long>(link.observations_missed),
               static_cast<long long>(link.observation_duplicates),
               static_cast<long long>(link.actions_not_applied), static_cast<long long>(resumes()));
  return 0;
}

// A new session (ids increase across host restarts and reconnects: from the wall clock) and the
// robot's first observation of it.
void Trainer::begin_session(RobotRun& r) {
  const int64_t session = std::max(msg::utime_now() / 1'000'000, last_session_ + 1);
  last_session_ = session;
  stats_.session_id = session;
  r.env->start_session(session);
  r.obs = r.env->next_observation();
  r.answered = false;
  r.state = family_->state(r.obs, r.env->bodies());
  family_->features(r.state, r.f);
  std::fprintf(stderr, "train: %s session %lld; the replay buffers hold %lld transitions\n",
               r.id.c_str(), static_cast<long long>(session),
               static_cast<long long>(replay_transitions()));
}

std::int64_t Trainer::replay_transitions() {
  std::int64_t n = 0;
  for (int s = 0; s < policies_->size(); ++s) n += policies_->learner(s).replay().size();
  return n;
}

// The controller went silent (restarting, or the sim stack was restarted) or ended our session:
// keep what was learned, wait for it to be ready again, continue the same phase's task in a new
// session. A FAULT is never waited out: the fault policy decides (reset_fault).
void Trainer::reconnect(RobotRun& r, const RobotError& why) {
  std::fprintf(stderr, "train: %s at step %lld: %s; waiting up to %lld s for it to be ready\n",
               r.id.c_str(), static_cast<long long>(state_.env_steps), why.what(),
               static_cast<long long>(o_.reconnect_s.count()));
  ++state_.reconnects;
  checkpoint();
  const auto until = std::chrono::steady_clock::now() + o_.reconnect_s;
  // A stop request (SIGTERM) ends the wait: the run loop then stops with the checkpoint above.
  while (!stop_requested()) {
    try {
      begin_session(r);
      r.phase_step = 0;  // the interrupted phase starts again: its steps were not all learned
      r.phase_return = 0;
      return;
    } catch (const RobotError& e) {
      if (e.kind() == RobotError::Kind::Fault) {
        reset_fault(r, e);  // it faulted while we waited for it
        return;
      }
      if (!e.recoverable()) throw;
      if (std::chrono::steady_clock::now() > until) {
        throw RobotError(e.kind(), std::string("robot did not come back within ") +
                                       std::to_string(o_.reconnect_s.count()) + " s: " + e.what());
      }
    }
  }
}

// A FAULT (trainer.hpp, fault_policy.hpp): if the fault policy resets every latched cause and its
// budget allows, keep what was learned, wait its back-off for the cause to pass, reset_fault
// until the controller leaves FAULT, continue the same phase's task in a new session. A
// controller that faults again before the session starts is judged and reset again; one that
// stays in FAULT for reconnect_s stops the run. A cause the policy does not reset waits for a
// person (wait_for_person), or stops the run with --stop-on-fault.
void Trainer::reset_fault(RobotRun& r, const RobotError& why) {
  using Clock = std::chrono::steady_clock;
  if (needs_person(r)) {
    wait_for_person(r, why);
    return;
  }
  // Throws (the run stops) unless the policy resets the FAULT the controller reports now.
  auto judge = [&](const std::string& what) {
    const auto& st = r.env->status();
    const int64_t bits = st ? st->fault_bits : 0;
    const FaultVerdict v = fault_policy_.judge(bits, r.env->motor_fault_bits());
    if (!v.reset) throw RobotError(RobotError::Kind::Fault, what + "; " + v.why);
  };
  judge(why.what());
  const auto now = Clock::now();
  const auto backoff = fault_policy_.delay(now);
  if (!fault_policy_.spend(now)) {
    throw RobotError(RobotError::Kind::Fault,
                     std::string(why.what()) + "; the fault budget is spent (" +
                         std::to_string(fault_policy_.budget_resets()) + " resets, fault policy " +
                         fault_policy_.source() + "): a person must find why it keeps faulting");
  }
  ++fault_resets_;
  std::fprintf(stderr,
               "train: %s at step %lld: %s; resetting it in %lld ms (fault policy, reset %lld)\n",
               r.id.c_str(), static_cast<long long>(state_.env_steps), why.what(),
               static_cast<long long>(backoff.count()), static_cast<long long>(fault_resets_));
  checkpoint();
  ResetDeadline deadline(o_.reconnect_s, robot_.rates.control_hz, Clock::now());
  auto out_of_time = [&] {
    const auto t = Clock::now();
    if (const auto& st = r.env->status()) deadline.observe(st->cycles, t);
    return deadline.passed(t);
  };
  const auto reset_from = Clock::now() + backoff;
  auto next_try = reset_from;
  int attempts = 0;
  for (;;) {
    try {
      bool not_ours = false;
      r.env->wait_until(
          [&] {
            const auto t = Clock::now();
            if (stop_requested()) return true;
            if (t < reset_from) return false;
            // RECOVERING (a workspace FAULT's reset) moves by itself and ends in IDLE,
            // which begin_session waits for: no more reset_fault meanwhile.
            if (r.env->status() && r.env->status()->mode != controller_status_t::MODE_FAULT)
              return true;
            if (t >= next_try) {
              const auto& st = r.env->status();
              if (!fault_policy_.judge(st ? st->fault_bits : 0, r.env->motor_fault_bits()).reset) {
                not_ours = true;  // a cause the policy does not reset came meanwhile
                return true;
              }
              r.env->send_command(command_t::VERB_RESET_FAULT);
              if (++attempts % 20 == 0 && st) {
                std::fprintf(stderr, "train: %s: %d reset_fault so far; the controller: %s\n",
                             r.id.c_str(), attempts,
                             st->reset_blocked.empty() ? "a reset would be accepted now"
                                                       : st->reset_blocked.c_str());
              }
              next_try = t + std::chrono::milliseconds(250);
            }
            return out_of_time();
          },
          "controller out of FAULT after reset_fault");
      if (stop_requested()) return;  // the run loop stops with the checkpoint above
      if (not_ours && needs_person(r)) {
        wait_for_person(r, why);
        return;
      }
      if (not_ours) judge(why.what());
      if (r.env->status() && r.env->status()->mode == controller_status_t::MODE_FAULT) {
        const auto& seen = r.env->newest_observation();
        throw RobotError(
            RobotError::Kind::Fault,
            "still in FAULT (fault bits " + std::to_string(r.env->status()->fault_bits) +
                ") after " + std::to_string(attempts) + " reset_fault in " +
                std::to_string(o_.reconnect_s.count()) + " s of controller time (the controller: " +
                (r.env->status()->reset_blocked.empty()
                     ? std::string("a reset would be accepted now")
                     : r.env->status()->reset_blocked) +
                "); " + (seen ? describe_measured_state(robot_, *seen) : "no observation"));
      }
      r.env->clear_fault_record();
      begin_session(r);
      r.phase_step = 0;  // the interrupted phase starts again: its steps were not all learned
      r.phase_return = 0;
      std::fprintf(stderr, "train: %s reset after %d reset_fault\n", r.id.c_str(), attempts);
      return;
    } catch (const RobotError& e) {
      if (out_of_time() || e.kind() == RobotError::Kind::Setup) throw;
      if (e.kind() == RobotError::Kind::Fault && needs_person(r)) {
        wait_for_person(r, e);
        return;
      }
      if (e.kind() == RobotError::Kind::Fault) judge(e.what());
      next_try = Clock::now();  // faulted again (or silent for a moment): reset again
    }
  }
}

// A latched cause the fault policy does not reset (an e-stop, a joint past its range, a driver
// fault, ...), with a policy that waits for a person rather than stopping the run.
bool Trainer::needs_person(RobotRun& r) const {
  const auto& st = r.env->status();
  return fault_policy_.waits_for_person() && st && st->mode == controller_status_t::MODE_FAULT &&
         !fault_policy_.judge(st->fault_bits, r.env->motor_fault_bits()).reset;
}

// The FAULT is a person's: keep what was learned, say what they must do (and again every
// minute), and wait, without a time limit, for them to reset it; then continue the same phase's
// task in a new session. SIGTERM ends the wait (the run loop stops with the checkpoint).
void Trainer::wait_for_person(RobotRun& r, const RobotError& why) {
  using Clock = std::chrono::steady_clock;
  checkpoint();
  const auto& st = r.env->status();
  const std::string needs =
      st ? fault_policy_.judge(st->fault_bits, r.env->motor_fault_bits()).why : "";
  std::fprintf(stderr, "train: %s at step %lld: %s; %s: waiting for a person to reset it\n",
               r.id.c_str(), static_cast<long long>(state_.env_steps), why.what(), needs.c_str());
  const auto since = Clock::now();
  auto next_note = since + std::chrono::minutes(1);
  const auto chunk = std::min<std::chrono::milliseconds>(std::chrono::seconds(5), o_.timeout / 2);
  for (;;) {
    if (stop_requested()) return;
    const auto& s = r.env->status();
    if (s && s->mode != controller_status_t::MODE_FAULT) break;
    if (Clock::now() > next_note) {
      next_note += std::chrono::minutes(1);
      std::fprintf(
          stderr, "train: %s still in FAULT after %lld s, waiting for a person: %s\n", r.id.c_str(),
          static_cast<long long>(
              std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - since).count()),
          s ? s->attention.c_str() : "no CTRL_STATUS");
    }
    const auto until = Clock::now() + chunk;
    try {
      r.env->wait_until(
          [&] {
            const auto& now_st = r.env->status();
            return stop_requested() || Clock::now() > until ||
                   (now_st && now_st->mode != controller_status_t::MODE_FAULT);
          },
          "CTRL_STATUS while waiting for a person");
    } catch (const RobotError& e) {
      if (!e.recoverable()) throw;  // a silent controller may be restarted by that person
    }
  }
  std::fprintf(stderr, "train: %s out of FAULT (reset by a person); continuing\n", r.id.c_str());
  r.env->clear_fault_record();
  try {
    begin_session(r);
  } catch (const RobotError& e) {
    if (e.kind() != RobotError::Kind::Fault) throw;
    reset_fault(r, e);
    return;
  }
  r.phase_step = 0;  // the interrupted phase starts again: its steps were not all learned
  r.phase_return = 0;
}

// One policy step, pipelined: the robot executes the action sent at the end of the previous
// step while that step's gradient updates run. In order, fixed (lockstep runs stay
// deterministic for a seed): the next observation; its features and reward; the transition
// stored; the phase's end and the next task's selection; the action answering the observation,
// sent; then the updates the stored transition earned. So the action sent at step t comes from
// the acting snapshot refreshed after the updates of the transition ending at step t - 1, not
// of the one ending at t (those run while the action is executed).
void Trainer::step(RobotRun& r) {
  if (!r.answered) act(r);  // a session's first observation
  const auto waiting = StepTimes::Clock::now();
  const observation_t next = r.env->next_observation();
  times_.robot_s += StepTimes::since(waiting);
  const PolicySlot& slot = schedule_->slots()[static_cast<std::size_t>(r.slot)];
  TaskState next_state = family_->state(next, r.env->bodies());
  next_state.prev_action.assign(r.a.begin(), r.a.end());  // the action that led here
  family_->features(next_state, r.f_next);
  Rnd* rnd = policies_->rnd(r.slot);
  const double reward =
      rnd != nullptr ? rnd->novelty(r.f_next) : family_->reward(slot.reward_task, next_state);
  if (learnable(r.obs) && learnable(next)) {
    r.owed_slots.clear();
    policies_->store(*family_, r.slot, r.f, r.a, reward, next_state, r.f_next, o_.share_data,
                     r.owed_slots);
    ++state_.learned_transitions;
  } else {
    ++state_.skipped_transitions;
  }
  ++state_.env_steps;
  r.phase_return += reward;
  ++r.phase_step;
  r.obs = next;
  r.answered = false;
  r.state = next_state;
  r.f.swap(r.f_next);
  if (r.phase_step >= robot_.rates.task_phase_steps) {
    end_phase(r, false);
  } else if (should_abort(r)) {
    end_phase(r, true);
  }
  act(r);
  const auto updating = StepTimes::Clock::now();
  train_owed(r);
  times_.update_s += StepTimes::since(updating);
  // A step's time runs from the end of the previous one: checkpoints, summaries and reconnects
  // between steps count as "other".
  const auto end = StepTimes::Clock::now();
  times_.total_s += std::chrono::duration<double>(end - step_end_).count();
  ++times_.steps;
  step_end_ = end;
}

// The running slot's action for r.obs, sent. During the run's random steps (random_steps) a
// uniform random action, from a stream that depends only on the seed and the step (a resumed
// run draws what an uninterrupted one would).
void Trainer::act(RobotRun& r) {
  const PolicySlot& slot = schedule_->slots()[static_cast<std::size_t>(r.slot)];
  if (state_.env_steps < o_.random_steps) {
    sac::Rng rng(o_.seed * 0x9E37'79B9'7F4A'7C15ULL + static_cast<std::uint64_t>(state_.env_steps));
    for (float& x : r.a) x = rng.uniform(-1.0f, 1.0f);
  } else {
    policies_->learner(r.slot).act(r.f, r.a);
  }
  r.env->send_action(r.obs, family_->action(slot.action_task, r.obs, r.a, r.phase_step));
  r.answered = true;
}

// The updates the last stored transition earned (SAC, and RND's predictor for a novelty slot),
// slot by slot in slot order (a lockstep run stays deterministic for its seed). With data sharing
// every slot that stored the transition trains, the acting one and those that are not.
void Trainer::train_owed(RobotRun& r) {
  for (const int slot : r.owed_slots) {
    times_.updates += policies_->learner(slot).train();
    if (policies_->rnd(slot) != nullptr) policies_->train_rnd(slot);
  }
  r.owed_slots.clear();
}

// Leave No Trace's early abort: the forward policy stops when the reset policy no longer expects
// to bring the system back (min Q of the reset policy at its own mean action below abort_q).
bool Trainer::should_abort(RobotRun& r) {
  const int reset = schedule_->reset_slot();
  if (reset < 0 || r.slot != schedule_->forward_slot() || !std::isfinite(o_.abort_q)) return false;
  sac::SacLearner& rl = policies_->learner(reset);
  // An untrained critic says nothing about recovery: no abort before it has learned.
  if (state_.env_steps < o_.random_steps || rl.agent().updates() == 0) return false;
  if (rl.env_steps() < rl.agent().config().initial_random_steps) return false;
  rl.act_deterministic(r.f, r.a_probe);
  return rl.q_value(r.f, r.a_probe) < o_.abort_q;
}

void Trainer::end_phase(RobotRun& r, bool aborted) {
  const PolicySlot& slot = schedule_->slots()[static_cast<std::size_t>(r.slot)];
  const bool success = !slot.novelty && family_->success(slot.reward_task, r.state);
  ++state_.phases;
  ++state_.attempts[slot.name];
  if (success) ++state_.successes[slot.name];
  stats_.attempts[static_cast<std::size_t>(r.slot)] = state_.attempts[slot.name];
  stats_.successes[static_cast<std::size_t>(r.slot)] = state_.successes[slot.name];
  PhaseRecord p;
  p.robot = r.id;
  p.env_step = state_.env_steps;
  p.phase = state_.phases;
  p.slot = r.slot;
  p.prev_task =
      r.prev_slot >= 0 ? schedule_->slots()[static_cast<std::size_t>(r.prev_slot)].name : "";
  p.ret = r.phase_return;
  p.success = success;
  p.steps = r.phase_step;
  p.aborted = aborted;
  metrics_->phase(p, state_.resets_used);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - phase_start_).count();
  phase_start_ = std::chrono::steady_clock::now();
  publish_stats(r, seconds > 0 ? r.phase_step / seconds : 0.0);
  metrics_->progress(state_.env_steps, r.slot);

  r.prev_slot = r.slot;
  r.slot = schedule_->next(r.slot, r.state);
  state_.robot_slot[r.id] = schedule_->slots()[static_cast<std::size_t>(r.slot)].name;
  r.phase_step = 0;
  r.phase_return = 0;
  if (!reset_starts_.empty()) reset_to_archived_start(r);
  // The state the new slot starts from, reached by the task that led into it (sim only).
  if (const auto& s = r.env->sim_state())
    archive_->append(state_.robot_slot[r.id], state_.env_steps, *s);
  const auto eval_start = StepTimes::Clock::now();
  if (periodic_eval_ && periodic_eval_->maybe_run(*r.env, state_.env_steps, r.obs)) {
    times_.eval_s += StepTimes::since(eval_start);
    r.state = family_->state(r.obs, r.env->bodies());
    family_->features(r.state, r.f);
    phase_start_ = std::chrono::steady_clock::now();
  }
}

// --reset-from-archive: the new phase starts from one of its slot's archived start states, drawn
// uniformly from a stream that depends only on the seed and the phase (a resumed run draws what
// an uninterrupted one would), restored under the running controller (sim_restore.hpp) in a new
// session. A reset: counted in resets_used.
void Trainer::reset_to_archived_start(RobotRun& r) {
  const auto& starts = reset_starts_[static_cast<std::size_t>(r.slot)];
  sac::Rng rng(o_.seed * 0xD1B5'4A32'D192'ED03ULL + static_cast<std::uint64_t>(state_.phases));
  const auto pick = std::min(
      starts.size() - 1,
      static_cast<std::size_t>(rng.uniform(0.0f, 1.0f) * static_cast<float>(starts.size())));
  const std::int64_t session =
      std::max({msg::utime_now() / 1'000'000, last_session_ + 1, r.env->session_id() + 1});
  last_session_ = session;
  SimRestore restore(*r.env);
  r.obs = restore.restore_and_start(starts[pick].state, session);
  r.answered = false;
  r.state = family_->state(r.obs, r.env->bodies());
  family_->features(r.state, r.f);
  ++state_.resets_used;
}

void Trainer::publish_stats(const RobotRun& r, double steps_per_s) {
  stats_.utime = msg::utime_now();
  ++stats_.seq;
  stats_.env_step = state_.env_steps;
  stats_.current_task = r.slot;
  stats_.steps_per_s = steps_per_s;
  stats_.resets_used = state_.resets_used;
  for (int s = 0; s < policies_->size(); ++s) {
    auto& l = policies_->learner(s);
    const auto i = static_cast<std::size_t>(s);
    stats_.buffer_size[i] = l.replay().size();
    const bool trained = l.agent().updates() > 0;
    stats_.critic_loss[i] = trained ? l.last_stats().critic_loss : NAN;
    stats_.actor_loss[i] = trained ? l.last_stats().actor_loss : NAN;
    stats_.alpha[i] = l.agent().alpha();
  }
  r.env->lcm().publish(msg::channel(r.id, msg::kChannelTraining), &stats_);
}

void Trainer::summarise() {
  if (state_.env_steps == last_summary_step_) return;
  last_summary_step_ = state_.env_steps;
  std::vector<std::int64_t> sizes;
  std::vector<double> alphas;
  std::string alpha_text;
  for (int s = 0; s < policies_->size(); ++s) {
    sizes.push_back(policies_->learner(s).replay().size());
    alphas.push_back(policies_->learner(s).agent().alpha());
    char one[96];
    std::snprintf(one, sizeof one, " %s %.3g",
                  schedule_->slots()[static_cast<std::size_t>(s)].name.c_str(), alphas.back());
    alpha_text += one;
  }
  StepTimeSplit split;
  if (times_.steps > 0) {
    const double per_step_ms = 1000.0 / static_cast<double>(times_.steps);
    split.robot_ms = times_.robot_s * per_step_ms;
    split.update_ms = times_.update_s * per_step_ms;
    split.other_ms = (times_.total_s - times_.robot_s - times_.update_s) * per_step_ms;
    split.updates_per_step =
        static_cast<double>(times_.updates) / static_cast<double>(times_.steps);
  }
  if (times_.checkpoints > 0)
    split.checkpoint_ms = 1000.0 * times_.checkpoint_s / static_cast<double>(times_.checkpoints);
  split.eval_s = times_.eval_s;
  times_ = StepTimes{};
  metrics_->summary(state_, sizes, link_counts(), resumes(), split, alphas);
  std::fprintf(stderr,
               "train: step %lld: per step %.2f ms waiting for the robot, %.2f ms updating "
               "(%.2f updates), %.2f ms the rest; alpha%s\n",
               static_cast<long long>(state_.env_steps), split.robot_ms, split.update_ms,
               split.updates_per_step, split.other_ms, alpha_text.c_str());
}

LinkCounts Trainer::link_counts() const {
  LinkCounts sum;
  for (const RobotRun& r : robots_) {
    sum.observations_missed += r.env->link().observations_missed;
    sum.observation_duplicates += r.env->link().observation_duplicates;
    sum.actions_not_applied += r.env->link().actions_not_applied;
  }
  return sum;
}

std::int64_t Trainer::resumes() const {
  std::int64_t n = 0;
  for (const RobotRun& r : robots_) n += r.env->resumes();
  return n;
}

void Trainer::checkpoint() {
  const auto start = StepTimes::Clock::now();
  fs::path folder;
  try {
    folder = folder_.begin_checkpoint(state_.env_steps);
    policies_->save(folder);
    folder_.commit_checkpoint(folder, state_);
    times_.checkpoint_s += StepTimes::since(start);
    ++times_.checkpoints;
  } catch (const std::exception& e) {
    // Typically a full disk. What is committed stays: the previous checkpoint and the replay.
    std::error_code ignored;
    if (!folder.empty() && folder_.latest_checkpoint() != folder) fs::remove_all(folder, ignored);
    const auto previous = folder_.latest_checkpoint();
    throw std::runtime_error(std::string(e.what()) + "; training stopped at step " +
                             std::to_string(state_.env_steps) + ", the last good checkpoint is " +
                             (previous ? previous->filename().string() : std::string("none")));
  }
}

}  // namespace

int train(const TrainOptions& options) {
  return Trainer(options).run();
}

}  // namespace mtrf::host
