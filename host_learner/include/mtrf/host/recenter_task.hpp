#pragma once
// One reset-free task on the robot: recenter the object on the table (the first task of every
// hand-arm family, DESIGN.md §1). Observation features, the 22-D action mapping of the released
// MTRF code (DESIGN.md §10) and the reward and success predicate. The task families, their graph
// and the other tasks (lift, flip-up, reorient, insert, perturb) are issue 7; this is the task the
// main job trains until they exist.
//
// Observation (41): joint positions q (23), end-effector position (3) and orientation (4),
//   object position (3) and orientation (4), object-to-target xy and z (3), object valid (1).
// Action (22, each in [-1, 1]): 16 hand joint position deltas (±max_hand_delta_rad from the
//   measured position), end-effector position delta (±max_ee_delta_m per axis) and rotation
//   delta (±max_ee_rotation_rad per axis, world frame).
// Reward: -|object_xy - target_xy| - reach_weight * |palm - object| (m). Success: object within
//   success_radius_m of the target in xy (the released code's recenter threshold, 0.1 m).

#include <array>
#include <span>

#include "mtrf/msg/layout.hpp"
#include "mtrf/msg/messages.hpp"

namespace mtrf::host {

struct RecenterTaskConfig {
  std::array<double, 2> target_xy_m{0.65, 0.10};  // models/scenes/valve.xml target_site
  double success_radius_m = 0.10;
  double reach_weight = 0.5;
  double max_hand_delta_rad = 0.1;
  double max_ee_delta_m = 0.01;
  double max_ee_rotation_rad = 0.03;
};

class RecenterTask {
 public:
  static constexpr int kObsDim = 41;
  static constexpr int kActDim = 22;

  RecenterTask(const msg::Layout& layout, RecenterTaskConfig config);

  void features(const observation_t& obs, std::span<float> out) const;
  // action_t for policy output `a` (kActDim values in [-1, 1], clipped) given the observation.
  action_t action(const observation_t& obs, std::span<const float> a) const;
  double reward(const observation_t& obs) const;
  bool success(const observation_t& obs) const;
  const RecenterTaskConfig& config() const { return config_; }

 private:
  msg::Layout layout_;
  RecenterTaskConfig config_;
  std::vector<int> hand_joints_;  // indices into observation q of the hand joints, in action order
};

}  // namespace mtrf::host
