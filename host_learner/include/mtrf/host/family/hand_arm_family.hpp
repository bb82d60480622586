#pragma once
// What every hand-arm family (valve, pipe, lightbulb, basketball) shares on the 7-joint arm +
// 16-joint hand robot (config/robots/dhand_sawyer.yaml): the arena frame, the observation
// features, the 22-D action mapping of the released MTRF code (docs/design.md §10), the per-task
// action boxes and enable masks, and a scripted arm for the phases whose arm the policy does not
// move. A derived family adds its tasks' rewards, success predicates and selection function.
//
// YAML keys read here (FamilyConfig; every one appears in constants_json()):
//   robot_file, scene_file                 paths relative to the source tree
//   phase_steps                            T, policy steps per phase (the scripted arm's clock)
//   arena.center_m: [x, y]                 world xy of the arena frame's origin [m]
//   arena.table_z_m                        world z of the table surface [m]
//   action.max_hand_delta_rad              hand joint target = measured + a * this
//   action.max_ee_delta_m                  ee position target = measured + a * this (per axis)
//   action.max_ee_rotation_rad             ee rotation delta = a * this (per world axis)
//   tasks.<task>.enable: [arm, finger_ff, ...]   groups the policy moves (ActionBox.enable_mask)
//   tasks.<task>.box_lo / box_hi           optional, 22 numbers each, default -1 / 1: the
//                                          policy's [-1, 1] is scaled onto [box_lo, box_hi]
//   tasks.<task>.scripted_arm              optional: {down_z_m, up_z_m, down_fraction}, see below
//
// Observation features (kObsDim = 33), all from TaskState in the arena frame:
//   [0..2]   object position                    [3..5]  sin(object XYZ Euler)
//   [6..8]   cos(object XYZ Euler)              [9..11] hand (palm site) position
//   [12, 13] sin, cos of the wrist roll (wrist_roll_rad)        [14..29] 16 hand joint positions
//   [30..32] object minus hand position
// Action (kActDim = 22, each in [-1, 1], then scaled onto the task's box), as the released code:
//   [0..15]  hand joint position deltas, order ff_j0..3, mf_j0..3, rf_j0..3, th_j0..3
//   [16..18] end-effector position delta, world x, y, z
//   [19..21] end-effector rotation delta, a rotation vector in the world frame
#include <array>
#include <span>
#include <string>
#include <vector>

#include "mtrf/host/family/family_config.hpp"
#include "mtrf/host/task_family.hpp"

namespace mtrf::host {

class HandArmFamily : public TaskFamily {
 public:
  static constexpr int kArmJoints = 7;
  static constexpr int kHandJoints = 16;
  static constexpr int kObsDim = 33;
  static constexpr int kActDim = 22;
  // config/robots/dhand_sawyer.yaml action_groups: bit g <=> group g.
  static constexpr int kArmGroupBit = 0;
  static const std::vector<std::string>& action_group_names();
  // The group bit of hand joint h (0..15): finger_ff (1) for h 0..3, ... finger_th (4) for 12..15.
  static int hand_group_bit(int h) { return 1 + h / 4; }

  std::string robot_file() const override { return robot_file_; }
  std::string scene_file() const override { return scene_file_; }
  std::vector<std::string> columns() const override;
  std::string constants_json() const override { return constants_json_; }

  int obs_dim() const override { return kObsDim; }
  int act_dim() const override { return kActDim; }
  void features(const TaskState& s, std::span<float> out) const override;
  TaskState state(const observation_t& obs, const SceneBodies& bodies) const override;

  const ActionBox& action_box(int task) const override;
  // Hand joints of a group the box does not enable keep their measured position; the ee keeps its
  // measured pose unless the arm is enabled or scripted. enable_mask = the box's mask, plus the
  // arm bit when the task's arm is scripted (the controller follows the scripted target).
  action_t action(int task, const observation_t& obs, std::span<const float> a,
                  int phase_step) const override;
  // The box map of TaskFamily::relabel_action, between tasks with the same arm script (or none).
  bool relabel_action(int from_task, std::span<const float> a, int to_task,
                      std::span<float> out) const override;

