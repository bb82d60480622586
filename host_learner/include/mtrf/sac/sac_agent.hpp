#pragma once
// Soft actor-critic learner state and its gradient update (Haarnoja et al. 2018, "Soft
// Actor-Critic Algorithms and Applications", algorithm 1), as in softlearning's SAC used by the
// released MTRF code:
//   critic  J_Q  = sum_i 1/2 mean_b (Q_i(s, a) - y)^2,
//           y    = reward_scale r + gamma (1 - done) (min_i Qtarget_i(s', a') - alpha log
//           pi(a'|s')), a' ~ pi(.|s')  (no gradient through y)
//   actor   J_pi = mean_b (alpha log pi(a~|s) - min_i Q_i(s, a~)),  a~ ~ pi(.|s) reparameterised
//   alpha   J_a  = -mean_b log_alpha (log pi(a~|s) + target_entropy)  (log pi held fixed)
//   targets Qtarget_i <- (1 - tau) Qtarget_i + tau Q_i every target_update_interval updates.
// One update runs them in that order on one minibatch, each with its own Adam.
//
// Not thread-safe. The acting path uses a PolicySnapshot (policy_snapshot.hpp), never the agent.
#include <cstdint>

#include "mtrf/sac/adam.hpp"
#include "mtrf/sac/mlp.hpp"
#include "mtrf/sac/rng.hpp"
#include "mtrf/sac/sac_config.hpp"
#include "mtrf/sac/squashed_gaussian.hpp"
#include "mtrf/sac/transition_batch.hpp"

namespace mtrf::sac {

struct UpdateStats {
  float critic_loss = 0.0f;
  float actor_loss = 0.0f;
  float alpha_loss = 0.0f;
  float alpha = 0.0f;          // after the update
  float mean_log_prob = 0.0f;  // of the fresh actions in the actor loss
  float mean_q = 0.0f;         // mean of Q1(s, a) over the batch
};

class SacAgent {
 public:
  // Validates the config (std::invalid_argument) and initialises every network from config.seed.
  // The first agent of a process also calls retain_freed_heap_memory() (heap_tuning.hpp).
  explicit SacAgent(const SacConfig& config);
  SacAgent(const SacAgent&) = delete;
  SacAgent& operator=(const SacAgent&) = delete;

  // One gradient update (critics, actor, temperature, targets) on a batch of config().batch_size
  // columns or any other positive size. Draws its reparameterisation noise from rng().
  UpdateStats update(const TransitionBatch& batch);

  // The three losses, exposed so tests can check their gradients against finite differences.
  // Each computes the loss with the given standard-normal noise (act_dim x batch), overwrites the
  // gradients of the networks it trains and changes no parameter.
  // critic_loss(): fills q1().grads() and q2().grads().
  float critic_loss(const TransitionBatch& batch, const Matrix& next_noise);
  // actor_loss(): fills actor().grads(); keeps log pi of the sampled actions in last_log_prob().
  float actor_loss(const Matrix& obs, const Matrix& noise);
  // alpha_loss(): returns J_a for `log_prob` and writes dJ_a/dlog_alpha.
  float alpha_loss(const RowVector& log_prob, float* d_log_alpha) const;
  const RowVector& last_log_prob() const { return log_prob_; }

  void update_targets();

  const SacConfig& config() const { return config_; }
  Mlp& actor() { return actor_; }
  Mlp& q1() { return q1_; }
  Mlp& q2() { return q2_; }
  Mlp& q1_target() { return q1_target_; }
  Mlp& q2_target() { return q2_target_; }
  const Mlp& actor() const { return actor_; }
  const Mlp& q1() const { return q1_; }
  const Mlp& q2() const { return q2_; }
  const Mlp& q1_target() const { return q1_target_; }
  const Mlp& q2_target() const { return q2_target_; }
  const Adam& actor_optimizer() const { return actor_opt_; }
  const Adam& q1_optimizer() const { return q1_opt_; }
  const Adam& q2_optimizer() const { return q2_opt_; }
  const Adam& alpha_optimizer() const { return alpha_opt_; }
  const Vector& log_alpha() const { return log_alpha_; }
  const Rng& rng() const { return rng_; }
  Adam& actor_optimizer() { return actor_opt_; }
  Adam& q1_optimizer() { return q1_opt_; }
  Adam& q2_optimizer() { return q2_opt_; }
  Adam& alpha_optimizer() { return alpha_opt_; }
  Vector& log_alpha() { return log_alpha_; }  // 1 element, the temperature's log
  float alpha() const;
  Rng& rng() { return rng_; }
  std::int64_t& updates() { return updates_; }
  std::int64_t updates() const { return updates_; }

 private:
  void fill_critic_input(const Matrix& obs, const Matrix& action);
  void sample_noise(Matrix& noise);

  SacConfig config_;
  Rng rng_;
  Mlp actor_, q1_, q2_, q1_target_, q2_target_;
  Adam actor_opt_, q1_opt_, q2_opt_, alpha_opt_;
  Vector log_alpha_;
  Vector d_log_alpha_;
  std::int64_t updates_ = 0;
  SquashedGaussian head_;

  // Workspaces, reused across updates so steady-state updates do not reallocate.
  Matrix noise_, next_noise_, next_action_, action_, critic_in_, d_q1_, d_q2_, d_a1_, d_a2_,
      d_head_;
  RowVector next_log_prob_, log_prob_, target_, d_log_prob_;
};

}  // namespace mtrf::sac
