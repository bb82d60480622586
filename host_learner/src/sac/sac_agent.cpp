#include "mtrf/sac/sac_agent.hpp"

#include <cmath>

#include "mtrf/sac/heap_tuning.hpp"

namespace mtrf::sac {
namespace {

SacConfig validated(const SacConfig& config) {
  config.validate();
  retain_freed_heap_memory();  // see heap_tuning.hpp: 3.5x faster updates with glibc
  return config;
}

int critic_in_dim(const SacConfig& c) {
  return c.obs_dim + c.act_dim;
}

}  // namespace

SacAgent::SacAgent(const SacConfig& config)
    : config_(validated(config)),
      rng_(config.seed),
      actor_(config.obs_dim, config.hidden, 2 * config.act_dim),
      q1_(critic_in_dim(config), config.hidden, 1),
      q2_(critic_in_dim(config), config.hidden, 1),
      q1_target_(critic_in_dim(config), config.hidden, 1),
      q2_target_(critic_in_dim(config), config.hidden, 1),
      actor_opt_(actor_.params().size(), AdamConfig{.lr = config.actor_lr}),
      q1_opt_(q1_.params().size(), AdamConfig{.lr = config.critic_lr}),
      q2_opt_(q2_.params().size(), AdamConfig{.lr = config.critic_lr}),
      alpha_opt_(1, AdamConfig{.lr = config.alpha_lr}),
      log_alpha_(Vector::Constant(1, std::log(config.initial_alpha))),
      d_log_alpha_(Vector::Zero(1)),
      head_(config.log_std) {
  actor_.init(rng_);
  q1_.init(rng_);
  q2_.init(rng_);
  q1_target_.copy_params_from(q1_);
  q2_target_.copy_params_from(q2_);
}

float SacAgent::alpha() const {
  return std::exp(log_alpha_(0));
}

void SacAgent::sample_noise(Matrix& noise) {
  for (Eigen::Index k = 0; k < noise.size(); ++k) noise(k) = rng_.normal();
}

void SacAgent::fill_critic_input(const Matrix& obs, const Matrix& action) {
  critic_in_.resize(config_.obs_dim + config_.act_dim, obs.cols());
  critic_in_.topRows(config_.obs_dim) = obs;
  critic_in_.bottomRows(config_.act_dim) = action;
}

float SacAgent::critic_loss(const TransitionBatch& batch, const Matrix& next_noise) {
  const auto n = static_cast<float>(batch.size());
  // Soft Bellman target from the target critics and a fresh action at s'.
  head_.forward(actor_.forward(batch.next_obs), next_noise, next_action_, next_log_prob_);
  fill_critic_input(batch.next_obs, next_action_);
  const auto& q1_next = q1_target_.forward(critic_in_);
  const auto& q2_next = q2_target_.forward(critic_in_);
  target_ = config_.reward_scale * batch.reward.array() +
            config_.gamma * (1.0f - batch.done.array()) *
                (q1_next.array().min(q2_next.array()) - alpha() * next_log_prob_.array());

  fill_critic_input(batch.obs, batch.action);
  d_q1_ = q1_.forward(critic_in_);
  d_q1_.row(0) -= target_;
  d_q2_ = q2_.forward(critic_in_);
  d_q2_.row(0) -= target_;
  const float loss = 0.5f * (d_q1_.squaredNorm() + d_q2_.squaredNorm()) / n;
  d_q1_ /= n;
  d_q2_ /= n;
  q1_.zero_grad();
  q2_.zero_grad();
  q1_.backward(d_q1_, true);
  q2_.backward(d_q2_, true);
  return loss;
}

float SacAgent::actor_loss(const Matrix& obs, const Matrix& noise) {
  const auto n = static_cast<float>(obs.cols());
  const float a = alpha();
  head_.forward(actor_.forward(obs), noise, action_, log_prob_);
  fill_critic_input(obs, action_);
  const auto& q1 = q1_.forward(critic_in_);
  const auto& q2 = q2_.forward(critic_in_);
  const auto q1_is_min = (q1.array() <= q2.array());
  const float loss = (a * log_prob_.array() - q1.array().min(q2.array())).sum() / n;
  // min() routes the gradient to whichever critic is smaller for each sample.
  d_q1_ = q1_is_min.select(Matrix::Constant(1, obs.cols(), -1.0f / n), 0.0f);
  d_q2_ = q1_is_min.select(0.0f, Matrix::Constant(1, obs.cols(), -1.0f / n));
  q1_.backward(d_q1_, false, &d_a1_, config_.obs_dim);
  q2_.backward(d_q2_, false, &d_a2_, config_.obs_dim);
  d_a1_ += d_a2_;
  d_log_prob_.setConstant(obs.cols(), a / n);
  head_.backward(d_a1_, d_log_prob_, d_head_);
  actor_.zero_grad();
  actor_.backward(d_head_, true);
  return loss;
}

float SacAgent::alpha_loss(const RowVector& log_prob, float* d_log_alpha) const {
  const float mean_gap = log_prob.mean() + config_.resolved_target_entropy();
  if (d_log_alpha != nullptr) *d_log_alpha = -mean_gap;
  return -log_alpha_(0) * mean_gap;
}

void SacAgent::update_targets() {
  const float tau = config_.tau;
  q1_target_.params() = (1.0f - tau) * q1_target_.params() + tau * q1_.params();
  q2_target_.params() = (1.0f - tau) * q2_target_.params() + tau * q2_.params();
}

UpdateStats SacAgent::update(const TransitionBatch& batch) {
  const auto n = batch.size();
  next_noise_.resize(config_.act_dim, n);
  noise_.resize(config_.act_dim, n);
  sample_noise(next_noise_);
  sample_noise(noise_);

  UpdateStats stats;
  stats.critic_loss = critic_loss(batch, next_noise_);
  stats.mean_q = (d_q1_.array() * static_cast<float>(n)).mean() + target_.mean();
  q1_opt_.step(q1_.params(), q1_.grads());
  q2_opt_.step(q2_.params(), q2_.grads());

  stats.actor_loss = actor_loss(batch.obs, noise_);
  actor_opt_.step(actor_.params(), actor_.grads());

  stats.alpha_loss = alpha_loss(log_prob_, &d_log_alpha_(0));
  alpha_opt_.step(log_alpha_, d_log_alpha_);
  stats.alpha = alpha();
  stats.mean_log_prob = log_prob_.mean();

  ++updates_;
  if (updates_ % config_.target_update_interval == 0) update_targets();
  return stats;
}

}  // namespace mtrf::sac
