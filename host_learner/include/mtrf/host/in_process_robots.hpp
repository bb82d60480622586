#pragma once
// The LocalRobotFactory of `--stack in-process` (robot_env.hpp): each robot a
// sim_robot::InProcessRobot of the spec's description (renamed to the robot id when it differs)
// and scene, seeded with the spec's seed, its telemetry mirrored onto the UDP LCM `mirror_url`
// ("": LCM_DEFAULT_URL or LCM's default). A library of its own (mtrf::host_in_process), so the
// host library never depends on the simulator; the host_learner program, the benchmark and the
// tests link it.
#include <string>

#include "mtrf/host/robot_env.hpp"

namespace mtrf::host {

LocalRobotFactory in_process_robots(const std::string& mirror_url);

}  // namespace mtrf::host
