// Specification of the paper's 2D pincer-drawer family (host_learner/src/host/family/
// pincer_family.cpp) with the shipped constants (host_learner/config/families/pincer.yaml):
// rewards and success at hand-picked states against hand-computed numbers, the cyclic selection
// function, the state, feature and 3-D action mapping (scaled onto the task's box), and the
// YAML's error reports.
#include "mtrf/host/family/pincer_family.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mtrf/host/family/family_config.hpp"

namespace mtrf::host {
namespace {

using ::testing::HasSubstr;

const std::string kConfigDir = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families";
// pincer.yaml drawer.*: the closed interior's centre, its half size, the handle closed.
constexpr double kCx = 0.125, kCy = 0.13, kHalfY = 0.045;
constexpr double kHandleX = 0.245, kHandleY = 0.062;
// pincer.yaml drawer.side_front_corner_closed_xy_m and puck_radius_m.
constexpr double kSideCornerX = 0.055, kSideCornerY = 0.085, kPuckRadius = 0.025;

class PincerFamilyTest : public ::testing::Test {
 protected:
  void SetUp() override { family_ = make_family("pincer", kConfigDir); }
  int task(const char* name) const { return family_->task_index(name); }

  static TaskState at(std::array<double, 2> puck, std::array<double, 2> grasp, double opening,
                      double drawer_open, std::string prev = "") {
    TaskState s;
    s.obj_pos_m = {puck[0], puck[1], 0.025};
    s.hand_pos_m = {grasp[0], grasp[1], 0.035};
    s.hand_q_rad = {opening};
    s.drawer_open_m = drawer_open;
    s.prev_task = std::move(prev);
    return s;
  }
  static observation_t observation() {
    observation_t obs{};
    obs.n_joints = 3;
    obs.q = {1.0, -2.0, 0.5};  // grasp point (0.05, -0.1); opening 0.5
    obs.qd = {0.2, -0.4, 1.5};
    obs.ee_pos[0] = 0.05;
    obs.ee_pos[1] = -0.1;
    obs.ee_pos[2] = 0.035;
    obs.ee_quat[0] = 1;
    obs.object_valid = true;
    obs.object_pos[0] = -0.08;
    obs.object_pos[1] = 0.05;
    obs.object_pos[2] = 0.025;
    obs.object_quat[0] = 1;
    return obs;
  }