  // The arena frame: world xy minus the arena centre, world z minus the table height.
  std::array<double, 3> to_arena(const double (&p_world)[3]) const;
  double table_z_m() const { return table_z_m_; }
  const std::array<double, 2>& arena_center_m() const { return center_m_; }
  double max_ee_delta_m() const { return max_ee_delta_m_; }
  int phase_steps() const { return phase_steps_; }

  // A scripted arm for a phase the policy's arm does not drive (pickup/lift in the released
  // code): the palm goes to down_z_m (arena frame) for the first down_fraction of the phase, then
  // to up_z_m; x, y and orientation hold the measured pose. Each step moves at most
  // max_ee_delta_m toward the profile's height, so the arm never jumps.
  struct ArmScript {
    bool active = false;
    double down_z_m = 0;
    double up_z_m = 0;
    double down_fraction = 0.5;
  };
  const ArmScript& arm_script(int task) const {
    return scripts_.at(static_cast<std::size_t>(task));
  }

 protected:
  // Reads the keys above (errors collected in `config`; the derived constructor reads its own
  // keys, then calls config.finish() and constants_json_ = config.constants_json()).
  HandArmFamily(std::string name, TaskGraph graph, FamilyConfig& config);

  // Throws FamilyError unless obs has the robot's 23 joints (7 arm + 16 hand).
  void check_joint_count(const observation_t& obs) const;
  // The profile's palm height (arena frame) at `phase_step`.
  double scripted_z_m(const ArmScript& script, int phase_step) const;
  // World z target for this step: the measured z moved toward the profile by <= max_ee_delta_m.
  double scripted_ee_z_target_m(const ArmScript& script, const observation_t& obs,
                                int phase_step) const;

  // Sets constants_json() (the derived constructor calls it after reading all its keys).
  void set_constants_json(std::string json) { constants_json_ = std::move(json); }

 private:
  std::string robot_file_, scene_file_, constants_json_;
  int phase_steps_ = 100;
  std::array<double, 2> center_m_{};
  double table_z_m_ = 0;
  double max_hand_delta_rad_ = 0, max_ee_delta_m_ = 0, max_ee_rotation_rad_ = 0;
  std::vector<ActionBox> boxes_;
  std::vector<ArmScript> scripts_;
};

// Rotations shared by the families (quaternions (w, x, y, z), unit norm).
// XYZ Euler angles (extrinsic roll-pitch-yaw, MuJoCo eulerseq="XYZ": R = Rz(z) Ry(y) Rx(x)).
std::array<double, 3> quat_to_euler_xyz(const double (&q)[4]);
// exp(w) * q: q turned by the rotation vector w (world frame), normalised.
void rotate_quat_world(const double (&q)[4], const double (&w)[3], double (&out)[4]);
// The wrist roll TaskState.wrist_rot_x_rad carries: the angle of the palm normal (palm frame x
// axis, docs/models.md) about the world x axis, 0 with the palm facing down (-z), pi facing up,
// pi/2 facing +y (the home pose). XYZ Euler x is not used for this: with the fingers pointing
// forward (+x, the pickup pose) it sits at the Euler gimbal lock (pitch = pi/2).
double wrist_roll_rad(const double (&q)[4]);
// a - b wrapped to (-pi, pi].
double wrap_angle(double a_minus_b);
// Reads `tasks.<task>.enable` as group names -> mask; unknown names are reported to config.
int32_t read_enable_mask(FamilyConfig& config, const std::string& task,
                         const std::vector<std::string>& group_names);
// Reads the optional `tasks.<task>.box_lo` / `box_hi` (default -1 / 1, n each, lo <= hi).
ActionBox read_action_box(FamilyConfig& config, const std::string& task, std::size_t n,
                          const std::vector<std::string>& group_names);

}  // namespace mtrf::host
