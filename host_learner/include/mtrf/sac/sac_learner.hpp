#pragma once
// One task's SAC learner: agent + replay buffer + acting snapshot + the training schedule of the
// released MTRF code (softlearning's RLAlgorithm loop):
// - the first initial_random_steps environment steps act uniformly at random in [-1, 1]^A;
// - after that, once the buffer holds at least batch_size transitions, every environment step
//   earns utd_ratio gradient updates (fractional ratios accumulate: 0.5 -> one update every two
//   steps), each on a fresh uniform minibatch;
// - the acting snapshot is refreshed from the actor after the updates of each step.
#include <cstdint>
#include <span>
#include <string>

#include "mtrf/sac/policy_snapshot.hpp"
#include "mtrf/sac/replay_buffer.hpp"
#include "mtrf/sac/sac_agent.hpp"

namespace mtrf::sac {

class SacLearner {
 public:
  // `replay` must have the config's obs_dim and act_dim (std::invalid_argument otherwise).
  SacLearner(const SacConfig& config, ReplayBuffer replay);

  // Exploration action for `obs` (random during the initial steps, then a policy sample).
  void act(std::span<const float> obs, std::span<float> action);
  // Evaluation action tanh(mu(obs)).
  void act_deterministic(std::span<const float> obs, std::span<float> action);
  // min(Q1, Q2)(obs, action) of the online critics (the reset controller's abort test).
  // Not real-time: allocates its one-column input.
  float q_value(std::span<const float> obs, std::span<const float> action);

  // Stores the transition and counts one environment step; the gradient updates it earns are
  // owed until train(). Split so a trainer can act (and let the robot move) in between.
  void store(std::span<const float> obs, std::span<const float> action, float reward,
             std::span<const float> next_obs, bool done);
  // Runs the updates owed (each on a fresh minibatch) and refreshes the acting snapshot after
  // them. Returns the number of gradient updates run.
  int train();
  // store() then train(). Returns the number of gradient updates run.
  int observe(std::span<const float> obs, std::span<const float> action, float reward,
              std::span<const float> next_obs, bool done);

  // Agent, schedule counters and RNG states to `path` (atomic replace); syncs the replay file.
  void save(const std::string& path);
  // Restores what save() wrote; the replay buffer is the one given at construction.
  void load(const std::string& path);

  SacAgent& agent() { return agent_; }
  ReplayBuffer& replay() { return replay_; }
  PolicySnapshot& snapshot() { return snapshot_; }
  std::int64_t env_steps() const { return env_steps_; }
  const UpdateStats& last_stats() const { return last_stats_; }

 private:
  SacAgent agent_;
  ReplayBuffer replay_;
  PolicySnapshot snapshot_;
  Rng explore_rng_;
  TransitionBatch batch_;
  std::int64_t env_steps_ = 0;
  double update_debt_ = 0.0;
  UpdateStats last_stats_;
};

}  // namespace mtrf::sac
