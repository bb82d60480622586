// The pincer-drawer cycle is physically solvable as the family defines it (issue: grasp never
// succeeded in 9000 MTRF steps; a position_hard_limit FAULT at step 9288). A scripted host drives
// the real stack — sim_bridge (models/scenes/pincer_arm_drawer.xml) + rt_controller, lockstep, over
// UDP multicast inside scripts/netns-run — through the family's own definitions
// (host_learner/src/host/family/pincer_arm_family.cpp): TaskFamily::state() reads every
// observation, TaskFamily::success() judges it, and every command is TaskFamily::action() of a
// hand-computed 4-D action in [-1, 1] (opening, shoulder, elbow and wrist steps), so the test
// passes only if the predicates, the action mapping and the scene agree. The script plans its joint
// steps from site goals with the controller's IK (rt::Kinematics) on the robot's model.
//
// Behaviours:
// - from the scene's start state the script reaches, in order, grasp success, fill_drawer
//   success, pull_open success, grasp success again (the block in the open drawer) and
//   fill_drawer success again (the open drawer pushed shut with the held block: the cycle's
//   steady state), each within kPhaseSteps policy steps (one task-graph phase), with no FAULT,
//   no joint beyond its hard range and no torque beyond its limit;
// - saturated random actions (each component -1 or +1, held for a few steps) never fault the
//   controller: contact with the walls, the drawer and the block may push a joint onto its
//   mechanical stop, and the stop (the MJCF range = the YAML hard range) holds it inside.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "family_stack.hpp"
#include "mtrf/host/family/hand_arm_family.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"

namespace mtrf {
namespace {

constexpr int kPhaseSteps = 100;  // config/robots/pincer_arm.yaml rates.task_phase_steps

// Action scales of host_learner/config/families/pincer_arm.yaml (action.*): the script turns a
// wanted opening (absolute, 0..0.8 rad) or joint change into the family's normalized action with
// them.
constexpr double kOpeningMax_rad = 0.8;
constexpr double kOpenFromAction = 0.0;  // action -1 closed .. this open
constexpr std::array<double, 3> kJointStep_rad = {0.04, 0.06, 0.1};  // shoulder, elbow, wrist
// The script's own pace: the site moves at most this far (and turns this much) per policy step.
constexpr double kSiteStep_m = 0.01, kYawStep_rad = 0.05;

// The pincer's description with shoulder, elbow and wrist made kind arm, for the script's IK
// (the shipped robot commands every joint directly).
robot::Description with_arm_for_ik(robot::Description d) {
  for (int j = 0; j < 3; ++j) d.joints[static_cast<std::size_t>(j)].kind = robot::JointKind::arm;
  return d;
}

double wrap(double a) {
  return std::remainder(a, 2.0 * M_PI);
}
float unit(double v) {
  return static_cast<float>(std::clamp(v, -1.0, 1.0));
}

// The family's stack, with the controller's IK on the robot's model for the script.
class PincerStack : public testing::FamilyStack {
 public:
  PincerStack()
      : FamilyStack("pincer_arm", "pincer_arm_cycle"),
        ik_description_(with_arm_for_ik(description())),
        ik_model_(ik_description_.resolve_path(ik_description_.models.kinematics_mjcf),
                  ik_description_),
        ik_(ik_model_, ik_description_) {}
  void step(int task, std::array<float, 4> a) { FamilyStack::step(task, a); }

  // The normalized action that moves the site toward (x, y) at yaw `yaw` and the opening toward
  // `opening`: the site's pose one step along the straight line to the goal (kSiteStep_m,
  // kYawStep_rad; a curved path would run into a wall), solved for joint angles from the measured
  // ones, and the joint change scaled as a whole into the family's per-joint steps.
  std::array<float, 4> toward(std::array<double, 2> xy, double yaw, double opening) {
    const double dx = xy[0] - state().hand_pos_m[0], dy = xy[1] - state().hand_pos_m[1];
    const double shrink = std::max(1.0, std::hypot(dx, dy) / kSiteStep_m);
    const double turn =
        std::clamp(wrap(yaw - state().wrist_rot_x_rad), -kYawStep_rad, kYawStep_rad);
    rt::Pose target;
    target.pos_m = {observation().ee_pos[0] + dx / shrink, observation().ee_pos[1] + dy / shrink,
                    observation().ee_pos[2]};
    double turned[4];
    host::rotate_quat_world(observation().ee_quat, {0.0, 0.0, turn}, turned);
    std::copy(std::begin(turned), std::end(turned), target.quat_wxyz.begin());
    std::vector<double> q(observation().q.begin(), observation().q.end());
    ik_.solve(target, q.data());
    double scale = 1.0;
    for (std::size_t j = 0; j < 3; ++j) {
      scale = std::max(scale, std::abs(q[j] - observation().q[j]) / kJointStep_rad[j]);
    }
    std::array<float, 4> a{unit((kOpenFromAction + 1.0) * opening / kOpeningMax_rad - 1.0)};
    for (std::size_t j = 0; j < 3; ++j) {
      a[j + 1] = unit((q[j] - observation().q[j]) / (scale * kJointStep_rad[j]));
    }
    return a;
  }
  double distance_to(std::array<double, 2> xy) const {
    return std::hypot(xy[0] - state().hand_pos_m[0], xy[1] - state().hand_pos_m[1]);
  }

