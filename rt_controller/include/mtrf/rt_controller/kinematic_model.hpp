#pragma once
// The robot's MJCF as the controller uses it: kinematics only, never physics (docs/design.md §2,
// §6). One shared, read-only mjModel; each thread uses its own mjData:
//   - Kinematics (comms thread): end-effector pose, damped-least-squares arm IK;
//   - MujocoGravity (RT thread): gravity torques with MuJoCo's recursive Newton-Euler, computed
//     in mjData's own arena (no heap allocation per call).
// Joints are matched to the robot description by name; set-up throws naming the file and joint.
// Joints the MJCF ties to them by joint equalities (a mirror finger, a slide a motor's pulley
// moves) are placed where the equalities put them before every evaluation, so the end-effector
// site follows the motors of a belt-driven stage.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "mtrf/robot_description/description.hpp"
#include "mtrf/rt_controller/gravity.hpp"

namespace mtrf::rt {

// Makes MuJoCo's error handler throw std::runtime_error instead of calling exit() and routes its
// warnings to stderr (MuJoCo 2.2.2 defaults, docs/design.md §3). Idempotent; call once at start-up.
void install_mujoco_handlers();

class MjcfModel {
 public:
  // Loads `mjcf_path` and maps every description joint to a hinge joint of the same name.
  MjcfModel(const std::string& mjcf_path, const robot::Description& d);
  ~MjcfModel();
  MjcfModel(const MjcfModel&) = delete;
  MjcfModel& operator=(const MjcfModel&) = delete;

  const mjModel* model() const { return model_; }
  std::size_t n_joints() const { return qpos_adr_.size(); }
  int qpos_adr(std::size_t joint) const { return qpos_adr_[joint]; }
  int dof_adr(std::size_t joint) const { return dof_adr_[joint]; }
  int ee_site() const { return ee_site_; }

 private:
  mjModel* model_ = nullptr;
  std::vector<int> qpos_adr_;
  std::vector<int> dof_adr_;
  int ee_site_ = -1;
};

struct Pose {
  std::array<double, 3> pos_m{};
  std::array<double, 4> quat_wxyz{1, 0, 0, 0};
};

struct IkSettings {
  int max_iterations = 100;
  double damping = 0.05;      // DLS lambda [m | rad]: bounded steps near singularities
  double max_step_rad = 0.2;  // per iteration, per joint
  double position_tolerance_m = 1e-4;
  double orientation_tolerance_rad = 1e-3;
  // Orientation error rows are weighted by this [m/rad] against the position rows. Where the arm
  // can meet the whole pose the weight changes little; where it cannot (a joint on its stop, a
  // pose out of reach) it sets what is given up: 0.05 rad of yaw weighs as 5 mm. Measured on the
  // pincer, a pose 0.1 rad beyond its wrist's stop moved 1 cm: the site missed by 2-26 mm at
  // 1 m/rad, 0.7-9 mm at 0.1 (PincerKinematics test). Lower weights slow reachable poses: at 0.03
  // the 7-DoF arm's 1 cm steps took up to 39 iterations instead of <= 10.
  double orientation_weight_m_per_rad = 0.1;
};

struct IkResult {
  bool converged = false;
  int iterations = 0;
  double position_error_m = 0;
  double orientation_error_rad = 0;
};

class Kinematics {
 public:
  Kinematics(const MjcfModel& model, const robot::Description& d, IkSettings settings = {});
  ~Kinematics();
  Kinematics(const Kinematics&) = delete;
  Kinematics& operator=(const Kinematics&) = delete;

  // End-effector site pose in the world frame for joint positions q_rad (description order).
  Pose ee_pose(const double* q_rad);

  // Arm joint positions that put the EE at `target`, starting from q_rad (description order;
  // only arm joints change), kept inside each arm joint's soft range [min + margin, max - margin].
  // q_rad is updated in place with the best solution found, converged or not.
  IkResult solve(const Pose& target, double* q_rad);

 private:
  void set_q(const double* q_rad);

  const MjcfModel* model_;
  mjData* data_ = nullptr;
  IkSettings settings_;
  std::vector<int> arm_;  // description indices of the arm joints
  std::vector<double> lo_, hi_;
  std::vector<mjtNum> jacp_, jacr_;  // site Jacobians, 3 x nv each, reused by every solve()
};

class MujocoGravity final : public GravityModel {
 public:
  explicit MujocoGravity(const MjcfModel& model);
  ~MujocoGravity() override;
  MujocoGravity(const MujocoGravity&) = delete;
  MujocoGravity& operator=(const MujocoGravity&) = delete;

  // RT: tau = gravity torque at q (zero velocity, zero acceleration), description order.
  void gravity_rt(const double* q_rad, double* tau_Nm) noexcept override;
  bool ee_position_rt(double* p_m) const noexcept override;
  bool ee_jacobian_rt(double* jacobian_m_per_rad) noexcept override;

 private:
  const MjcfModel* model_;
  mjData* data_ = nullptr;
  std::vector<mjtNum> bias_;
  std::vector<mjtNum> jacp_;  // 3 x nv, MuJoCo's dof order
};

}  // namespace mtrf::rt
