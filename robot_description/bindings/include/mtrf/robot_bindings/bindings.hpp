#pragma once
// The robot description seen by each lower-level component: the hw bus layout, the safety
// limits and the message sizes. rt_controller and sim_bridge both build their bus layout here,
// so the two ends of a virtual bus always agree on frame ids, groups and wire scales.
// Set-up code (allocates, throws std::invalid_argument naming the robot file and the joint).

#include <vector>

#include "mtrf/hw/layout.hpp"
#include "mtrf/msg/layout.hpp"
#include "mtrf/robot_description/description.hpp"
#include "mtrf/safety/limits.hpp"

namespace mtrf::robot {

// Buses and joints in description order. `interface_override`, when non-empty, replaces every
// bus's interface with "<override><bus name>" (e.g. a ShmBus segment prefix for a sim run).
hw::Layout to_hw_layout(const Description& d, const std::string& interface_override = "");

// Per-joint safety limits in description order.
std::vector<safety::JointLimits> to_safety_limits(const Description& d);

// Message sizes (joints, hand joints, action groups, buses, joint-order hash).
msg::Layout to_message_layout(const Description& d);

}  // namespace mtrf::robot
