#pragma once
// What a task family's rewards, success predicates and task-graph selection read (docs/design.md
// §9): one row of a `host_learner graph|reward --states FILE.csv` table, or one observation of the
// robot converted to the family's arena frame. Positions are in the arena frame: x, y from the
// arena centre, z above the table surface [m]. Orientations are XYZ Euler angles [rad].
#include <array>
#include <string>
#include <vector>

namespace mtrf::host {

struct TaskState {
  std::array<double, 3> obj_pos_m{};    // CSV obj_x obj_y obj_z
  std::array<double, 3> obj_rot_rad{};  // CSV obj_rot_x obj_rot_y obj_rot_z
  double wrist_rot_x_rad = 0;           // CSV wrist_rot_x: hand-arm wrist roll; pincer_arm yaw
  std::array<double, 3> hand_pos_m{};   // CSV hand_x hand_y hand_z: end-effector site
  std::vector<double> hand_q_rad;       // CSV hand_q0..: hand joints (16; pincer: the jaws'
                                        // opening; pincer_arm: opening, 3 arm joints)
  double drawer_open_m = 0;             // CSV drawer_open: pincer drawer's opening (0 closed)
  std::vector<double> joint_qd_rad_s;   // measured joint velocities, observation order (not in
                                        // the CSV: features only, no reward reads them)
  std::vector<double> prev_action;      // the policy's action of the step that led here, in
                                        // [-1, 1]^A (not in the CSV; empty: none, as at a
                                        // session's first step: features read zeros)
  bool object_valid = true;             // false: the object pose is stale (never learned from)
  std::string prev_task;  // CSV prev_task: task of the phase that just ended ("": none)
};

}  // namespace mtrf::host
