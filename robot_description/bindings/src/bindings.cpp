#include "mtrf/robot_bindings/bindings.hpp"

#include <bit>
#include <stdexcept>

namespace mtrf::robot {

hw::Layout to_hw_layout(const Description& d, const std::string& interface_override) {
  std::vector<hw::BusSpec> buses;
  for (const BusSpec& b : d.buses) {
    hw::BusSpec s;
    s.name = b.name;
    s.interface = interface_override.empty() ? b.interface : interface_override + b.name;
    s.kind = b.protocol == BusProtocol::can_fd ? hw::BusKind::kCanFd : hw::BusKind::kClassic;
    s.arbitration_bitrate_bps = static_cast<uint32_t>(b.arbitration_bitrate_bps);
    s.data_bitrate_bps = static_cast<uint32_t>(
        b.protocol == BusProtocol::can_fd ? b.data_bitrate_bps : b.arbitration_bitrate_bps);
    buses.push_back(std::move(s));
  }
  std::vector<hw::JointNode> joints;
  for (const Joint& j : d.joints) {
    hw::JointNode n;
    n.name = j.name;
    n.bus = j.bus;
    n.node_id = static_cast<uint8_t>(j.node_id);
    n.scale = hw::protocol::scale_class_for(j.limits.torque_Nm, j.limits.velocity_rad_s);
    const hw::protocol::WireScale scale = hw::protocol::wire_scale(n.scale);
    const double reach =
        std::max(std::abs(j.limits.position_min_rad), std::abs(j.limits.position_max_rad));
    if (j.limits.torque_Nm > scale.torque_max_Nm || reach > scale.position_max_rad ||
        j.gains.kp_Nm_per_rad > scale.kp_max_Nm_per_rad ||
        j.gains.kd_Nm_s_per_rad > scale.kd_max_Nm_s_per_rad) {
      throw std::invalid_argument(d.source_path + ": joint '" + j.name +
                                  "' does not fit any wire scale of docs/can_protocol.md (torque " +
                                  std::to_string(j.limits.torque_Nm) + " N·m, range ±" +
                                  std::to_string(reach) + " rad)");
    }
    joints.push_back(std::move(n));
  }
  try {
    return hw::make_layout(std::move(buses), std::move(joints));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(d.source_path + ": " + e.what());
  }
}

std::vector<safety::JointLimits> to_safety_limits(const Description& d) {
  std::vector<safety::JointLimits> out;
  for (const Joint& j : d.joints) {
    safety::JointLimits l;
    l.position_min_rad = j.limits.position_min_rad;
    l.position_max_rad = j.limits.position_max_rad;
    l.soft_margin_rad = j.limits.soft_margin_rad;
    l.velocity_rad_s = j.limits.velocity_rad_s;
    l.torque_Nm = j.limits.torque_Nm;
    l.torque_rate_Nm_s = j.limits.torque_rate_Nm_s;
    l.temperature_max_C = j.limits.temperature_max_C;
    out.push_back(l);
  }
  return out;
}

msg::Layout to_message_layout(const Description& d) {
  msg::Layout l;
  l.n_joints = static_cast<int32_t>(d.joints.size());
  l.n_hand_joints = static_cast<int32_t>(d.hand_joints().size());
  l.n_action_groups = static_cast<int32_t>(d.action_groups.size());
  l.joint_names_hash = std::bit_cast<int64_t>(d.joint_names_hash());
  for (const BusSpec& b : d.buses) l.bus_names.push_back(b.name);
  return l;
}

}  // namespace mtrf::robot
