#pragma once
// Hyperparameters of one SAC agent.
//
// Defaults are the released MTRF code's (softlearning fork; docs/design.md §10): 256x256
// ReLU networks, batch 256, Adam lr 3e-4 for actor, critics and temperature, gamma 0.99,
// tau 5e-3, one gradient update per environment step, 1000 initial uniform-random steps, target
// entropy -|A|, initial temperature 1 (log alpha = 0), 1e6 replay pool.
// paper() is the MTRF paper's hyperparameter table: 512x512, batch 1024, replay 5e5.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mtrf/sac/squashed_gaussian.hpp"

namespace YAML {
class Node;
}

namespace mtrf::sac {

struct SacConfig {
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<int> hidden = {256, 256};
  int batch_size = 256;
  std::int64_t replay_capacity = 1'000'000;
  float actor_lr = 3e-4f;
  float critic_lr = 3e-4f;
  float alpha_lr = 3e-4f;
  float gamma = 0.99f;
  float tau = 5e-3f;               // Polyak rate: target <- (1 - tau) target + tau online
  int target_update_interval = 1;  // in gradient updates
  double utd_ratio = 1.0;          // gradient updates per environment step (may be fractional)
  std::int64_t initial_random_steps = 1000;  // uniform actions in [-1, 1] before the policy acts
  std::optional<float> target_entropy;       // unset: -act_dim
  float initial_alpha = 1.0f;
  float reward_scale = 1.0f;
  LogStdLimits log_std;
  std::uint64_t seed = 0;

  float resolved_target_entropy() const {
    return target_entropy ? *target_entropy : -static_cast<float>(act_dim);
  }

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;

  static SacConfig released_mtrf(int obs_dim, int act_dim);
  static SacConfig paper(int obs_dim, int act_dim);
};

// Reads a YAML map: optional `preset: released_mtrf | paper`, then any SacConfig field by name
// (hidden: [256, 256], batch_size, replay_capacity, actor_lr, critic_lr, alpha_lr, gamma, tau,
// target_update_interval, utd_ratio, initial_random_steps, target_entropy, initial_alpha,
// reward_scale, log_std_min, log_std_max, seed). Unknown keys and bad values throw
// std::runtime_error naming `source`, the key and the value.
SacConfig sac_config_from_yaml(const YAML::Node& node, const std::string& source, int obs_dim,
                               int act_dim);
SacConfig load_sac_config(const std::string& yaml_path, int obs_dim, int act_dim);

}  // namespace mtrf::sac