 private:
  robot::Description ik_description_;
  rt::MjcfModel ik_model_;
  rt::Kinematics ik_;
};

// One leg of the script: where the site, its yaw and the opening should go (recomputed from the
// state every step, so a block that moves is followed), and when the leg is done.
struct Leg {
  std::function<std::array<double, 4>(const host::TaskState&)> goal;  // x, y, yaw, opening
  int squeeze_steps = 0;  // > 0: done after this many steps (closing on something), else on arrival
  bool via = false;       // a way point on the route: passed within 1.5 cm (else 4 mm) and 0.1 rad
};

// Runs `legs` for `task` until the family's success(task) holds; returns the policy steps used
// (kPhaseSteps + 1 if it never held).
int run_phase(PincerStack& stack, int task, const std::vector<Leg>& legs) {
  std::size_t leg = 0;
  int in_leg = 0;
  for (int k = 1; k <= kPhaseSteps; ++k) {
    const auto g = legs[leg].goal(stack.state());
    stack.step(task, stack.toward({g[0], g[1]}, g[2], g[3]));
    ++in_leg;
    if (stack.family().success(task, stack.state())) return k;
    const auto& s = stack.state();
    // A pincer closing on something (goal opening 0) stops on it: only its place counts.
    const Leg& l = legs[leg];
    const bool arrived = stack.distance_to({g[0], g[1]}) < (l.via ? 0.015 : 0.004) &&
                         std::abs(wrap(g[2] - s.wrist_rot_x_rad)) < (l.via ? 0.1 : 0.03) &&
                         (g[3] <= 0.0 || std::abs(g[3] - s.hand_q_rad[0]) < (l.via ? 0.1 : 0.03));
    const bool done = l.squeeze_steps > 0 ? in_leg >= l.squeeze_steps : arrived;
    if (done && leg + 1 < legs.size()) {
      if (std::getenv("MTRF_PINCER_TRACE") != nullptr) {
        std::cout << "leg " << leg << " done after " << in_leg << " steps\n";
      }
      ++leg;
      in_leg = 0;
    }
  }
  return kPhaseSteps + 1;
}

// Pincer site for a grasp of a 4 cm object at `xy` pointing along `yaw`: the family's grasp point
// (grasp_offset_m = 0.015 ahead of the site, host_learner/config/families/pincer_arm.yaml) on it.
std::array<double, 4> site_for(std::array<double, 2> xy, double yaw, double back_m,
                               double opening) {
  const double r = 0.015 + back_m;
  return {xy[0] - r * std::cos(yaw), xy[1] - r * std::sin(yaw), yaw, opening};
}
std::function<std::array<double, 4>(const host::TaskState&)> fixed(double x, double y, double yaw,
                                                                   double opening) {
  return [=](const host::TaskState&) { return std::array<double, 4>{x, y, yaw, opening}; };
}

constexpr double kOpen = 0.6, kClosed = 0.0;  // rad; the controller clamps 0 to its soft range
constexpr double kAjar = 0.45;  // rad: tips 0.05 m off the axis, inside the drawer (0.075 m)

// The drawer (models/scenes/pincer_arm_drawer.xml; host_learner/config/families/pincer_arm.yaml
// drawer.*): frame u along kDrawerYaw (toward its back), v to its left, origin the closed
// interior's centre; it opens along -u. The knob is at (u, v) = (-0.12, -0.08).
constexpr double kDrawerYaw = 0.5;
constexpr std::array<double, 2> kDrawerClosed = {0.33, -0.06};
constexpr double kKnobU = -0.12, kKnobV = -0.08;
// World xy of the drawer-frame point (u, v) with the drawer `open` metres open.
std::array<double, 2> drawer_xy(double u, double v, double open) {
  const double c = std::cos(kDrawerYaw), s = std::sin(kDrawerYaw);
  return {kDrawerClosed[0] + (u - open) * c - v * s, kDrawerClosed[1] + (u - open) * s + v * c};
}
// A goal at drawer-frame (u, v), the pincer pointing into the drawer (along +u).
std::function<std::array<double, 4>(const host::TaskState&)> in_drawer(double u, double v,
                                                                       double opening) {
  return [=](const host::TaskState& s) {
    const auto xy = drawer_xy(u, v, s.drawer_open_m);
    return std::array<double, 4>{xy[0], xy[1], kDrawerYaw, opening};
  };
}

// Every pose below is inside the arm's soft joint ranges on its home (elbow-positive) IK branch,
// with >= 0.14 rad to spare on the way round the drawer's left wall and >= 0.26 rad at the drawer
// (its place and angle were chosen for that: docs/models.md "Scenes").
TEST(PincerCycle, ScriptedHostReachesEverySuccessInOrderWithinAPhaseEach) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  host::TaskFamily& f = stack.family();
  const int grasp = f.task_index("grasp"), fill = f.task_index("fill_drawer"),
            pull = f.task_index("pull_open");
  auto block = [](const host::TaskState& s) {
    return std::array<double, 2>{s.obj_pos_m[0], s.obj_pos_m[1]};
  };
  // The block at its start (0.12, 0.28): approach it radially (pointing away from the base),
  // from 6 cm behind with the pincer open, then close on it.
  auto radial = [&](const host::TaskState& s) {
    return std::atan2(s.obj_pos_m[1], s.obj_pos_m[0]);
  };
  const std::vector<Leg> grasp_from_table = {
      {[&](const host::TaskState& s) { return site_for(block(s), radial(s), 0.06, kOpen); }},
      {[&](const host::TaskState& s) { return site_for(block(s), radial(s), 0.0, kOpen); }},
      {[&](const host::TaskState& s) { return site_for(block(s), radial(s), 0.0, kClosed); }, 30}};
  // Carry it round the drawer's left wall (its front end at (u, v) = (-0.07, 0.08)) to the mouth
  // and in along +u to the closed interior's centre.
  const std::vector<Leg> fill_closed_drawer = {
      {fixed(0.20, 0.10, 0.7, kClosed), 0, true},
      {[&](const host::TaskState& s) {
         const auto xy = drawer_xy(-0.11, 0.10, s.drawer_open_m);
         return std::array<double, 4>{xy[0], xy[1], 1.0, kClosed};
       },
       0, true},
      {in_drawer(-0.14, 0.0, kClosed), 0, true},
      {in_drawer(-0.015, 0.0, kClosed)}};
  // Let go, back out of the mouth, grasp the knob (its post passes between the fingers) and pull
  // it along -u until the drawer is open.
  auto knob_site = [](double back_m, double opening) {
    return [=](const host::TaskState& s) {
      const auto xy = drawer_xy(kKnobU - 0.015 - back_m, kKnobV, s.drawer_open_m);
      return std::array<double, 4>{xy[0], xy[1], kDrawerYaw, opening};
    };
  };
  const std::vector<Leg> pull_by_the_knob = {
      {in_drawer(-0.015, 0.0, kAjar), 4},
      {in_drawer(-0.175, 0.0, kAjar), 0, true},
      {in_drawer(-0.175, kKnobV, kOpen)},
      {knob_site(0.0, kOpen)},
      {knob_site(0.0, kClosed), 8},
      // Closing pushes the pincer back until the knob sits near the fingertips (the fingers
      // close to a V), so pull by distance, not to where the knob would be: 3 cm ahead of the
      // site along -u, every step, until the drawer is open.
      {[&](const host::TaskState& s) {
        return std::array<double, 4>{s.hand_pos_m[0] - 0.03 * std::cos(kDrawerYaw),
                                     s.hand_pos_m[1] - 0.03 * std::sin(kDrawerYaw), kDrawerYaw,
                                     kClosed};
      }}};
  // Let go of the knob, back off behind it, into the open drawer's mouth and grasp the block where
  // the back wall left it.
  const std::vector<Leg> grasp_in_open_drawer = {
      {knob_site(0.0, kOpen), 4},
      {knob_site(0.04, kOpen)},
      {in_drawer(kKnobU - 0.055, 0.0, kAjar), 0, true},
      {[&](const host::TaskState& s) { return site_for(block(s), kDrawerYaw, 0.06, kAjar); }},
      {[&](const host::TaskState& s) { return site_for(block(s), kDrawerYaw, 0.0, kAjar); }},
      {[&](const host::TaskState& s) { return site_for(block(s), kDrawerYaw, 0.0, kClosed); }, 30}};
  // The drawer open, the block held inside it: push the block against the back wall and the
  // drawer shut with it.
  const std::vector<Leg> fill_open_drawer = {{[&](const host::TaskState&) {
    const auto xy = drawer_xy(0.035, 0.0, 0.0);
    return std::array<double, 4>{xy[0], xy[1], kDrawerYaw, kClosed};
  }}};

