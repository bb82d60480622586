#pragma once
// The sizes a robot gives its messages. Built once from the robot description by whoever owns
// both (rt_controller, sim_bridge, host_learner); lcmtypes itself knows nothing of the YAML.

#include <cstdint>
#include <string>
#include <vector>

namespace mtrf::msg {

struct Layout {
  int32_t n_joints = 0;                // all joints, robot description order (23 for dhand_sawyer)
  int32_t n_hand_joints = 0;           // hand joints commanded by action_t (16 for the D'Hand)
  int32_t n_action_groups = 0;         // bits of action_t.enable_mask (arm, fingers ...)
  int64_t joint_names_hash = 0;        // FNV-1a 64 of the joint names joined by '\n'
  std::vector<std::string> bus_names;  // controller_status_t per-bus arrays, description order
  int32_t sim_nq = 0;                  // MuJoCo nq for sim_command_t.set_state (0: not checked)
  int32_t sim_nv = 0;                  // MuJoCo nv for sim_command_t.set_state (0: not checked)
};

// Upper bounds for every variable-length field on the wire. Decoding refuses anything larger
// before allocating, so a hostile size field cannot make the receiver allocate gigabytes.
inline constexpr int32_t kMaxArrayLength = 1024;
inline constexpr int32_t kMaxStringLength = 4096;     // bytes, including the terminating NUL
inline constexpr int32_t kMaxMessageBytes = 1 << 20;  // whole encoded message

}  // namespace mtrf::msg
