// The gates of the paper's 2D pincer (config/robots/pincer.yaml, models/scenes/pincer_drawer.xml,
// host_learner/config/families/pincer.yaml), on the real stack: sim_bridge + rt_controller as
// processes, lockstep, over UDP multicast inside scripts/netns-run, the host side through the
// family's own definitions (TaskFamily::state() reads every observation, success() judges it,
// every command is TaskFamily::action() of a 3-D action in [-1, 1]).
//
// Behaviours:
// - a scripted host completes grasp -> fill_drawer -> pull_open -> grasp -> fill_drawer (the
//   cycle, and the open drawer pushed shut with the held puck), each within one task-graph phase
//   (kPhaseSteps policy steps), with no FAULT, no joint beyond its hard range and no torque
//   beyond its limit;
// - a random action's step moves the grasp point as commanded within its own policy step: the
//   measured displacement correlates >= 0.8 with the commanded step on each axis, and the
//   regression slope (displacement per commanded metre) is within [0.9, 1.05];
// - a puck left against any wall, in any corner or beside the drawer is taken again from behind
//   within one grasp phase;
// - saturated random actions (each component -1 or +1, held for 3 steps) never fault the
//   controller and keep every joint inside its hard range.

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "family_stack.hpp"

namespace mtrf {
namespace {

using Xy = std::array<double, 2>;

constexpr int kPhaseSteps = 100;  // config/robots/pincer.yaml rates.task_phase_steps
// host_learner/config/families/pincer.yaml: the step per policy step and the opening's range.
constexpr double kStep_m = 0.015, kOpeningMax_rad = 0.8;
constexpr double kReach[2][2] = {{-0.2, 0.25}, {-0.2, 0.2}};  // reach_x_m, reach_y_m
constexpr double kOpen = 0.8, kClosed = 0.0;
// The drawer (pincer.yaml drawer.*): the closed interior's centre and the handle post, closed.
constexpr Xy kInterior = {0.125, 0.13};
constexpr Xy kHandle = {0.245, 0.062};

float unit(double v) {
  return static_cast<float>(std::clamp(v, -1.0, 1.0));
}

// The family's stack, with the script's helpers for the gantry.
class PincerStack : public testing::FamilyStack {
 public:
  PincerStack() : FamilyStack("pincer", "pincer") {}
  void step(int task, std::array<float, 3> a) { FamilyStack::step(task, a); }
  // The action that moves the grasp point toward `xy` (at most one step along each axis) and the
  // jaws toward `opening`.
  std::array<float, 3> toward(Xy xy, double opening) const {
    return {unit((xy[0] - grasp()[0]) / kStep_m), unit((xy[1] - grasp()[1]) / kStep_m),
            unit(2.0 * opening / kOpeningMax_rad - 1.0)};
  }
  Xy grasp() const { return {state().hand_pos_m[0], state().hand_pos_m[1]}; }
};

// One leg of the script: where the grasp point and the opening should go (recomputed from the
// state every step, so a puck that moves is followed), and when the leg is done.
struct Leg {
  std::function<Xy(const host::TaskState&)> goal;
  double opening_rad;
  int hold_steps = 0;  // > 0: done after this many steps (closing on something), else on arrival
  double within_m = 0.003;  // arrival: the grasp point this close to the goal
};

// Runs `legs` for `task` until the family's success(task) holds; returns the policy steps used
// (kPhaseSteps + 1 if it never held).
int run_phase(PincerStack& stack, int task, const std::vector<Leg>& legs) {
  std::size_t leg = 0;
  int in_leg = 0;
  for (int k = 1; k <= kPhaseSteps; ++k) {
    const Leg& l = legs[leg];
    const Xy goal = l.goal(stack.state());
    stack.step(task, stack.toward(goal, l.opening_rad));
    ++in_leg;
    if (stack.family().success(task, stack.state())) return k;
    const Xy g = stack.grasp();
    const bool arrived = std::hypot(goal[0] - g[0], goal[1] - g[1]) < l.within_m;
    if ((l.hold_steps > 0 ? in_leg >= l.hold_steps : arrived) && leg + 1 < legs.size()) {
      ++leg;
      in_leg = 0;
    }
  }
  return kPhaseSteps + 1;
}

std::function<Xy(const host::TaskState&)> fixed(Xy xy) {
  return [=](const host::TaskState&) { return xy; };
}
// A point `back_m` behind (toward -y of) the puck.
std::function<Xy(const host::TaskState&)> behind_puck(double back_m) {
  return [=](const host::TaskState& s) { return Xy{s.obj_pos_m[0], s.obj_pos_m[1] - back_m}; };
}
// The handle post where the drawer is now, `back_m` behind it.
std::function<Xy(const host::TaskState&)> at_handle(double back_m) {
  return [=](const host::TaskState& s) {
    return Xy{kHandle[0], kHandle[1] - s.drawer_open_m - back_m};
  };
}

TEST(PincerCycle, ScriptedHostCompletesEveryTaskOfTheCycleWithinAPhaseEach) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  host::TaskFamily& f = stack.family();
  const int grasp = f.task_index("grasp"), fill = f.task_index("fill_drawer"),
            pull = f.task_index("pull_open");
  // The puck on the table: come up behind it open, take it between the jaws, close.
  const std::vector<Leg> grasp_puck = {{behind_puck(0.05), kOpen, 0, 0.01},
                                       {behind_puck(0.0), kOpen},
                                       {behind_puck(0.0), kClosed, 20}};
  // Held: in front of the drawer's mouth, then straight in to the closed interior's centre.
  const std::vector<Leg> fill_closed = {{fixed({kInterior[0], 0.03}), kClosed, 0, 0.01},
                                        {fixed({kInterior[0], kInterior[1] + 0.005}), kClosed}};
  // Let go, back out of the drawer, come up behind the handle post, close on it, pull.
  const std::vector<Leg> pull_handle = {{fixed({kInterior[0], kInterior[1]}), kOpen, 4},
                                        {fixed({kInterior[0], 0.0}), kOpen, 0, 0.01},
                                        {at_handle(0.05), kOpen, 0, 0.01},
                                        {at_handle(0.0), kOpen},
                                        {at_handle(0.0), kClosed, 5},
                                        {[](const host::TaskState& s) {
                                           return Xy{s.hand_pos_m[0], s.hand_pos_m[1] - 0.03};
                                         },
                                         kClosed}};
  // Let go of the handle, back off, come up behind the puck in the open drawer, grasp it.
  // (Round the post: straight back from it, then across behind the puck.)
  const std::vector<Leg> grasp_in_drawer = {{at_handle(0.0), kOpen, 4},
                                            {at_handle(0.07), kOpen, 0, 0.01},
                                            {[](const host::TaskState& s) {
                                               return Xy{s.obj_pos_m[0], s.hand_pos_m[1]};
                                             },
                                             kOpen, 0, 0.01},
                                            {behind_puck(0.06), kOpen, 0, 0.01},
                                            {behind_puck(0.0), kOpen},
                                            {behind_puck(0.0), kClosed, 20}};
  // Held in the open drawer: push the puck against the back wall and the drawer shut with it
  // (the puck held 5 mm behind the grasp point touches the closed back wall, 0.045 m behind the
  // interior's centre, at 0.02 m behind it).
  const std::vector<Leg> fill_open = {{fixed({kInterior[0], kInterior[1] + 0.025}), kClosed}};

