#include "mtrf/sac/sac_learner.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "mtrf/sac/checkpoint.hpp"

namespace mtrf::sac {
namespace {

ReplayBuffer checked(ReplayBuffer replay, const SacConfig& config) {
  if (replay.obs_dim() != config.obs_dim || replay.act_dim() != config.act_dim) {
    throw std::invalid_argument("SacLearner: replay buffer '" + replay.path() + "' has obs_dim " +
                                std::to_string(replay.obs_dim()) + ", act_dim " +
                                std::to_string(replay.act_dim()) + "; the config has " +
                                std::to_string(config.obs_dim) + ", " +
                                std::to_string(config.act_dim));
  }
  return replay;
}

// Distinct, fixed streams derived from the one seed.
constexpr std::uint64_t kSnapshotStream = 0x5eed'0001;
constexpr std::uint64_t kExploreStream = 0x5eed'0002;

}  // namespace

SacLearner::SacLearner(const SacConfig& config, ReplayBuffer replay)
    : agent_(config),
      replay_(checked(std::move(replay), config)),
      snapshot_(agent_.actor(), config.log_std, config.seed ^ kSnapshotStream),
      explore_rng_(config.seed ^ kExploreStream) {}

void SacLearner::act(std::span<const float> obs, std::span<float> action) {
  if (env_steps_ < agent_.config().initial_random_steps) {
    for (auto& a : action) a = explore_rng_.uniform(-1.0f, 1.0f);
    return;
  }
  snapshot_.act_rt(obs, action, ActMode::kSample);
}

void SacLearner::act_deterministic(std::span<const float> obs, std::span<float> action) {
  snapshot_.act_rt(obs, action, ActMode::kMean);
}

float SacLearner::q_value(std::span<const float> obs, std::span<const float> action) {
  const auto& c = agent_.config();
  if (std::ssize(obs) != c.obs_dim || std::ssize(action) != c.act_dim)
    throw std::invalid_argument("SacLearner::q_value: obs/action size does not match the config");
  Matrix in(c.obs_dim + c.act_dim, 1);
  for (int i = 0; i < c.obs_dim; ++i) in(i, 0) = obs[static_cast<std::size_t>(i)];
  for (int i = 0; i < c.act_dim; ++i) in(c.obs_dim + i, 0) = action[static_cast<std::size_t>(i)];
  const float q1 = agent_.q1().forward(in)(0, 0);
  const float q2 = agent_.q2().forward(in)(0, 0);
  return std::min(q1, q2);
}

void SacLearner::store(std::span<const float> obs, std::span<const float> action, float reward,
                       std::span<const float> next_obs, bool done) {
  replay_.append(obs, action, reward, next_obs, done);
  ++env_steps_;
  const auto& c = agent_.config();
  if (env_steps_ >= c.initial_random_steps && replay_.size() >= c.batch_size)
    update_debt_ += c.utd_ratio;
}

int SacLearner::train() {
  const auto& c = agent_.config();
  int updates = 0;
  while (update_debt_ >= 1.0) {
    replay_.sample(c.batch_size, agent_.rng(), batch_);
    last_stats_ = agent_.update(batch_);
    update_debt_ -= 1.0;
    ++updates;
  }
  if (updates > 0) snapshot_.copy_from(agent_.actor());
  return updates;
}

int SacLearner::observe(std::span<const float> obs, std::span<const float> action, float reward,
                        std::span<const float> next_obs, bool done) {
  store(obs, action, reward, next_obs, done);
  return train();
}

void SacLearner::save(const std::string& path) {
  replay_.sync();
  CheckpointWriter out;
  save_agent(agent_, out, "agent/");
  const std::int64_t counters[2] = {env_steps_, replay_.total_appended()};
  out.add_i64("learner/env_steps_and_replay_count", counters);
  const std::uint64_t debt = std::bit_cast<std::uint64_t>(update_debt_);
  out.add_u64("learner/update_debt_bits", {&debt, 1});
  for (auto [name, rng] : {std::pair{"learner/explore_rng", &explore_rng_},
                           std::pair{"learner/snapshot_rng", &snapshot_.rng()}}) {
    const auto& s = rng->state();
    const std::uint64_t words[6] = {s.s[0],
                                    s.s[1],
                                    s.s[2],
                                    s.s[3],
                                    std::bit_cast<std::uint32_t>(s.cached_normal),
                                    s.has_cached_normal ? 1u : 0u};
    out.add_u64(name, words);
  }
  out.write_file(path);
}

void SacLearner::load(const std::string& path) {
  const auto in = CheckpointReader::from_file(path);
  const auto counters = in.i64("learner/env_steps_and_replay_count", 2);
  const auto debt = in.u64("learner/update_debt_bits", 1)[0];
  const auto explore = in.u64("learner/explore_rng", 6);
  const auto snap = in.u64("learner/snapshot_rng", 6);
  load_agent(agent_, in, "agent/");
  env_steps_ = counters[0];
  update_debt_ = std::bit_cast<double>(debt);
  for (auto [words, rng] : {std::pair{explore, &explore_rng_}, std::pair{snap, &snapshot_.rng()}}) {
    RngState s;
    for (std::size_t i = 0; i < 4; ++i) s.s[i] = words[i];
    s.cached_normal = std::bit_cast<float>(static_cast<std::uint32_t>(words[4]));
    s.has_cached_normal = words[5] != 0;
    rng->set_state(s);
  }
  snapshot_.copy_from(agent_.actor());
}

}  // namespace mtrf::sac
