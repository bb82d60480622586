// Specification of the pincer-drawer family (host_learner/src/host/family/pincer_arm_family.cpp)
// with the shipped constants (host_learner/config/families/pincer_arm.yaml): rewards and success at
// hand-picked states against hand-computed numbers, the cyclic selection function, the state,
// feature and 4-D action mapping, and the YAML's error reports.
#include "mtrf/host/family/pincer_arm_family.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mtrf/host/family/hand_arm_family.hpp"
#include "mtrf/robot_description/loader.hpp"

namespace mtrf::host {
namespace {

using ::testing::HasSubstr;

const std::string kConfigDir = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families";

// The drawer of pincer.yaml (drawer.*): closed interior centre (0.33, -0.06), axis u at 0.5 rad,
// opening along -u. World xy of the drawer-frame point (u, v) with the drawer `open` m open.
std::array<double, 2> drawer_xy(double u, double v, double open = 0.0) {
  const double c = std::cos(0.5), s = std::sin(0.5);
  return {0.33 + (u - open) * c - v * s, -0.06 + (u - open) * s + v * c};
}

class PincerArmFamilyTest : public ::testing::Test {
 protected:
  void SetUp() override { family_ = make_family("pincer_arm", kConfigDir); }
  int task(const char* name) const { return family_->task_index(name); }

  static TaskState at(std::array<double, 2> block, std::array<double, 2> hand, double opening,
                      double drawer_open, std::string prev = "") {
    TaskState s;
    s.obj_pos_m = {block[0], block[1], 0.02};
    s.hand_pos_m = {hand[0], hand[1], 0.045};
    s.hand_q_rad = {opening};
    s.drawer_open_m = drawer_open;
    s.prev_task = std::move(prev);
    return s;
  }