  struct Phase {
    int task;
    const std::vector<Leg>* legs;
    const char* what;
  };
  const std::vector<Phase> phases = {{grasp, &grasp_from_table, "grasp (block on the table)"},
                                     {fill, &fill_closed_drawer, "fill_drawer"},
                                     {pull, &pull_by_the_knob, "pull_open"},
                                     {grasp, &grasp_in_open_drawer, "grasp (block in the drawer)"},
                                     {fill, &fill_open_drawer, "fill_drawer (pushed shut)"}};
  try {
    for (const Phase& p : phases) {
      const int used = run_phase(stack, p.task, *p.legs);
      std::cout << p.what << ": success after " << used << " policy steps (total " << stack.steps()
                << ")\n";
      ASSERT_LE(used, kPhaseSteps) << p.what << " not reached within one phase";
    }
  } catch (const host::RobotError& e) {
    FAIL() << "at step " << stack.steps() << ": " << e.what();
  }
  for (const auto& e : stack.monitor().events) std::cout << "event: " << e << '\n';
  EXPECT_EQ(stack.monitor().worst_position_excess_rad, 0.0) << stack.monitor().worst_joint;
  EXPECT_EQ(stack.monitor().worst_torque_excess_Nm, 0.0) << stack.monitor().worst_joint;
}

TEST(PincerSafety, SaturatedRandomActionsNeverFault) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  stack.expect_saturated_random_actions_never_fault(1500);
}

