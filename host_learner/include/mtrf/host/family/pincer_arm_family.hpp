#pragma once
// The arm pincer-drawer family, `pincer_arm`: a harder variant of the paper's pincer
// (pincer_family.hpp). A planar 3-link arm with a 2-finger hinged
// pincer, config/robots/pincer_arm.yaml, and a drawer, models/scenes/pincer_arm_drawer.xml). Three
// tasks in a cycle, each resetting the next: grasp the block, fill the drawer (the block into the
// drawer, the drawer closed; once the drawer is open, by pushing it shut with the held block) and
// pull the drawer open by its knob handle (its back wall drags the block out toward the robot; the
// drawer has an open front and no bottom, so grasp picks the block up again inside the open
// drawer).
//
// Tasks (index order): grasp, fill_drawer, pull_open. Forward task: fill_drawer. No perturbation
// task. Rewards, success predicates and selection: pincer_arm_family.cpp; constants:
// host_learner/config/families/pincer_arm.yaml.
//
// State: hand_pos = pincer_site (the ee site), wrist_rot_x = the ee yaw (XYZ Euler z), hand_q =
// [pincer opening (the robot's last joint), shoulder, elbow, wrist] (predicates read only the
// opening, so a CSV state needs only hand_q0; the rewards' edge cost reads the arm joints when
// present), drawer_open = how far the drawer body has slid from its closed place along the
// drawer's -u axis (SceneBodies, world frame; pincer.yaml drawer.*).
// Observation features (kObsDim = 18), none of which changes when the scene turns about the
// base: the block's height and its distance from the base, the opening, the drawer's opening,
// elbow and wrist angles, the 4 joint velocities (shoulder, elbow, wrist, pincer; rad/s); then
// in the pincer's frame (ahead along its axis, to its left): block centre minus grasp point (2),
// sin/cos of the block's yaw minus the pincer's (2), handle minus hand (2), the closed drawer's
// interior centre minus the block (2). Lengths are scaled by observation.offset_scale_per_m.
// Action (kActDim = 4, each in [-1, 1], scaled onto the task's box): pincer opening (absolute,
// -1 closed .. action.open_from_action open, open above it, at most action.max_opening_step_rad
// from the measured opening), then a step of shoulder, elbow and wrist of at most
// action.max_joint_step_rad each from the measured angles. Every joint is commanded directly
// (config/robots/pincer_arm.yaml: all of kind hand, n_hand 4); the end-effector target is the
// measured pose.
#include <memory>
#include <string>

#include "mtrf/host/task_family.hpp"

namespace mtrf::host {

std::unique_ptr<TaskFamily> make_pincer_arm_family(const std::string& yaml_path);

}  // namespace mtrf::host