  std::unique_ptr<TaskFamily> family_;
};

TEST_F(PincerFamilyTest, ThreeTasksInACycleWithFillDrawerForwardOnThePaperRobot) {
  EXPECT_EQ(family_->graph().tasks(),
            (std::vector<std::string>{"grasp", "fill_drawer", "pull_open"}));
  EXPECT_EQ(family_->forward_task(), task("fill_drawer"));
  for (int t = 0; t < 3; ++t) EXPECT_FALSE(family_->is_perturbation(t));
  EXPECT_EQ(family_->obs_dim(), 18);
  EXPECT_EQ(family_->act_dim(), 3);
  EXPECT_EQ(family_->robot_file(), "config/robots/pincer.yaml");
  EXPECT_EQ(family_->scene_file(), "models/scenes/pincer_drawer.xml");
  EXPECT_NO_THROW(family_->graph().validate("pincer"));
}

// grasp: -10 d - 1 |opening - wanted| + 5 [success], wanted 0 within 2 cm of the puck, else 0.8.
TEST_F(PincerFamilyTest, GraspPaysReachingArrivingOpenAndClosingOnThePuck) {
  const int g = task("grasp");
  // 10 cm away, fully open: the distance only.
  EXPECT_NEAR(family_->reward(g, at({0.0, 0.1}, {0.0, 0.0}, 0.8, 0.0)), -1.0, 1e-12);
  // 10 cm away, closed: 0.8 rad from the wanted opening.
  EXPECT_NEAR(family_->reward(g, at({0.0, 0.1}, {0.0, 0.0}, 0.0, 0.0)), -1.8, 1e-12);
  // 1 cm away, open: near, so the open jaws cost 0.8.
  EXPECT_NEAR(family_->reward(g, at({0.0, 0.01}, {0.0, 0.0}, 0.8, 0.0)), -0.1 - 0.8, 1e-12);
  // Closed on it (0.4 rad, 5 mm off): success.
  const TaskState held = at({0.0, 0.005}, {0.0, 0.0}, 0.4, 0.0);
  EXPECT_TRUE(family_->success(g, held));
  EXPECT_NEAR(family_->reward(g, held), -0.05 - 0.4 + 5.0, 1e-12);
  // Open (0.6 rad) or 2 cm off: not held.
  EXPECT_FALSE(family_->success(g, at({0.0, 0.005}, {0.0, 0.0}, 0.6, 0.0)));
  EXPECT_FALSE(family_->success(g, at({0.0, 0.02}, {0.0, 0.0}, 0.4, 0.0)));
  // A stale object pose never succeeds.
  TaskState stale = held;
  stale.object_valid = false;
  EXPECT_FALSE(family_->success(g, stale));
}

// The grasp's reach term is the approach: from ahead of the puck or beside it, by the point 5 cm
// behind it (the jaws open toward +y); from behind it, within 1.5 cm of its x, straight.
TEST_F(PincerFamilyTest, GraspPaysTheApproachFromBehindThePuckNotThroughIt) {
  const int g = task("grasp");
  // pincer.yaml tasks.grasp.approach_*: B = 6.5 cm behind the puck, passed 9 cm beside it and
  // 7 cm ahead of it.
  const double back = 0.065, side = 0.09, ahead = 0.07;
  const auto grasp_reward = [&](double x, double y) {
    return family_->reward(g, at({0.0, 0.0}, {x, y}, 0.8, 0.0));
  };
  // 10 cm ahead of the puck, open: over to the top corner, down the side to the bottom corner,
  // across to B and in.
  EXPECT_NEAR(grasp_reward(0.0, 0.1),
              -10.0 * (std::hypot(side, 0.1 - ahead) + (ahead + back) + side + back), 1e-12);
  // 10 cm beside it: to the bottom corner on that side, then to B and in.
  EXPECT_NEAR(grasp_reward(0.1, 0.0), -10.0 * (std::hypot(0.1 - side, back) + side + back), 1e-12);
  // Below the box, 10 cm aside: straight to B, then in.
  EXPECT_NEAR(grasp_reward(0.1, -0.1), -10.0 * (std::hypot(0.1, 0.1 - back) + back), 1e-12);
  // 5 cm behind it, 1 cm off its x: straight in.
  EXPECT_NEAR(grasp_reward(0.01, -0.05), -10.0 * std::hypot(0.01, 0.05), 1e-12);
  // 1 cm past its centre in the lane (the puck between the jaws): still the straight distance,
  // so the reward has no cliff at the goal (the open jaws cost 0.8 there).
  EXPECT_NEAR(grasp_reward(0.0, 0.01), -10.0 * 0.01 - 0.8, 1e-12);
  // Just ahead of it (the palm about to touch it): moving aside pays, moving toward it does not.
  EXPECT_GT(grasp_reward(0.01, 0.066), grasp_reward(0.0, 0.066));
  EXPECT_LE(grasp_reward(0.0, 0.05), grasp_reward(0.0, 0.066));
}

// fill_drawer: -2 |g - puck| - 10 route - 20 open + 5 [puck in the closed interior, drawer closed].
TEST_F(PincerFamilyTest, FillDrawerWantsThePuckInTheClosedDrawer) {
  const int f = task("fill_drawer");
  // In the lane 5 cm in front of the closed interior's centre, held: route 0.05.
  const TaskState lane = at({kCx, kCy - 0.05}, {kCx, kCy - 0.05}, 0.4, 0.0);
  EXPECT_NEAR(family_->reward(f, lane), -0.5, 1e-12);
  EXPECT_FALSE(family_->success(f, lane));
  // Inside the closed drawer, 1 cm from the centre: success.
  const TaskState in = at({kCx, kCy + 0.01}, {kCx, kCy + 0.01}, 0.4, 0.0);
  EXPECT_TRUE(family_->success(f, in));
  EXPECT_NEAR(family_->reward(f, in), -0.1 + 5.0, 1e-12);
  // Inside the drawer while it is 5 cm open: the open drawer costs, no success.
  const TaskState open = at({kCx, kCy - 0.05}, {kCx, kCy - 0.05}, 0.4, 0.05);
  EXPECT_NEAR(family_->reward(f, open), -0.5 - 1.0, 1e-12);
  EXPECT_FALSE(family_->success(f, open));
  // The held puck at the centre of a drawer 2 cm open, then pushed 1 cm deeper, shutting the
  // drawer by 1 cm: the push pays (route +0.01, drawer -0.01).
  const TaskState centred = at({kCx, kCy - 0.02}, {kCx, kCy - 0.02}, 0.4, 0.02);
  const TaskState deeper = at({kCx, kCy - 0.01}, {kCx, kCy - 0.01}, 0.4, 0.01);
  EXPECT_NEAR(family_->reward(f, centred), -0.2 - 0.4, 1e-12);
  EXPECT_NEAR(family_->reward(f, deeper), -0.1 - 0.2, 1e-12);
  // 0.2 m from the grasp point: the reach term.
  EXPECT_NEAR(family_->reward(f, at({kCx, kCy - 0.05}, {kCx, kCy - 0.25}, 0.8, 0.0)), -0.5 - 0.4,
              1e-12);
}

// A puck beside the drawer is paid for its way round the front end of the drawer's left side wall
// (to the point K where its centre clears the wall's end, one radius left of the wall's outer
// face, then to the mouth point 3 cm in front of the drawer, then in), not for the straight
// distance through the wall; against the wall, pressing into it pays (next to) nothing, moving
// along it toward its end pays fully.
TEST_F(PincerFamilyTest, FillDrawerPaysThePucksWayRoundTheDrawersFrontNotThroughItsWall) {
  const int f = task("fill_drawer");
  const double mouth_y = kCy - kHalfY - 0.03;  // the drawer closed
  const double kx = kSideCornerX - kPuckRadius, ky = kSideCornerY;
  const auto fill_reward = [&](double x, double y) {
    return family_->reward(f, at({x, y}, {x, y}, 0.4, 0.0));
  };
  const double in = kCy - mouth_y;
  const double route = std::hypot(kCx - 0.1 - kx, kCy - ky) + std::hypot(kCx - kx, ky - mouth_y) + in;
  EXPECT_NEAR(fill_reward(kCx - 0.1, kCy), -10.0 * route, 1e-12);
  // Against the wall (centre at K's x), 4.5 cm behind its end.
  const double pressed_in = fill_reward(kx, kCy) - fill_reward(kx - 0.001, kCy);
  const double along = fill_reward(kx, kCy - 0.001) - fill_reward(kx, kCy);
  EXPECT_LT(pressed_in, 10.0 * 2e-5);
  EXPECT_NEAR(along, 10.0 * 0.001, 1e-9);
  // Straight in front of the mouth, 10 cm out: to the mouth point and in, a straight line.
  const TaskState front = at({kCx, mouth_y - 0.1}, {kCx, mouth_y - 0.1}, 0.4, 0.0);
  EXPECT_NEAR(family_->reward(f, front), -10.0 * (0.1 + in), 1e-12);
  // In front of the drawer, beside the lane: the straight line to the mouth point.
  EXPECT_NEAR(fill_reward(kCx - 0.1, mouth_y - 0.01), -10.0 * (std::hypot(0.1, 0.01) + in), 1e-12);
}

// pull_open: -10 approach(g, handle) - 1 |opening - wanted| + 50 open + 5 [open > 8 cm].
TEST_F(PincerFamilyTest, PullOpenPaysReachingTheHandleClosingOnItAndOpening) {
  const int p = task("pull_open");
  // In the lane behind the post, 3 cm behind it, open: straight to it.
  EXPECT_NEAR(family_->reward(p, at({0, 0}, {kHandleX, kHandleY - 0.03}, 0.8, 0.0)), -0.3, 1e-12);
  // Beside the post, 5 cm left of it at its height: by the point B 5 cm behind it.
  const double back = 0.05;
  EXPECT_NEAR(family_->reward(p, at({0, 0}, {kHandleX - 0.05, kHandleY}, 0.8, 0.0)),
              -10.0 * (std::hypot(0.05, back) + back), 1e-12);
  // Over the closed drawer (where fill_drawer leaves the gripper, the puck by its right wall
  // between it and the handle): out by the mouth point M first, then to B; moving toward the
  // handle pays nothing, moving out of the drawer pays in full.
  const double mouth_y = kCy - 0.045 - 0.03;
  const std::array<double, 2> g = {kCx, kCy};
  const double via_mouth =
      (kCy - mouth_y) + std::hypot(kHandleX - kCx, (kHandleY - back) - mouth_y) + back;
  EXPECT_NEAR(family_->reward(p, at({0, 0}, g, 0.8, 0.0)), -10.0 * via_mouth, 1e-12);
  const double inside = family_->reward(p, at({0, 0}, g, 0.8, 0.0));
  EXPECT_NEAR(family_->reward(p, at({0, 0}, {kCx, kCy - 0.01}, 0.8, 0.0)) - inside, 0.1, 1e-9);
  EXPECT_LT(family_->reward(p, at({0, 0}, {kCx + 0.01, kCy}, 0.8, 0.0)) - inside, 0.01);
  // At the closed handle, closed on it (the post stops the jaws at 0.2 rad): -0.2.
  EXPECT_NEAR(family_->reward(p, at({0, 0}, {kHandleX, kHandleY}, 0.2, 0.0)), -0.2, 1e-12);
  // The handle follows the drawer: 9 cm open, at the handle, closed on it: +4.5 + 5 - 0.2.
  const TaskState pulled = at({0, 0}, {kHandleX, kHandleY - 0.09}, 0.2, 0.09);
  EXPECT_TRUE(family_->success(p, pulled));
  EXPECT_NEAR(family_->reward(p, pulled), 4.5 + 5.0 - 0.2, 1e-12);
  EXPECT_FALSE(family_->success(p, at({0, 0}, {0, 0}, 0.8, 0.07)));
}

TEST_F(PincerFamilyTest, SelectionFollowsTheCycleAndRepeatsOnFailureWhileThePuckIsInPlace) {
  const int g = task("grasp"), f = task("fill_drawer"), p = task("pull_open");
  const TaskState held = at({0.0, 0.0}, {0.0, 0.0}, 0.4, 0.0, "grasp");
  EXPECT_EQ(family_->select(held), f);
  EXPECT_EQ(family_->select(at({0.0, 0.0}, {0.1, 0.0}, 0.8, 0.0, "grasp")), g);
  // A puck already in the (open) drawer after a grasp phase: fill_drawer's to finish.
  EXPECT_EQ(family_->select(at({kCx, kCy - 0.08}, {0.0, -0.1}, 0.8, 0.08, "grasp")), f);
  EXPECT_EQ(family_->select(at({kCx, kCy}, {kCx, kCy}, 0.4, 0.0, "fill_drawer")), p);
  EXPECT_EQ(family_->select(at({0.0, 0.0}, {0.0, 0.0}, 0.4, 0.0, "fill_drawer")), f);  // held
  EXPECT_EQ(family_->select(at({0.0, 0.0}, {0.1, 0.0}, 0.8, 0.0, "fill_drawer")), g);  // dropped
  EXPECT_EQ(family_->select(at({kCx, kCy}, {0, 0}, 0.8, 0.09, "pull_open")), g);
  EXPECT_EQ(family_->select(at({kCx, kCy}, {0, 0}, 0.8, 0.03, "pull_open")), p);
  // The puck thrown out of the drawer as it was pulled: put it back before pulling again.
  EXPECT_EQ(family_->select(at({-0.16, 0.13}, {0, 0}, 0.8, 0.05, "pull_open")), g);
  EXPECT_EQ(family_->select(at({0.0, 0.0}, {0.0, 0.0}, 0.4, 0.05, "pull_open")), f);  // held
  // First phase: the drawer filled -> pull it open; else grasp.
  EXPECT_EQ(family_->select(at({kCx, kCy}, {0, 0}, 0.8, 0.0)), p);
  EXPECT_EQ(family_->select(at({-0.08, 0.05}, {0, -0.15}, 0.6, 0.0)), g);
}

TEST_F(PincerFamilyTest, StateReadsTheGraspPointTheOpeningAndTheDrawer) {
  SceneBodies bodies;
  bodies.drawer_valid = true;
  bodies.drawer_pos_m = {kCx, kCy - 0.07, 0.0};
  const TaskState s = family_->state(observation(), bodies);
  EXPECT_NEAR(s.drawer_open_m, 0.07, 1e-12);
  EXPECT_EQ(s.hand_q_rad, (std::vector<double>{0.5}));
  EXPECT_EQ(s.joint_qd_rad_s, (std::vector<double>{0.2, -0.4, 1.5}));
  EXPECT_NEAR(s.hand_pos_m[0], 0.05, 1e-12);
  EXPECT_NEAR(s.obj_pos_m[1], 0.05, 1e-12);
  EXPECT_TRUE(s.object_valid);
  EXPECT_FALSE(family_->state(observation(), {}).object_valid);  // no drawer pose
  observation_t wrong = observation();
  wrong.n_joints = 4;
  wrong.q.assign(4, 0.0);
  EXPECT_THROW(family_->state(wrong, bodies), FamilyError);
}

// The action [-1, 1]^3 is scaled onto the task's box ([-1, 1] each in the shipped YAML); the
// drives step the grasp point by at most 15 mm along x and y from where it is, as motor angles
// of 0.05 m/rad; the opening is absolute over [0, 0.8] rad, at most 0.3 rad from the measured.
TEST_F(PincerFamilyTest, ActionStepsTheGraspPointAndSetsTheOpening) {
  const observation_t obs = observation();  // drives at 1.0, -2.0 rad (0.05, -0.1 m); open 0.5
  const std::vector<float> a = {1.0F, -0.5F, -1.0F};
  const action_t r = family_->action(task("grasp"), obs, a, 0);
  ASSERT_EQ(r.n_hand, 3);
  EXPECT_NEAR(r.hand_q_target[0], (0.05 + 0.015) / 0.05, 1e-9);
  EXPECT_NEAR(r.hand_q_target[1], (-0.1 - 0.0075) / 0.05, 1e-9);
  EXPECT_NEAR(r.hand_q_target[2], 0.2, 1e-9);  // closed wanted, 0.3 rad from 0.5
  const std::vector<float> open = {0.0F, 0.0F, 0.5F};
  EXPECT_NEAR(family_->action(task("grasp"), obs, open, 0).hand_q_target[2], 0.6, 1e-9);
  // Out of range and non-finite actions: clamped to [-1, 1], NaN as 0.
  const std::vector<float> wild = {5.0F, NAN, 0.0F};
  const action_t w = family_->action(task("grasp"), obs, wild, 0);
  EXPECT_NEAR(w.hand_q_target[0], 1.3, 1e-9);
  EXPECT_NEAR(w.hand_q_target[1], -2.0, 1e-9);
  EXPECT_EQ(w.enable_mask, 3);
}

TEST_F(PincerFamilyTest, DriveTargetsStayInsideTheReach) {
  observation_t obs = observation();
  obs.q = {4.95, -3.95, 0.4};  // 0.2475, -0.1975 m
  const action_t r = family_->action(task("pull_open"), obs, std::vector<float>{1.0F, -1.0F, 0}, 0);
  EXPECT_NEAR(r.hand_q_target[0], 0.25 / 0.05, 1e-9);
  EXPECT_NEAR(r.hand_q_target[1], -0.2 / 0.05, 1e-9);
}

// Layout (pincer_family.hpp): grasp point, puck - g, handle - g, closed interior - puck, puck
// (decimetres), drawer opening (dm), opening (rad), carriage velocities (dm/s), jaws (rad/s),
// previous action.
TEST_F(PincerFamilyTest, FeaturesFollowTheDocumentedLayout) {
  TaskState s = at({-0.08, 0.05}, {0.05, -0.1}, 0.5, 0.02);
  s.joint_qd_rad_s = {0.2, -0.4, 1.5};
  s.prev_action = {0.1, -0.2, 0.3};
  std::vector<float> f(18);
  family_->features(s, f);
  const std::vector<double> want = {0.5,
                                    -1.0,
                                    -1.3,
                                    1.5,
                                    (kHandleX - 0.05) * 10,
                                    (kHandleY - 0.02 + 0.1) * 10,
                                    (kCx + 0.08) * 10,
                                    (kCy - 0.05) * 10,
                                    -0.8,
                                    0.5,
                                    0.2,
                                    0.5,
                                    0.1,
                                    -0.2,
                                    1.5,
                                    0.1,
                                    -0.2,
                                    0.3};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(f[i], want[i], 1e-6) << "feature " << i;
  // No previous action (a session's first step): zeros.
  s.prev_action.clear();
  family_->features(s, f);
  for (std::size_t i = 15; i < 18; ++i) EXPECT_EQ(f[i], 0.0F);
}

TEST_F(PincerFamilyTest, BadConstantsAreReportedWithFileKeyAndValue) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("mtrf_pincer2d_yaml_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ifstream in(kConfigDir + "/pincer.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("open_success_m: 0.08"), 20, "open_success_m: 2.5");
  yaml.replace(yaml.find("enable: [gantry, jaws]"), 22, "enable: [gantry, arm]");
  std::ofstream(dir / "pincer.yaml") << yaml;
  const std::string file = (dir / "pincer.yaml").string();
  try {
    make_family("pincer", dir.string());
    FAIL();
  } catch (const FamilyError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr(file + ": tasks.pull_open.open_success_m = 2.5: must be in [0, 1]"));
    EXPECT_THAT(e.what(), HasSubstr(file + ": tasks.grasp.enable = 'arm': not an action group "
                                           "of the robot (gantry, jaws)"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mtrf::host
