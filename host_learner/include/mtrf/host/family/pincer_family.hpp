#pragma once
// The pincer-drawer family of the MTRF paper's appendix B, in the paper's 2D form: a gantry moves a
// parallel-jaw gripper in the plane (config/robots/pincer.yaml: x_drive, y_drive, pincer; no
// rotation), with a puck and a drawer that slides along y (models/scenes/pincer_drawer.xml).
// Three tasks in a cycle, each resetting the next: grasp the puck; fill the drawer (the puck in
// the closed drawer: carry it in and push the drawer shut with it); pull the drawer open by its
// handle post (the drawer's back wall brings the puck out with it, and grasp takes it from the
// open drawer, which has no front and no bottom).
//
// Tasks (index order): grasp, fill_drawer, pull_open. Forward task: fill_drawer. No perturbation
// task. Rewards, success predicates and selection: pincer_family.cpp; constants:
// host_learner/config/families/pincer.yaml.
//
// State (TaskState, arena frame): obj_pos_m = the puck's centre, hand_pos_m = the grasp point
// (pincer_site, between the fingers), hand_q_rad = {the jaws' opening}, drawer_open_m = how far
// the drawer has slid out of its closed place (-y), joint_qd_rad_s = the three motors' velocities,
// prev_action = the policy's previous action (the tasks share one box, so it is the same command
// whichever task's policy gave it, and a transition shared with another task stays consistent).
// Observation features (kObsDim = 18): the grasp point (2), puck minus grasp point (2), handle
// minus grasp point (2), the closed drawer's interior centre minus the puck (2), the puck (2), the
// drawer's opening, the jaws' opening, the carriages' velocities (2) and the jaws' velocity, the
// previous action (3). Positions and velocities are scaled by observation.offset_scale_per_m.
// Action (kActDim = 3, each in [-1, 1], scaled onto the task's box): a step of the grasp point
// along x and along y of at most action.max_step_m from where it is, then the jaws' opening
// (absolute: -1 closed .. +1 open across action.opening_range_rad, at most
// action.max_opening_step_rad from the measured opening). Every joint is commanded directly.
#include <memory>
#include <string>

#include "mtrf/host/task_family.hpp"

namespace mtrf::host {

std::unique_ptr<TaskFamily> make_pincer_family(const std::string& yaml_path);

}  // namespace mtrf::host
