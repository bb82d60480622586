// host_learner eval (evaluator.hpp): a run folder's newest checkpoint on the running sim stack.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "mtrf/host/evaluator.hpp"
#include "mtrf/host/run_folder.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sac/sac_config.hpp"

namespace mtrf::host {
namespace fs = std::filesystem;

int evaluate_run(const EvalCommandOptions& o) {
  const fs::path run = o.run_dir;
  const fs::path config_path = run / "config.json";
  if (!fs::exists(config_path))
    throw std::runtime_error(config_path.string() + " not found: not a training run folder");
  YAML::Node config;
  std::string family_name, method;
  std::vector<std::string> robots, slots;
  try {
    config = YAML::LoadFile(config_path.string());
    family_name = config["family"].as<std::string>();
    method = config["method"].as<std::string>();
    robots = config["robots"].as<std::vector<std::string>>();
    slots = config["slots"].as<std::vector<std::string>>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(config_path.string() + ": " + e.what());
  }
  const std::unique_ptr<TaskFamily> family = make_family(family_name, o.config_dir);
  const robot::Description robot =
      robot::load_description((fs::path(o.source_dir) / family->robot_file()).string());
  // A sac run of a task other than the forward one (train --task) names it as its one slot.
  const Method m = parse_method(method);
  const int sac_task = m == Method::Sac && !slots.empty() ? family->task_index(slots.front()) : -1;
  const Schedule schedule(m, *family, sac_task);

  const RunFolder folder(run);
  const auto latest = folder.latest_checkpoint();
  if (!latest) throw std::runtime_error(run.string() + " has no checkpoint to evaluate");
  const RunState state = RunFolder::load_state(*latest);

  // The policies' shapes come from the SAC config training used (the trainer keeps a copy).
  std::string sac_path = o.sac_config;
  if (sac_path.empty() && fs::exists(run / "sac_config.yaml"))
    sac_path = (run / "sac_config.yaml").string();
  sac::SacConfig sac = sac_path.empty()
                           ? sac::SacConfig::released_mtrf(family->obs_dim(), family->act_dim())
                           : sac::load_sac_config(sac_path, family->obs_dim(), family->act_dim());
  sac.replay_capacity = std::max<std::int64_t>(sac.batch_size, 1);  // nothing is stored
  std::vector<std::unique_ptr<sac::SacLearner>> owned;
  std::vector<sac::SacLearner*> learners;
  for (const PolicySlot& slot : schedule.slots()) {
    owned.push_back(std::make_unique<sac::SacLearner>(
        sac, sac::ReplayBuffer::in_memory(sac.obs_dim, sac.act_dim, sac.replay_capacity)));
    owned.back()->load((*latest / (slot.name + ".agent")).string());
    learners.push_back(owned.back().get());
  }

  RobotEnvConfig env_config;
  env_config.robot_id = robots.empty() || robots.front().empty() ? robot.id : robots.front();
  env_config.lcm_url = o.lcm_url;
  env_config.timeout = o.timeout;
  env_config.key = o.no_auth ? msg::AuthKey::disabled() : msg::AuthKey::load(o.key_path);
  env_config.local_robot = o.local_robot;
  env_config.local_spec = {(fs::path(o.source_dir) / family->robot_file()).string(),
                           (fs::path(o.source_dir) / family->scene_file()).string(),
                           config["seed"] ? config["seed"].as<std::uint64_t>() : 1};
  RobotEnv env(robot::to_message_layout(robot), env_config);
  Evaluator evaluator(*family, schedule, learners, robot.rates.task_phase_steps, run);
  std::fprintf(stderr, "eval: %s (%s %s) checkpoint %s, step %lld, robot %s, up to %d trials\n",
               run.c_str(), method.c_str(), family_name.c_str(), latest->filename().c_str(),
               static_cast<long long>(state.env_steps), env_config.robot_id.c_str(), o.trials);
  try {
    env.wait_until([&] { return env.sim_state().has_value() && env.status().has_value(); },
                   "SIM_STATE and CTRL_STATUS (evaluation needs sim_bridge and rt_controller)");
    const sim_command_t found = *env.sim_state();
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<TaskEval> results =
        evaluator.run(env, o.trials, state.env_steps, found, nullptr);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s", Evaluator::table(results, seconds).c_str());
    std::fflush(stdout);
  } catch (const RobotError& e) {
    std::fprintf(stderr, "eval: stopped: %s\n", e.what());
    return 3;
  }
  return 0;
}

}  // namespace mtrf::host
