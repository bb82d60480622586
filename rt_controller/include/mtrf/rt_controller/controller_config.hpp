#pragma once
// ControllerConfig from a robot description (set-up code).

#include "mtrf/robot_description/description.hpp"
#include "mtrf/rt_controller/controller.hpp"

namespace mtrf::rt {

ControllerConfig make_controller_config(const robot::Description& d);

}  // namespace mtrf::rt
