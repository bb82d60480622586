#include "mtrf/sac/sac_config.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace mtrf::sac {
namespace {

template <typename T>
void require(bool ok, const char* field, const T& value, const char* rule) {
  if (ok) return;
  std::ostringstream msg;
  msg << "SacConfig." << field << " is " << value << ": " << rule;
  throw std::invalid_argument(msg.str());
}

struct Field {
  const char* name;
  void (*set)(SacConfig&, const YAML::Node&);
};

// YAML key -> SacConfig field. yaml-cpp's as<T>() throws YAML::Exception on a bad value.
const Field kFields[] = {
    {"hidden", [](SacConfig& c, const YAML::Node& v) { c.hidden = v.as<std::vector<int>>(); }},
    {"batch_size", [](SacConfig& c, const YAML::Node& v) { c.batch_size = v.as<int>(); }},
    {"replay_capacity",
     [](SacConfig& c, const YAML::Node& v) { c.replay_capacity = v.as<std::int64_t>(); }},
    {"actor_lr", [](SacConfig& c, const YAML::Node& v) { c.actor_lr = v.as<float>(); }},
    {"critic_lr", [](SacConfig& c, const YAML::Node& v) { c.critic_lr = v.as<float>(); }},
    {"alpha_lr", [](SacConfig& c, const YAML::Node& v) { c.alpha_lr = v.as<float>(); }},
    {"gamma", [](SacConfig& c, const YAML::Node& v) { c.gamma = v.as<float>(); }},
    {"tau", [](SacConfig& c, const YAML::Node& v) { c.tau = v.as<float>(); }},
    {"target_update_interval",
     [](SacConfig& c, const YAML::Node& v) { c.target_update_interval = v.as<int>(); }},
    {"utd_ratio", [](SacConfig& c, const YAML::Node& v) { c.utd_ratio = v.as<double>(); }},
    {"initial_random_steps",
     [](SacConfig& c, const YAML::Node& v) { c.initial_random_steps = v.as<std::int64_t>(); }},
    {"target_entropy", [](SacConfig& c, const YAML::Node& v) { c.target_entropy = v.as<float>(); }},
    {"initial_alpha", [](SacConfig& c, const YAML::Node& v) { c.initial_alpha = v.as<float>(); }},
    {"reward_scale", [](SacConfig& c, const YAML::Node& v) { c.reward_scale = v.as<float>(); }},
    {"log_std_min", [](SacConfig& c, const YAML::Node& v) { c.log_std.min = v.as<float>(); }},
    {"log_std_max", [](SacConfig& c, const YAML::Node& v) { c.log_std.max = v.as<float>(); }},
    {"seed", [](SacConfig& c, const YAML::Node& v) { c.seed = v.as<std::uint64_t>(); }},
};

}  // namespace

void SacConfig::validate() const {
  require(obs_dim > 0, "obs_dim", obs_dim, "must be > 0");
  require(act_dim > 0, "act_dim", act_dim, "must be > 0");
  require(!hidden.empty(), "hidden", "[]", "needs at least one hidden layer");
  for (int h : hidden) require(h > 0, "hidden", h, "every layer width must be > 0");
  require(batch_size > 0, "batch_size", batch_size, "must be > 0");
  require(replay_capacity > 0, "replay_capacity", replay_capacity, "must be > 0");
  require(actor_lr > 0.0f, "actor_lr", actor_lr, "must be > 0");
  require(critic_lr > 0.0f, "critic_lr", critic_lr, "must be > 0");
  require(alpha_lr > 0.0f, "alpha_lr", alpha_lr, "must be > 0");
  require(gamma >= 0.0f && gamma <= 1.0f, "gamma", gamma, "must be in [0, 1]");
  require(tau > 0.0f && tau <= 1.0f, "tau", tau, "must be in (0, 1]");
  require(target_update_interval > 0, "target_update_interval", target_update_interval,
          "must be > 0");
  require(utd_ratio > 0.0 && std::isfinite(utd_ratio), "utd_ratio", utd_ratio, "must be > 0");
  require(initial_random_steps >= 0, "initial_random_steps", initial_random_steps, "must be >= 0");
  require(initial_alpha > 0.0f, "initial_alpha", initial_alpha, "must be > 0");
  require(std::isfinite(resolved_target_entropy()), "target_entropy", resolved_target_entropy(),
          "must be finite");
  require(log_std.min < log_std.max, "log_std_min", log_std.min, "must be < log_std_max");
}

SacConfig SacConfig::released_mtrf(int obs_dim, int act_dim) {
  SacConfig c;
  c.obs_dim = obs_dim;
  c.act_dim = act_dim;
  return c;
}

SacConfig SacConfig::paper(int obs_dim, int act_dim) {
  SacConfig c = released_mtrf(obs_dim, act_dim);
  c.hidden = {512, 512};
  c.batch_size = 1024;
  c.replay_capacity = 500'000;
  return c;
}

SacConfig sac_config_from_yaml(const YAML::Node& node, const std::string& source, int obs_dim,
                               int act_dim) {
  if (!node.IsMap()) throw std::runtime_error(source + ": SAC config must be a YAML map");
  SacConfig c = SacConfig::released_mtrf(obs_dim, act_dim);
  if (const auto preset = node["preset"]) {
    const auto name = preset.as<std::string>();
    if (name == "paper") {
      c = SacConfig::paper(obs_dim, act_dim);
    } else if (name != "released_mtrf") {
      throw std::runtime_error(source + ": preset '" + name +
                               "' is unknown: use 'released_mtrf' or 'paper'");
    }
  }
  for (const auto& item : node) {
    const auto key = item.first.as<std::string>();
    const YAML::Node& v = item.second;
    try {
      if (key == "preset") continue;
      const auto field = std::find_if(std::begin(kFields), std::end(kFields),
                                      [&](const Field& f) { return key == f.name; });
      if (field == std::end(kFields)) {
        throw std::runtime_error(source + ": unknown SAC key '" + key + "'");
      }
      field->set(c, v);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(source + ": SAC key '" + key + "' has a bad value '" +
                               YAML::Dump(v) + "': " + e.what());
    }
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": " + e.what());
  }
  return c;
}

SacConfig load_sac_config(const std::string& yaml_path, int obs_dim, int act_dim) {
  YAML::Node node;
  try {
    node = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ": cannot read SAC config: " + e.what());
  }
  return sac_config_from_yaml(node, yaml_path, obs_dim, act_dim);
}

}  // namespace mtrf::sac