// The fault of the training run, made on purpose: the pincer closed (target clamped to the soft
// minimum 0.02 rad) and pushed sideways, its right finger's outer face against the drawer's knob
// (the knob's +v face at v = -0.06 m; the drawer slides along u only, so it does not give), so
// the contact drives the opening onto its 0 rad stop (= the YAML hard minimum) for 40 policy
// steps. Before the stops were made stiff (models/pincer_arm/robot.xml) a finger pressed so against
// the drawer's side wall read below 0: position_hard_limit FAULT on joint 'pincer'. The wall is
// part of the fence now, which the pincer passes over (models/scenes/pincer_arm_drawer.xml); the
// knob is the stiffest contact left to it.
TEST(PincerSafety, FingerPressedClosedAgainstTheKnobStaysInsideItsStop) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  const int pull = stack.family().task_index("pull_open");
  try {
    // Closed, pointing along the drawer's axis (+u), the site beside the knob at its u.
    for (const auto& xy : {std::array<double, 2>{0.20, 0.0}, drawer_xy(-0.12, -0.02, 0.0)}) {
      for (int k = 0; k < 40 && stack.distance_to(xy) > 0.004; ++k) {
        stack.step(pull, stack.toward(xy, kDrawerYaw, 0.0));
      }
    }
    // Press the right finger against the knob: full pace to the right of the pincer (-v).
    for (int k = 0; k < 40; ++k) {
      const auto& s = stack.state();
      const std::array<double, 2> right = {s.hand_pos_m[0] + 0.05 * std::sin(kDrawerYaw),
                                           s.hand_pos_m[1] - 0.05 * std::cos(kDrawerYaw)};
      stack.step(pull, stack.toward(right, kDrawerYaw, 0.0));
    }
  } catch (const host::RobotError& e) {
    ADD_FAILURE() << "at step " << stack.steps() << ": " << e.what();
  }
  for (const auto& e : stack.monitor().events) {
    if (e.find("soft_limit") == std::string::npos) std::cout << "event: " << e << '\n';
  }
  EXPECT_EQ(stack.monitor().worst_position_excess_rad, 0.0) << stack.monitor().worst_joint;
  const auto& s = stack.state();
  const double c = std::cos(kDrawerYaw), sn = std::sin(kDrawerYaw);
  std::cout << "pincer opening nearest to its stop: " << stack.monitor().nearest_limit_of(3)
            << " rad; site v in the drawer (the knob's face at -0.06) "
            << -sn * (s.hand_pos_m[0] - kDrawerClosed[0]) + c * (s.hand_pos_m[1] - kDrawerClosed[1])
            << " m\n";
}

}  // namespace
}  // namespace mtrf