  std::unique_ptr<TaskFamily> family_;
};

TEST_F(PincerArmFamilyTest, ThreeTasksInACycleWithFillDrawerForward) {
  EXPECT_EQ(family_->graph().tasks(),
            (std::vector<std::string>{"grasp", "fill_drawer", "pull_open"}));
  EXPECT_EQ(family_->forward_task(), task("fill_drawer"));
  for (int t = 0; t < 3; ++t) EXPECT_FALSE(family_->is_perturbation(t));
  EXPECT_EQ(family_->obs_dim(), 18);
  EXPECT_EQ(family_->act_dim(), 4);
  EXPECT_EQ(family_->robot_file(), "config/robots/pincer_arm.yaml");
  EXPECT_EQ(family_->scene_file(), "models/scenes/pincer_arm_drawer.xml");
  EXPECT_TRUE(family_->graph().has_edge(task("grasp"), task("fill_drawer")));
  EXPECT_TRUE(family_->graph().has_edge(task("fill_drawer"), task("pull_open")));
  EXPECT_TRUE(family_->graph().has_edge(task("pull_open"), task("grasp")));
}

TEST_F(PincerArmFamilyTest, GraspRewardsReachArrivingOpenAndClosingOnTheBlock) {
  // pincer.yaml: reach 10 /m, alignment off, 5 /rad for the opening below approach_opening
  // 0.8 rad (paid within 0.015 m, charged from 0.045 m on, linear between), bonus 10. Pincer
  // pointing +x (yaw 0), the grasp point 0.015 m ahead of the site on the block, closed to
  // 0.2 rad: -5 * (0.2 - 0.8) + 10.
  const TaskState held = at({0.1, 0.2}, {0.085, 0.2}, 0.2, 0);
  EXPECT_NEAR(family_->reward(task("grasp"), held), 13.0, 1e-12);
  EXPECT_TRUE(family_->success(task("grasp"), held));
  // Site on the block centre: the grasp point 1.5 cm beyond it, not within 1.5 cm: no success.
  EXPECT_FALSE(family_->success(task("grasp"), at({0.1, 0.2}, {0.1, 0.2}, 0.2, 0)));
  EXPECT_TRUE(family_->success(task("grasp"), at({0.1, 0.2}, {0.09, 0.2}, 0.2, 0)));
  // Grasp point 5 cm short at 0.4 rad: -10 * 0.05 - 5 * (0.8 - 0.4) for arriving less than open.
  const TaskState away = at({0.1, 0.2}, {0.035, 0.2}, 0.4, 0);
  EXPECT_NEAR(family_->reward(task("grasp"), away), -2.5, 1e-12);
  // 2.25 cm short (1.5 close_near_m), half-way on the ramp: -10 * 0.0225 + 0.5 * 5 * 0.4.
  EXPECT_NEAR(family_->reward(task("grasp"), at({0.1, 0.2}, {0.0625, 0.2}, 0.4, 0)), 0.775, 1e-12);
  EXPECT_FALSE(family_->success(task("grasp"), away));
  // Arriving wide open costs nothing beyond the distance: 3 cm beside the axis at 0.8 rad.
  EXPECT_NEAR(family_->reward(task("grasp"), at({0.1, 0.2}, {0.085, 0.17}, 0.8, 0)), -0.3, 1e-12);
  // At the block, wide open: entering the near zone open costs nothing; no success.
  EXPECT_NEAR(family_->reward(task("grasp"), at({0.1, 0.2}, {0.085, 0.2}, 0.8, 0)), 0.0, 1e-12);
  EXPECT_FALSE(family_->success(task("grasp"), at({0.1, 0.2}, {0.085, 0.2}, 0.8, 0)));
  // Closing there pays at once, before the success threshold (0.3 rad): 0.4 rad gives +2.0.
  EXPECT_NEAR(family_->reward(task("grasp"), at({0.1, 0.2}, {0.085, 0.2}, 0.4, 0)), 2.0, 1e-12);
}

TEST_F(PincerArmFamilyTest, GraspPointFollowsThePincerYaw) {
  // Pincer pointing +y (yaw pi/2): the grasp point is 0.015 m in +y of the site.
  TaskState s = at({0.1, 0.2}, {0.1, 0.185}, 0.2, 0);
  s.wrist_rot_x_rad = M_PI / 2;
  EXPECT_NEAR(family_->reward(task("grasp"), s), 13.0, 1e-12);
  EXPECT_TRUE(family_->success(task("grasp"), s));
  s.wrist_rot_x_rad = 0;  // pointing +x: grasp point (0.115, 0.185), the block 1.5 cm across
  EXPECT_FALSE(family_->success(task("grasp"), s));
}

TEST_F(PincerArmFamilyTest, FillDrawerWantsTheBlockInTheClosedDrawer) {
  const TaskState done = at({0.33, -0.06}, {0.2, -0.20}, 0.2, 0.0);
  EXPECT_NEAR(family_->reward(task("fill_drawer"), done), 10.0, 1e-12);
  EXPECT_TRUE(family_->success(task("fill_drawer"), done));
  // Against the back wall (u = 0.04 m: the interior is 0.12 m deep, the block 0.04 m): inside.
  EXPECT_TRUE(family_->success(task("fill_drawer"), at(drawer_xy(0.04, 0.0), {0, 0}, 0.2, 0.005)));
  // Block 0.1 m short along the drawer's axis, drawer 5 cm open: -10 * 0.1 - 10 * 0.05.
  const TaskState open = at(drawer_xy(-0.1, 0.0), {0.1, -0.20}, 0.2, 0.05);
  EXPECT_NEAR(family_->reward(task("fill_drawer"), open), -1.5, 1e-12);
  EXPECT_FALSE(family_->success(task("fill_drawer"), open));
  // Block inside but the drawer 2 cm open (> 1 cm tolerance).
  EXPECT_FALSE(family_->success(task("fill_drawer"), at({0.33, -0.06}, {0, 0}, 0.2, 0.02)));
}

// The block's way in (tasks.fill_drawer lane_half_width_m 0.05, mouth_margin_m 0.04: the mouth
// point M at u = -0.06 - 0.04 = -0.1 m in the drawer frame where the drawer is now).
TEST_F(PincerArmFamilyTest, FillDrawerPaysTheBlocksWayRoundTheDrawersFrontNotThroughItsWall) {
  const auto fill = [&](std::array<double, 2> block, double open) {
    return family_->reward(task("fill_drawer"), at(block, {0, 0}, 0.2, open));
  };
  // Beside the left wall (u 0, v 0.1; 0.1 m from the interior in a straight line): back to M's
  // line (0.1), across to M (0.1), in to the centre (0.1).
  EXPECT_NEAR(fill(drawer_xy(0.0, 0.1), 0.0), -3.0, 1e-12);
  // Beside the right wall the same way round.
  EXPECT_NEAR(fill(drawer_xy(0.03, -0.12), 0.0), -10.0 * (0.13 + 0.12 + 0.1), 1e-12);
  // In front of the mouth, off the lane: to M, then in.
  EXPECT_NEAR(fill(drawer_xy(-0.2, 0.1), 0.0), -10.0 * (std::hypot(0.1, 0.1) + 0.1), 1e-12);
  // In the lane: straight to the centre.
  EXPECT_NEAR(fill(drawer_xy(-0.08, 0.03), 0.0), -10.0 * std::hypot(0.08, 0.03), 1e-12);
  // The drawer 5 cm open: the lane and M move with it, the way ends in the closed drawer.
  EXPECT_NEAR(fill(drawer_xy(0.0, 0.1, 0.05), 0.05), -10.0 * (0.1 + 0.1 + 0.15) - 0.5, 1e-12);
  // Inside the open drawer by its left wall (v 0.053, off the lane but in the interior): straight
  // to the closed drawer's centre, not out through the mouth and in again.
  const auto by_the_wall = drawer_xy(0.04, 0.053, 0.08);
  EXPECT_NEAR(fill(by_the_wall, 0.08),
              -10.0 * std::hypot(by_the_wall[0] - 0.33, by_the_wall[1] + 0.06) - 0.8, 1e-12);
  // Moving round the front corner pays at every step: M's line, then M, then the lane.
  EXPECT_LT(fill(drawer_xy(0.0, 0.1), 0.0), fill(drawer_xy(-0.09, 0.1), 0.0));
  EXPECT_LT(fill(drawer_xy(-0.11, 0.1), 0.0), fill(drawer_xy(-0.11, 0.02), 0.0));
  EXPECT_LT(fill(drawer_xy(-0.11, 0.02), 0.0), fill(drawer_xy(-0.05, 0.02), 0.0));
}

TEST_F(PincerArmFamilyTest, PullOpenRewardsTheOpeningAndReachingTheHandle) {
  // Hand on the knob handle ((u, v) = (-0.12, -0.08) in the drawer frame, moved 0.13 m along
  // -u), 13 cm open: 50 * 0.13 + 10.
  const TaskState open = at({0.2, 0.2}, drawer_xy(-0.12, -0.08, 0.13), 0.2, 0.13);
  EXPECT_NEAR(family_->reward(task("pull_open"), open), 16.5, 1e-12);
  EXPECT_TRUE(family_->success(task("pull_open"), open));
  // Closed drawer, hand 0.1 m in front of the handle (along -u).
  const TaskState closed = at({0.2, 0.2}, drawer_xy(-0.22, -0.08), 0.2, 0.0);
  EXPECT_NEAR(family_->reward(task("pull_open"), closed), -1.0, 1e-12);
  EXPECT_FALSE(family_->success(task("pull_open"), closed));
}

TEST_F(PincerArmFamilyTest, SelectionFollowsTheCycleAndRepeatsOnFailure) {
  EXPECT_EQ(family_->select(at({0.1, 0.2}, {0.085, 0.2}, 0.2, 0, "grasp")), task("fill_drawer"));
  EXPECT_EQ(family_->select(at({0.1, 0.2}, {0.3, 0.2}, 0.2, 0, "grasp")), task("grasp"));
  // A failed grasp that pushed the block into the closed drawer: fill_drawer (close it on it).
  EXPECT_EQ(family_->select(at(drawer_xy(-0.03, -0.05), {0, 0}, 0.8, 0, "grasp")),
            task("fill_drawer"));
  EXPECT_EQ(family_->select(at({0.33, -0.06}, {0, 0}, 0.2, 0, "fill_drawer")), task("pull_open"));
  // Block in the half-open drawer (at its interior centre, 0.05 m along -u): push it in and close.
  EXPECT_EQ(family_->select(at(drawer_xy(0.0, 0.0, 0.05), {0, 0}, 0.4, 0.05, "fill_drawer")),
            task("fill_drawer"));
  // 0.08 m along -u from the closed interior's centre (its mouth is at 0.06 m), not held: out of
  // the drawer, grasp it again.
  EXPECT_EQ(family_->select(at(drawer_xy(-0.08, 0.0), {0, 0}, 0.4, 0.0, "fill_drawer")),
            task("grasp"));
  // Block dropped on the way, neither held nor in the drawer: grasp it again.
  EXPECT_EQ(family_->select(at({-0.2, 0.2}, {0, 0}, 0.4, 0.05, "fill_drawer")), task("grasp"));
  EXPECT_EQ(family_->select(at({0.17, -0.20}, {0, 0}, 0.4, 0.13, "pull_open")), task("grasp"));
  EXPECT_EQ(family_->select(at({0.33, -0.06}, {0, 0}, 0.4, 0.02, "pull_open")), task("pull_open"));
  // First phase: from where the state is in the cycle.
  EXPECT_EQ(family_->select(at({0.33, -0.06}, {0, 0}, 0.4, 0.0)), task("pull_open"));
  EXPECT_EQ(family_->select(at({0.1, 0.2}, {0.085, 0.2}, 0.2, 0.0)), task("fill_drawer"));
  EXPECT_EQ(family_->select(at({-0.2, 0.2}, {0.1, 0.2}, 0.4, 0.0)), task("grasp"));
}

TEST_F(PincerArmFamilyTest, SelectionAlwaysReturnsADeclaredSuccessor) {
  for (const std::string& prev : family_->graph().tasks()) {
    for (const auto& block : std::vector<std::array<double, 2>>{{0.1, 0.2}, {0.33, -0.06}}) {
      for (double open : {0.0, 0.05, 0.13}) {
        for (double opening : {0.2, 0.6}) {
          const int next = family_->select(at(block, {0.1, 0.2}, opening, open, prev));
          EXPECT_NO_THROW(family_->graph().check_transition(family_->task_index(prev), next));
        }
      }
    }
  }
}

observation_t pincer_observation() {
  observation_t obs{};
  obs.n_joints = 4;
  obs.q = {0.0, 1.0, -0.5, 0.3};
  obs.qd = {0.1, -0.2, 0.3, -0.4};
  obs.ee_pos[0] = 0.3;
  obs.ee_pos[1] = 0.1;
  obs.ee_pos[2] = 0.045;
  obs.ee_quat[0] = std::cos(0.25);  // yaw 0.5
  obs.ee_quat[3] = std::sin(0.25);
  obs.object_valid = true;
  obs.object_pos[0] = 0.12;
  obs.object_pos[1] = 0.28;
  obs.object_pos[2] = 0.02;
  obs.object_quat[0] = 1;
  return obs;
}

TEST_F(PincerArmFamilyTest, StateReadsTheDrawerFromSceneBodiesAndTheOpeningFromTheLastJoint) {
  SceneBodies bodies;
  bodies.drawer_valid = true;
  const auto open_10cm = drawer_xy(0.0, 0.0, 0.1);  // the body slid 0.1 m along -u
  bodies.drawer_pos_m = {open_10cm[0], open_10cm[1], 0.0};
  const TaskState s = family_->state(pincer_observation(), bodies);
  EXPECT_NEAR(s.drawer_open_m, 0.1, 1e-12);
  EXPECT_NEAR(s.wrist_rot_x_rad, 0.5, 1e-12);
  // The opening first, then shoulder, elbow, wrist.
  EXPECT_EQ(s.hand_q_rad, (std::vector<double>{0.3, 0.0, 1.0, -0.5}));
  // The velocities in the observation's joint order (shoulder, elbow, wrist, pincer).
  EXPECT_EQ(s.joint_qd_rad_s, (std::vector<double>{0.1, -0.2, 0.3, -0.4}));
  EXPECT_NEAR(s.hand_pos_m[0], 0.3, 1e-12);
  EXPECT_NEAR(s.obj_pos_m[1], 0.28, 1e-12);
  EXPECT_TRUE(s.object_valid);
  // No drawer pose: the state is not to be learned from.
  EXPECT_FALSE(family_->state(pincer_observation(), {}).object_valid);
  observation_t wrong = pincer_observation();
  wrong.n_joints = 23;
  wrong.q.assign(23, 0.0);
  EXPECT_THROW(family_->state(wrong, bodies), FamilyError);
}

// Every joint is commanded directly, in the robot's order (shoulder, elbow, wrist, opening):
// the arm joints by at most action.max_joint_step_rad (0.04, 0.06, 0.1) from their measured
// angles (0, 1, -0.5), the opening absolutely.
TEST_F(PincerArmFamilyTest, ActionStepsTheArmJointsAndSetsTheOpening) {
  const observation_t obs = pincer_observation();
  const std::vector<float> a = {1.0F, 0.5F, -0.5F, 2.0F};
  const action_t r = family_->action(task("grasp"), obs, a, 0);
  ASSERT_EQ(r.n_hand, 4);
  ASSERT_EQ(r.hand_q_target.size(), 4u);
  EXPECT_NEAR(r.hand_q_target[0], 0.0 + 0.5 * 0.04, 1e-12);
  EXPECT_NEAR(r.hand_q_target[1], 1.0 - 0.5 * 0.06, 1e-12);
  EXPECT_NEAR(r.hand_q_target[2], -0.5 + 0.1, 1e-12);  // a[3] clipped to 1
  // The opening is absolute (-1 closed .. 0 open over [0, 0.8] rad, open from 0 to +1) but at
  // most 0.2 rad from the measured 0.3 rad: +1 and 0 (0.8) reach 0.5, -0.5 (0.4) and -0.75
  // (0.2) are taken as they are, -1 (0) reaches 0.1.
  EXPECT_NEAR(r.hand_q_target[3], 0.5, 1e-12);
  const auto opening = [&](float a0) {
    return family_->action(task("grasp"), obs, std::vector<float>{a0, 0, 0, 0}, 0).hand_q_target[3];
  };
  EXPECT_NEAR(opening(0.0F), 0.5, 1e-12);
  EXPECT_NEAR(opening(-0.5F), 0.4, 1e-12);
  EXPECT_NEAR(opening(-0.75F), 0.2, 1e-12);
  EXPECT_NEAR(opening(-1.0F), 0.1, 1e-12);
  // The end-effector target is the measured pose (no joint follows it).
  EXPECT_EQ(r.ee_pos_target[0], 0.3);
  EXPECT_EQ(r.ee_pos_target[2], 0.045);
  EXPECT_EQ(r.ee_quat_target[0], std::cos(0.25));
  EXPECT_EQ(r.ee_quat_target[3], std::sin(0.25));
  EXPECT_EQ(r.enable_mask, 0b11);
  // A non-finite action component holds its joint.
  const action_t held =
      family_->action(task("grasp"), obs, std::vector<float>{0, NAN, INFINITY, 0}, 0);
  EXPECT_EQ(held.hand_q_target[0], 0.0);
  EXPECT_EQ(held.hand_q_target[1], 1.0);
}

// The arm's targets stay inside action.<joint>_range_rad, which lies inside the robot's soft
// ranges (config/robots/pincer_arm.yaml): saturated actions from any joint angle, even one beyond
// the robot's hard range, never ask for a target the controller would clamp.
TEST_F(PincerArmFamilyTest, ArmTargetsStayInsideTheRobotsSoftRanges) {
  const robot::Description d =
      robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/pincer_arm.yaml");
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& l = d.joints[j].limits;
    const double soft_lo = l.position_min_rad + l.soft_margin_rad;
    const double soft_hi = l.position_max_rad - l.soft_margin_rad;
    for (const double q : {l.position_min_rad - 0.1, soft_lo, 0.5 * (soft_lo + soft_hi), soft_hi,
                           l.position_max_rad + 0.1}) {
      for (const float u : {-1.0F, 1.0F}) {
        observation_t obs = pincer_observation();
        obs.q[j] = q;
        std::vector<float> a(4, 0.0F);
        a[j + 1] = u;
        const double target = family_->action(task("grasp"), obs, a, 0).hand_q_target[j];
        EXPECT_GT(target, soft_lo) << d.joints[j].name << " from " << q << " with " << u;
        EXPECT_LT(target, soft_hi) << d.joints[j].name << " from " << q << " with " << u;
      }
    }
  }
}

// Every task's reward costs action.edge_weight (1) per arm joint at the edge of its range
// (shoulder +-12.3, elbow +-2.8, wrist +-1.9), falling to 0 edge_band_rad (0.15) inside.
TEST_F(PincerArmFamilyTest, EveryTaskPaysForArmJointsAtTheEdgeOfTheirRanges) {
  TaskState mid = at({0.1, 0.2}, {0.3, 0.1}, 0.3, 0.0);
  mid.hand_q_rad = {0.3, 0.0, 1.2, 0.0};
  for (const char* name : {"grasp", "fill_drawer", "pull_open"}) {
    const double r = family_->reward(task(name), mid);
    TaskState s = mid;
    s.hand_q_rad[3] = 1.9;  // wrist at its edge
    EXPECT_NEAR(family_->reward(task(name), s), r - 1.0, 1e-12) << name;
    s.hand_q_rad[3] = 1.9 - 0.075;  // half way into the band
    EXPECT_NEAR(family_->reward(task(name), s), r - 0.5, 1e-12) << name;
    s.hand_q_rad[3] = 1.95;          // beyond the edge: no more than at it
    s.hand_q_rad[2] = -2.8;          // and the elbow folded to its edge
    s.hand_q_rad[1] = -12.3 + 0.15;  // the shoulder just outside the band
    EXPECT_NEAR(family_->reward(task(name), s), r - 2.0, 1e-12) << name;
  }
  // A CSV state (the opening only) has no arm joints: no cost.
  EXPECT_NEAR(family_->reward(task("grasp"), at({0.1, 0.2}, {0.3, 0.1}, 0.3, 0.0)),
              family_->reward(task("grasp"), mid), 1e-12);
}

TEST_F(PincerArmFamilyTest, FeaturesFollowTheDocumentedLayout) {
  TaskState s = at({0.1, 0.2}, {0.0, 0.1}, 0.3, 0.05);
  s.hand_q_rad = {0.3, 0.1, 1.2, -0.4};
  s.wrist_rot_x_rad = M_PI / 2;  // the pincer points along world +y
  std::vector<float> f(18);
  family_->features(s, f);
  // Lengths in decimetres (observation.offset_scale_per_m 10).
  EXPECT_FLOAT_EQ(f[0], 10 * static_cast<float>(s.obj_pos_m[2]));  // the block's height
  EXPECT_NEAR(f[1], 10 * std::hypot(0.1, 0.2), 1e-5);              // its distance from the base
  EXPECT_FLOAT_EQ(f[2], 0.3F);                                     // opening
  EXPECT_FLOAT_EQ(f[3], 0.5F);                                     // drawer opening
  EXPECT_FLOAT_EQ(f[4], 1.2F);                                     // elbow, wrist
  EXPECT_FLOAT_EQ(f[5], -0.4F);
  for (int i = 6; i < 10; ++i) EXPECT_FLOAT_EQ(f[i], 0.0F) << "no velocities in the state";
  s.joint_qd_rad_s = {0.5, -0.25, 1.0, 2.0};  // shoulder, elbow, wrist, pincer (observation order)
  family_->features(s, f);
  EXPECT_FLOAT_EQ(f[6], 0.5F);
  EXPECT_FLOAT_EQ(f[9], 2.0F);
  // In the pincer's frame (ahead = world +y, left = world -x): the block minus the grasp point
  // 1.5 cm ahead of the site, (0.1, 0.2) - (0.0, 0.115); the block's yaw 0 is -pi/2 from the
  // pincer's; the handle minus the hand; the closed interior (0.33, -0.06) minus the block.
  const auto handle = drawer_xy(-0.12, -0.08, 0.05);
  EXPECT_NEAR(f[10], 0.85F, 1e-5);
  EXPECT_NEAR(f[11], -1.0F, 1e-5);
  EXPECT_NEAR(f[12], -1.0F, 1e-6);
  EXPECT_NEAR(f[13], 0.0F, 1e-6);
  EXPECT_NEAR(f[14], static_cast<float>(10 * (handle[1] - 0.1)), 1e-5);
  EXPECT_NEAR(f[15], static_cast<float>(-10 * handle[0]), 1e-5);
  EXPECT_NEAR(f[16], -2.6F, 1e-5);
  EXPECT_NEAR(f[17], -2.3F, 1e-5);
  // A state with the opening only (as from a CSV row) has no arm joints to observe.
  s.hand_q_rad = {0.3};
  EXPECT_THROW(family_->features(s, f), FamilyError);
}

// The features do not change when the whole scene (block, pincer, drawer) turns about the base,
// nor with the shoulder's winding: a grasp learned at one place is the same wherever the block
// lies. (The drawer does not turn in the real scene; its features turn with the pincer's yaw.)
TEST_F(PincerArmFamilyTest, FeaturesOfTheGraspAreTheSameWhereverTheBlockLiesRoundTheBase) {
  TaskState s = at({0.25, 0.1}, {0.2, 0.05}, 0.5, 0.0);
  s.hand_q_rad = {0.5, 0.3, 1.1, -0.6};
  s.wrist_rot_x_rad = 0.8;
  s.obj_rot_rad[2] = 0.3;
  std::vector<float> f(18), g(18);
  family_->features(s, f);
  for (const double turn : {0.7, -2.0, 3.0}) {
    TaskState t = s;
    const double c = std::cos(turn), sn = std::sin(turn);
    t.obj_pos_m = {c * 0.25 - sn * 0.1, sn * 0.25 + c * 0.1, s.obj_pos_m[2]};
    t.hand_pos_m = {c * 0.2 - sn * 0.05, sn * 0.2 + c * 0.05, s.hand_pos_m[2]};
    t.wrist_rot_x_rad = s.wrist_rot_x_rad + turn;
    t.obj_rot_rad[2] = s.obj_rot_rad[2] + turn;
    t.hand_q_rad[1] = s.hand_q_rad[1] + turn + 2 * M_PI;  // the shoulder, wound a turn further
    family_->features(t, g);
    for (int i = 0; i < 14; ++i)
      EXPECT_NEAR(g[i], f[i], 1e-5) << "feature " << i << ", turn " << turn;
  }
}

TEST(PincerYaml, ErrorsNameFileKeyAndValue) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mtrf_pincer_yaml_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(kConfigDir + "/pincer_arm.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("open_success_m: 0.12"), 20, "open_success_m: 2.5");
  yaml.replace(yaml.find("enable: [arm, pincer]"), 21, "enable: [arm, gripper]");
  yaml.replace(yaml.find("opening_range_rad: [0.0, 0.8]"), 29, "opening_range_rad: [0.8, 0]");
  std::ofstream(dir / "pincer_arm.yaml") << yaml;
  const std::string file = (dir / "pincer_arm.yaml").string();
  try {
    make_family("pincer_arm", dir.string());
    FAIL();
  } catch (const FamilyError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file + ": tasks.pull_open.open_success_m = 2.5: must be in "
                                           "[0, 1]"));
    EXPECT_THAT(e.what(), HasSubstr(file + ": tasks.grasp.enable = 'gripper': not an action group "
                                           "of the robot (arm, pincer)"));
    EXPECT_THAT(e.what(), HasSubstr(file + ": action.opening_range_rad = [0.8, 0]: must be "
                                           "[min, max] with min < max"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mtrf::host
