// host_learner: the learning host (DESIGN.md §9).
//
//   host_learner train --robot config/robots/dhand_sawyer.yaml --run-dir runs/r1 --steps 5000
//
// `train` runs reset-free SAC on the robot over LCM: one task (recenter, recenter_task.hpp) with
// its durable replay buffer and checkpoints in the run folder, one TRAINING message per phase of
// T policy steps, metrics as JSON lines. No reset is ever used: the count is published and must
// stay 0. The multi-task MTRF loop with its task graph (issue 7) builds on this.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mtrf/host/recenter_task.hpp"
#include "mtrf/host/robot_env.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/sac_config.hpp"
#include "mtrf/sac/sac_learner.hpp"

namespace {

namespace fs = std::filesystem;
using mtrf::host::RecenterTask;

struct TrainOptions {
  std::string robot_path, run_dir, lcm_url, key_path, sac_config;
  bool no_auth = false;
  int64_t steps = 5000;
  int64_t session = 0;
  uint64_t seed = 1;
  int64_t initial_random_steps = 1000;
  int64_t checkpoint_every = 1000;
  int64_t replay_capacity =
      200'000;  // transitions; fixed for a run folder (the file is sized once)
};

int train(const TrainOptions& o) {
  const mtrf::robot::Description d = mtrf::robot::load_description(o.robot_path);
  const mtrf::msg::Layout layout = mtrf::robot::to_message_layout(d);
  fs::create_directories(o.run_dir);
  const std::string checkpoint = (fs::path(o.run_dir) / "recenter.agent").string();
  const std::string replay_path = (fs::path(o.run_dir) / "recenter.replay").string();

  mtrf::sac::SacConfig config =
      o.sac_config.empty()
          ? mtrf::sac::SacConfig::released_mtrf(RecenterTask::kObsDim, RecenterTask::kActDim)
          : mtrf::sac::load_sac_config(o.sac_config, RecenterTask::kObsDim, RecenterTask::kActDim);
  config.seed = o.seed;
  config.initial_random_steps = o.initial_random_steps;
  if (o.replay_capacity > 0) config.replay_capacity = o.replay_capacity;
  config.validate();
  mtrf::sac::SacLearner learner(
      config, mtrf::sac::ReplayBuffer::open_file(replay_path, config.obs_dim, config.act_dim,
                                                 config.replay_capacity));
  const bool resumed = fs::exists(checkpoint);
  if (resumed) learner.load(checkpoint);

  mtrf::host::RobotEnvConfig env_config;
  env_config.robot_id = d.id;
  env_config.lcm_url = o.lcm_url;
  env_config.key =
      o.no_auth ? mtrf::msg::AuthKey::disabled() : mtrf::msg::AuthKey::load(o.key_path);
  mtrf::host::RobotEnv env(layout, env_config);
  RecenterTask task(layout, {});
  // Session ids must increase across restarts of the host: derive one from the wall clock.
  const int64_t session = o.session > 0 ? o.session : mtrf::msg::utime_now() / 1'000'000;
  env.start_session(session);
  std::fprintf(stderr, "host_learner: session %lld on %s, %s at step %lld, target %lld steps\n",
               static_cast<long long>(session), d.id.c_str(), resumed ? "resumed" : "started",
               static_cast<long long>(learner.env_steps()), static_cast<long long>(o.steps));

  std::ofstream metrics(fs::path(o.run_dir) / "metrics.jsonl", std::ios::app);
  mtrf::training_stats_t stats = mtrf::msg::make_training_stats({"recenter"});
  stats.session_id = session;
  const int phase = d.rates.task_phase_steps;
  std::vector<float> f(RecenterTask::kObsDim), f_next(RecenterTask::kObsDim),
      a(RecenterTask::kActDim);
  mtrf::observation_t obs = env.next_observation();
  task.features(obs, f);
  double phase_reward = 0, critic = 0, actor = 0;
  int updates_in_phase = 0;
  int64_t skipped_invalid = 0;
  bool phase_success = false;
  auto phase_start = std::chrono::steady_clock::now();
  while (learner.env_steps() < o.steps) {
    learner.act(f, a);
    env.send_action(obs, task.action(obs, a));
    const mtrf::observation_t next = env.next_observation();
    task.features(next, f_next);
    const double r = task.reward(next);
    // An invalid object pose (stale mocap) must not be learned from (DESIGN.md §6).
    if (obs.object_valid != 0 && next.object_valid != 0) {
      if (learner.observe(f, a, static_cast<float>(r), f_next, false) > 0) {
        critic += learner.last_stats().critic_loss;
        actor += learner.last_stats().actor_loss;
        ++updates_in_phase;
      }
    } else {
      ++skipped_invalid;
    }
    phase_reward += r;
    phase_success = phase_success || task.success(next);
    obs = next;
    f.swap(f_next);

    if (learner.env_steps() % phase == 0) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - phase_start).count();
      phase_start = std::chrono::steady_clock::now();
      stats.utime = mtrf::msg::utime_now();
      ++stats.seq;
      stats.env_step = learner.env_steps();
      stats.steps_per_s = seconds > 0 ? phase / seconds : 0.0;
      stats.attempts[0] += 1;
      stats.successes[0] += phase_success ? 1 : 0;
      stats.buffer_size[0] = learner.replay().size();
      stats.critic_loss[0] =
          updates_in_phase > 0 ? static_cast<float>(critic / updates_in_phase) : NAN;
      stats.actor_loss[0] =
          updates_in_phase > 0 ? static_cast<float>(actor / updates_in_phase) : NAN;
      stats.alpha[0] = learner.last_stats().alpha;
      env.lcm().publish(mtrf::msg::channel(d.id, mtrf::msg::kChannelTraining), &stats);
      metrics << "{\"env_step\": " << stats.env_step
              << ", \"task\": \"recenter\", \"mean_reward\": " << phase_reward / phase
              << ", \"success\": " << (phase_success ? "true" : "false")
              << ", \"buffer\": " << stats.buffer_size[0]
              << ", \"steps_per_s\": " << stats.steps_per_s << ", \"alpha\": " << stats.alpha[0]
              << ", \"resets_used\": 0, \"skipped_invalid\": " << skipped_invalid
              << ", \"resumes\": " << env.resumes() << "}\n";
      metrics.flush();
      std::fprintf(
          stderr,
          "host_learner: step %lld/%lld  reward %.3f  success %d/%lld  %.1f steps/s  buffer %lld\n",
          static_cast<long long>(stats.env_step), static_cast<long long>(o.steps),
          phase_reward / phase, static_cast<int>(stats.successes[0]),
          static_cast<long long>(stats.attempts[0]), stats.steps_per_s,
          static_cast<long long>(stats.buffer_size[0]));
      phase_reward = critic = actor = 0;
      updates_in_phase = 0;
      phase_success = false;
    }
    if (learner.env_steps() % o.checkpoint_every == 0) learner.save(checkpoint);
  }
  learner.save(checkpoint);
  std::fprintf(stderr, "host_learner: done: %lld steps, 0 resets, checkpoint %s\n",
               static_cast<long long>(learner.env_steps()), checkpoint.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"host_learner: the learning host (reset-free RL over LCM)"};
  app.require_subcommand(1);
  TrainOptions o;
  CLI::App* t = app.add_subcommand("train", "reset-free SAC on the recenter task, sim or robot");
  t->add_option("--robot", o.robot_path, "robot description YAML")
      ->required()
      ->check(CLI::ExistingFile);
  t->add_option("--run-dir", o.run_dir,
                "run folder: replay, checkpoint, metrics.jsonl (resumed if present)")
      ->required();
  t->add_option("--steps", o.steps, "environment (policy) steps to train in total");
  t->add_option("--lcm-url", o.lcm_url, "LCM URL");
  t->add_option("--auth-key", o.key_path, "HMAC key file (mode 0600)");
  t->add_flag("--no-auth", o.no_auth, "send unauthenticated messages (sim only)");
  t->add_option("--session", o.session, "session id (default: from the wall clock, increasing)");
  t->add_option("--seed", o.seed, "seed of the learner");
  t->add_option("--initial-random-steps", o.initial_random_steps,
                "uniform random actions before the policy acts");
  t->add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints");
  t->add_option("--replay-capacity", o.replay_capacity,
                "replay buffer capacity (0: the SAC config's)");
  t->add_option("--sac-config", o.sac_config,
                "SAC hyperparameters YAML (default: the released MTRF values)");
  CLI11_PARSE(app, argc, argv);
  if (o.no_auth == !o.key_path.empty()) {
    std::fprintf(stderr, "host_learner: choose --auth-key FILE or, for sim, --no-auth\n");
    return 2;
  }
  try {
    return train(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "host_learner: %s\n", e.what());
    return 1;
  }
}