  struct Phase {
    int task;
    const std::vector<Leg>* legs;
    const char* what;
  };
  const std::vector<Phase> phases = {{grasp, &grasp_puck, "grasp (puck on the table)"},
                                     {fill, &fill_closed, "fill_drawer (carried in)"},
                                     {pull, &pull_handle, "pull_open"},
                                     {grasp, &grasp_in_drawer, "grasp (puck in the open drawer)"},
                                     {fill, &fill_open, "fill_drawer (pushed shut)"}};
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

// Reset-free, the puck ends wherever the tasks leave it. A scripted host takes it, carries it
// against each wall and into each corner of the arena, and beside the drawer (pressing it 5 mm
// past where the wall stops it), lets go, backs off, and takes it again from behind, within one
// grasp phase each time: no resting place of the puck is out of the jaws' reach.
TEST(PincerCycle, APuckLeftAgainstAnyWallOrInAnyCornerIsTakenAgainFromBehind) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  const int grasp = stack.family().task_index("grasp");
  // Centres of the puck against the walls (models/scenes/pincer_drawer.xml: inner faces at
  // |x| = 0.2, y = 0.2 and y = -0.15; the drawer's left side wall's outer face at x = 0.055;
  // puck radius 0.025), each 5 mm past the wall: the carry presses it on.
  struct Spot {
    Xy at;
    const char* what;
  };
  // In an order whose carries (straight lines) pass clear of the drawer.
  const Spot spots[] = {{{0.0, -0.13}, "the front wall"},
                        {{0.18, -0.13}, "the front right corner"},
                        {{0.18, 0.0}, "the right wall"},
                        {{-0.18, -0.13}, "the front left corner"},
                        {{-0.18, 0.0}, "the left wall"},
                        {{-0.18, 0.18}, "the back left corner"},
                        {{-0.06, 0.18}, "the back wall"},
                        {{0.035, 0.15}, "the drawer's left side wall"}};
  // Take the puck from behind (the grasp of the cycle above, started farther back so that a
  // gripper ahead of or beside the puck goes round it: first level with the point 6 cm behind
  // it, then to that point).
  const std::vector<Leg> take = {{[](const host::TaskState& s) {
                                    return Xy{s.hand_pos_m[0], s.obj_pos_m[1] - 0.06};
                                  },
                                  kOpen, 0, 0.01},
                                 {behind_puck(0.06), kOpen, 0, 0.01},
                                 {behind_puck(0.0), kOpen},
                                 {behind_puck(0.0), kClosed, 20}};
  try {
    ASSERT_LE(run_phase(stack, grasp, take), kPhaseSteps) << "the first grasp";
    for (const Spot& spot : spots) {
      // Carry it there (held), let go, back straight off 6 cm, then go 12 cm aside (toward the
      // arena's middle) and up level with it: the grasp below starts beside the puck, as after
      // a push, not with the puck already between the open jaws.
      const auto aside_x = [](const host::TaskState& s) {
        return s.obj_pos_m[0] > 0.0 ? s.obj_pos_m[0] - 0.12 : s.obj_pos_m[0] + 0.12;
      };
      const std::vector<Leg> leave = {
          {fixed(spot.at), kClosed, 40},
          {fixed(spot.at), kOpen, 4},
          {[](const host::TaskState& s) { return Xy{s.obj_pos_m[0], s.obj_pos_m[1] - 0.06}; },
           kOpen, 15},
          {[&](const host::TaskState& s) { return Xy{aside_x(s), s.obj_pos_m[1] - 0.06}; }, kOpen,
           15},
          {[&](const host::TaskState& s) { return Xy{aside_x(s), s.obj_pos_m[1]}; }, kOpen, 15}};
      for (const Leg& l : leave) {
        for (int k = 0; k < l.hold_steps; ++k) {
          stack.step(grasp, stack.toward(l.goal(stack.state()), l.opening_rad));
        }
      }
      const Xy puck = {stack.state().obj_pos_m[0], stack.state().obj_pos_m[1]};
      EXPECT_FALSE(stack.family().success(grasp, stack.state())) << spot.what << ": let go";
      EXPECT_LT(std::hypot(puck[0] - spot.at[0], puck[1] - spot.at[1]), 0.02)
          << spot.what << ": the puck was left at (" << puck[0] << ", " << puck[1] << ")";
      const int used = run_phase(stack, grasp, take);
      std::cout << spot.what << ": the puck left at (" << puck[0] << ", " << puck[1]
                << "), taken again after " << used << " policy steps\n";
      EXPECT_LE(used, kPhaseSteps) << spot.what << ": not taken again within one phase";
    }
  } catch (const host::RobotError& e) {
    FAIL() << "at step " << stack.steps() << ": " << e.what();
  }
  EXPECT_EQ(stack.monitor().worst_position_excess_rad, 0.0) << stack.monitor().worst_joint;
  EXPECT_EQ(stack.monitor().worst_torque_excess_Nm, 0.0) << stack.monitor().worst_joint;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(PincerMotion, ARandomActionsStepHappensWithinItsOwnPolicyStep) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(-1.0F, 1.0F);
  std::array<std::vector<double>, 2> commanded, moved;
  const int kSteps = 600;
  try {
    for (int k = 0; k < kSteps; ++k) {
      const Xy from = stack.grasp();
      const std::array<float, 3> a = {uniform(rng), uniform(rng), uniform(rng)};
      stack.step(k % 3, a);
      for (std::size_t i = 0; i < 2; ++i) {
        // The commanded step as the family clamps it into the reach (pincer.yaml reach_*_m).
        const double target = std::clamp(from[i] + kStep_m * a[i], kReach[i][0], kReach[i][1]);
        commanded[i].push_back(target - from[i]);
        moved[i].push_back(stack.grasp()[i] - from[i]);
      }
    }
  } catch (const host::RobotError& e) {
    FAIL() << "at step " << stack.steps() << ": " << e.what();
  }
  for (std::size_t i = 0; i < 2; ++i) {
    double sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < commanded[i].size(); ++k) {
      sxy += commanded[i][k] * moved[i][k];
      sxx += commanded[i][k] * commanded[i][k];
    }
    const double r = correlation(commanded[i], moved[i]), slope = sxy / sxx;
    std::cout << (i == 0 ? "x" : "y") << ": correlation " << r << ", slope " << slope << '\n';
    EXPECT_GE(r, 0.8) << "axis " << i;
    EXPECT_GE(slope, 0.9) << "axis " << i;
    EXPECT_LE(slope, 1.05) << "axis " << i;
  }
}

TEST(PincerSafety, SaturatedRandomActionsNeverFault) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  PincerStack stack;
  stack.start();
  stack.expect_saturated_random_actions_never_fault(1500);
}

}  // namespace
}  // namespace mtrf
