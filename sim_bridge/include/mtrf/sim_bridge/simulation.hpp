#pragma once
// MuJoCo physics playing the robot: a scene (models/scenes/*.xml) whose robot joints and torque
// actuators are matched to the robot description by name, driven by the virtual motor firmware
// (virtual_firmware.hpp) one control period at a time. Set-up throws naming the file and joint.

#include <array>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "mtrf/robot_description/description.hpp"
#include "mtrf/sim_bridge/virtual_firmware.hpp"

namespace mtrf::sim {

// Makes MuJoCo's error handler throw and its warnings count (MuJoCo 2.2.2 calls exit() by
// default: docs/design.md §3). Idempotent.
void install_mujoco_handlers();
int64_t mujoco_warning_count();

struct BodyPose {
  std::array<double, 3> pos_m{};
  std::array<double, 4> quat_wxyz{1, 0, 0, 0};
};

// Puts every joint coupled by a joint equality (a pincer's mirror finger) where the equality
// says, from the joint it follows: MuJoCo's polynomial q1 - q1_ref = sum_k c_k (q2 - q2_ref)^k.
// Left at its reference (0) with the pincer at home (0.4 rad), the mirror snapped into place
// at the first steps.
void satisfy_joint_equalities(const mjModel& m, mjData& d);

class Simulation {
 public:
  Simulation(const std::string& scene_path, const robot::Description& d);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Puts the robot at its home pose, at rest (start of a run).
  void set_home();
  // One control period of physics: the firmware's torques applied each physics step.
  void step(VirtualFirmware& firmware, double period_s);
  // Paused physics: time and state stand still, the firmware's watchdogs and thermal model run.
  void hold(VirtualFirmware& firmware, double period_s);

  double time_s() const { return data_->time; }
  const double* q() const { return q_.data(); }  // robot joints, description order
  const double* qd() const { return qd_.data(); }
  const double* tau() const { return tau_.data(); }
  // Pose of a named body (e.g. "object"); false if the scene has none.
  bool body_pose(const std::string& body, BodyPose& out) const;
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  bool has_nan() const;

 private:
  void read_joints();

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<int> qpos_adr_, dof_adr_, actuator_;
  std::vector<double> frictionloss_Nm_;  // each joint's own, from the scene
  std::vector<double> home_;
  std::vector<double> q_, qd_, tau_;
};

}  // namespace mtrf::sim
