#include "mtrf/host/in_process_robots.hpp"

#include <memory>

#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sim_robot/in_process_robot.hpp"

namespace mtrf::host {
namespace {

struct InProcess final : LocalRobot {
  InProcess(robot::Description d, lcm::LCM& env_lcm, sim_robot::InProcessConfig c)
      : robot(std::move(d), env_lcm, std::move(c)) {}
  sim_robot::InProcessRobot robot;
};

}  // namespace

LocalRobotFactory in_process_robots(const std::string& mirror_url) {
  return [mirror_url](lcm::LCM& env_lcm, const std::string& robot_id,
                      const LocalRobotSpec& spec) -> std::unique_ptr<LocalRobot> {
    sim_robot::InProcessConfig c;
    c.scene_path = spec.scene_path;
    c.seed = static_cast<std::uint32_t>(spec.seed);
    c.mirror_url = mirror_url;
    robot::Description d = robot::load_description(spec.robot_path);
    if (robot_id != d.id) d = robot::with_id(std::move(d), robot_id);
    return std::make_unique<InProcess>(std::move(d), env_lcm, std::move(c));
  };
}

}  // namespace mtrf::host
