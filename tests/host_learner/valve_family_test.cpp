// Specification of the valve family (host_learner/src/host/family/valve_family.cpp) with the
// shipped constants (host_learner/config/families/valve.yaml): rewards and success at hand-picked
// states against hand-computed numbers, the selection function on hand-made states, the shared
// hand-arm state/feature/action mapping (hand_arm_family.cpp) and the YAML's error reports.
#include "mtrf/host/family/valve_family.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mtrf/robot_description/loader.hpp"

namespace mtrf::host {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

const std::string kConfigDir = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families";

// valve.yaml constants the hand computations below use.
constexpr double kGoalX = -0.025, kGoalY = 0.10;  // recenter goal = lift/flip/reorient goal xy
const std::vector<double> kSpanPose = {0.22, 1.09, 1.27, 1.135, 0.22,   1.09, 1.27, 1.135,
                                       0.22, 1.09, 1.27, 1.135, 0.7225, 1.09, 1.27, 1.135};

class ValveFamilyTest : public ::testing::Test {
 protected:
  void SetUp() override { family_ = make_family("valve", kConfigDir); }
  int task(const char* name) const { return family_->task_index(name); }

  // Object at o, palm at h (arena frame), fingers at the span pose.
  static TaskState at(std::array<double, 3> o, std::array<double, 3> h, double wrist = 0,
                      double yaw = 0, std::string prev = "") {
    TaskState s;
    s.obj_pos_m = o;
    s.obj_rot_rad = {0, 0, yaw};
    s.hand_pos_m = h;
    s.wrist_rot_x_rad = wrist;
    s.hand_q_rad = kSpanPose;
    s.prev_task = std::move(prev);
    return s;
  }

  std::unique_ptr<TaskFamily> family_;
};

TEST_F(ValveFamilyTest, TasksInOrderWithReorientForwardAndPerturbNovelty) {
  EXPECT_EQ(family_->graph().tasks(),
            (std::vector<std::string>{"recenter", "lift", "flip_up", "reorient", "perturb"}));
  EXPECT_EQ(family_->forward_task(), task("reorient"));
  for (int t = 0; t < family_->num_tasks(); ++t) {
    EXPECT_EQ(family_->is_perturbation(t), t == task("perturb")) << t;
  }
  EXPECT_EQ(family_->obs_dim(), 33);
  EXPECT_EQ(family_->act_dim(), 22);
  EXPECT_EQ(family_->robot_file(), "config/robots/dhand_sawyer.yaml");
  EXPECT_EQ(family_->scene_file(), "models/scenes/valve.xml");
}

TEST_F(ValveFamilyTest, RecenterRewardIsMinusReachMinusXyErrorMinusSpan) {
  // xy error 0.1 m, palm 0.3 m above the object, fingers at the span pose: -0.3 - 0.1.
  const TaskState s = at({kGoalX + 0.1, kGoalY, 0.0145}, {kGoalX + 0.1, kGoalY, 0.3145});
  EXPECT_NEAR(family_->reward(task("recenter"), s), -0.4, 1e-12);
  EXPECT_FALSE(family_->success(task("recenter"), s));  // 0.1 m is not < 0.1 m
  TaskState near = at({kGoalX + 0.05, kGoalY, 0.0145}, {kGoalX + 0.05, kGoalY, 0.3145});
  EXPECT_NEAR(family_->reward(task("recenter"), near), -0.35, 1e-12);
  EXPECT_TRUE(family_->success(task("recenter"), near));
  near.hand_q_rad[3] += 0.1;  // span term -0.03 * 0.1
  EXPECT_NEAR(family_->reward(task("recenter"), near), -0.353, 1e-12);
  near.object_valid = false;
  EXPECT_FALSE(family_->success(task("recenter"), near));
}

TEST_F(ValveFamilyTest, LiftRewardsHeightBonusesAndPenalisesALowPalm) {
  // At the lift goal, palm 5 cm above: -0.05 + (20 + 20) + (50 + 50).
  const TaskState up = at({kGoalX, kGoalY, 0.18}, {kGoalX, kGoalY, 0.23});
  EXPECT_NEAR(family_->reward(task("lift"), up), 139.95, 1e-9);
  EXPECT_TRUE(family_->success(task("lift"), up));
  // Resting valve, palm 2 cm above the table (< 3 cm): -0.0055 - 2 * 0.1655 - 2.
  const TaskState rest = at({kGoalX, kGoalY, 0.0145}, {kGoalX, kGoalY, 0.02});
  EXPECT_NEAR(family_->reward(task("lift"), rest), -2.3365, 1e-9);
  EXPECT_FALSE(family_->success(task("lift"), rest));
  // Just above the small-bonus height, 0.1 m from the goal in z only (< 0.2): +20 +20.
  const TaskState low = at({kGoalX, kGoalY, 0.08}, {kGoalX, kGoalY, 0.13});
  EXPECT_NEAR(family_->reward(task("lift"), low), -0.05 - 2 * 0.1 + 40, 1e-9);
  EXPECT_FALSE(family_->success(task("lift"), low));  // below lifted_z_m 0.115
}

TEST_F(ValveFamilyTest, FlipUpRewardsWristErrorAndHeightAndSucceedsWithinPiOverSix) {
  const std::array<double, 3> goal = {kGoalX, kGoalY, 0.25};
  const std::array<double, 3> palm = {kGoalX, kGoalY, 0.2};
  // Palm up, valve at the goal: 10 + 1 + 50.
  EXPECT_NEAR(family_->reward(task("flip_up"), at(goal, palm, kPi)), 61.0, 1e-9);
  EXPECT_TRUE(family_->success(task("flip_up"), at(goal, palm, kPi)));
  // 0.3 rad short (outside the 0.2 bonus, inside pi/6): -5 * 0.3 + 1.
  EXPECT_NEAR(family_->reward(task("flip_up"), at(goal, palm, kPi - 0.3)), -0.5, 1e-9);
  EXPECT_TRUE(family_->success(task("flip_up"), at(goal, palm, kPi - 0.3)));
  // -pi is palm up too (the error wraps).
  EXPECT_TRUE(family_->success(task("flip_up"), at(goal, palm, -kPi + 0.1)));
  // Palm sideways: -5 pi/2 + 1.
  EXPECT_NEAR(family_->reward(task("flip_up"), at(goal, palm, kPi / 2)), -5 * kPi / 2 + 1, 1e-9);
  EXPECT_FALSE(family_->success(task("flip_up"), at(goal, palm, kPi / 2)));
  // Dropped but palm up: -2 * 0.2355 + 10 - 5.
  const TaskState dropped = at({kGoalX, kGoalY, 0.0145}, palm, kPi);
  EXPECT_NEAR(family_->reward(task("flip_up"), dropped), 4.529, 1e-9);
  EXPECT_FALSE(family_->success(task("flip_up"), dropped));
}

TEST_F(ValveFamilyTest, ReorientUsesTheAngleErrorModulo120Degrees) {
  const std::array<double, 3> goal = {kGoalX, kGoalY, 0.25};
  const std::array<double, 3> palm = {kGoalX, kGoalY, 0.2};
  // Goal angle pi; pi + 120 degrees looks the same: 10 + 50.
  const TaskState same = at(goal, palm, kPi, kPi + 2 * kPi / 3);
  EXPECT_NEAR(family_->reward(task("reorient"), same), 60.0, 1e-9);
  EXPECT_TRUE(family_->success(task("reorient"), same));
  // 0.15 rad off: -0.15 + 10 (xyz < 0.1, angle < 0.25), success (< 0.2).
  const TaskState off = at(goal, palm, kPi, kPi + 0.15);
  EXPECT_NEAR(family_->reward(task("reorient"), off), 9.85, 1e-9);
  EXPECT_TRUE(family_->success(task("reorient"), off));
  const TaskState far = at(goal, palm, kPi, kPi - 0.3);
  EXPECT_NEAR(family_->reward(task("reorient"), far), -0.3, 1e-9);
  EXPECT_FALSE(family_->success(task("reorient"), far));
  // On the table at the right angle: -5 * 0.2355 - 5, no success.
  const TaskState dropped = at({kGoalX, kGoalY, 0.0145}, palm, kPi, kPi);
  EXPECT_NEAR(family_->reward(task("reorient"), dropped), -6.1775, 1e-9);
  EXPECT_FALSE(family_->success(task("reorient"), dropped));
}

TEST_F(ValveFamilyTest, PerturbHasNoFamilyRewardAndNeverSucceeds) {
  const TaskState s = at({0.2, 0.2, 0.0145}, {0, 0, 0.3});
  EXPECT_EQ(family_->reward(task("perturb"), s), 0.0);
  EXPECT_FALSE(family_->success(task("perturb"), s));
}

TEST(CircleDistanceMod, IsTheNearestEquivalentAngle) {
  const double p = 2 * kPi / 3;
  EXPECT_NEAR(circle_distance_mod(0.1, p + 0.05, p), 0.05, 1e-12);
  EXPECT_NEAR(circle_distance_mod(-kPi / 3 - 0.01, 0, p), kPi / 3 - 0.01, 1e-12);
  EXPECT_NEAR(circle_distance_mod(3 * p, 0, p), 0, 1e-12);
}

TEST_F(ValveFamilyTest, SelectionWalksTheChainFromTheStateReached) {
  const std::array<double, 3> palm = {kGoalX, kGoalY, 0.2};
  const std::array<double, 3> table_off = {kGoalX + 0.2, kGoalY, 0.0145};
  const std::array<double, 3> table_centred = {kGoalX + 0.02, kGoalY, 0.0145};
  const std::array<double, 3> lifted = {kGoalX, kGoalY, 0.25};
  EXPECT_EQ(family_->select(at(table_off, palm)), task("recenter"));
  EXPECT_EQ(family_->select(at(table_centred, palm, 0, 0, "recenter")), task("lift"));
  EXPECT_EQ(family_->select(at(table_off, palm, 0, 0, "lift")), task("recenter"));
  EXPECT_EQ(family_->select(at(lifted, palm, kPi / 2, 0, "lift")), task("flip_up"));
  EXPECT_EQ(family_->select(at(lifted, palm, kPi, 0.0, "flip_up")), task("reorient"));
  EXPECT_EQ(family_->select(at(lifted, palm, kPi, 0.0, "reorient")), task("reorient"));
  // Reoriented (angle pi): perturb.
  EXPECT_EQ(family_->select(at(lifted, palm, kPi, kPi, "reorient")), task("perturb"));
  EXPECT_EQ(family_->select(at(table_off, palm, 0, 0, "perturb")), task("recenter"));
  // Dropped during reorient near the centre: lift again.
  EXPECT_EQ(family_->select(at(table_centred, palm, kPi, 0, "reorient")), task("lift"));
  // recenter -> reorient is not declared: the nearest earlier declared successor, lift.
  EXPECT_EQ(family_->select(at(lifted, palm, kPi, 0, "recenter")), task("lift"));
  TaskState stale = at(lifted, palm, kPi, 0, "flip_up");
  stale.object_valid = false;
  EXPECT_EQ(family_->select(stale), task("recenter"));
}

TEST_F(ValveFamilyTest, SelectionAlwaysReturnsADeclaredSuccessor) {
  const std::vector<std::array<double, 3>> objects = {
      {kGoalX + 0.2, kGoalY, 0.0145}, {kGoalX, kGoalY, 0.0145}, {kGoalX, kGoalY, 0.25}};
  for (const std::string& prev : family_->graph().tasks()) {
    for (const auto& o : objects) {
      for (double wrist : {0.0, kPi / 2, kPi}) {
        for (double yaw : {0.0, kPi}) {
          const TaskState s = at(o, {0, 0, 0.2}, wrist, yaw, prev);
          const int next = family_->select(s);
          EXPECT_NO_THROW(family_->graph().check_transition(family_->task_index(prev), next))
              << prev << " -> " << family_->task_name(next);
        }
      }
    }
  }
}

observation_t hand_arm_observation() {
  observation_t obs{};
  obs.n_joints = 23;
  obs.q.assign(23, 0.0);
  obs.qd.assign(23, 0.0);
  for (int h = 0; h < 16; ++h) obs.q[7 + static_cast<std::size_t>(h)] = 0.01 * h;
  obs.ee_pos[0] = 0.6;
  obs.ee_pos[1] = 0.1;
  obs.ee_pos[2] = 0.3;
  // Palm down: palm normal (palm x) = -z world, fingers (palm z) = +x world.
  const double s = std::sqrt(0.5);
  obs.ee_quat[0] = s;
  obs.ee_quat[1] = 0;
  obs.ee_quat[2] = s;  // +90 degrees about world y
  obs.ee_quat[3] = 0;
  obs.object_valid = true;
  obs.object_pos[0] = 0.775;
  obs.object_pos[1] = 0.2;
  obs.object_pos[2] = 0.05;
  obs.object_quat[0] = std::cos(0.25);  // yaw 0.5
  obs.object_quat[3] = std::sin(0.25);
  return obs;
}

TEST_F(ValveFamilyTest, StateIsInTheArenaFrameWithTheWristRollOfThePalmNormal) {
  observation_t obs = hand_arm_observation();
  TaskState s = family_->state(obs, {});
  EXPECT_NEAR(s.obj_pos_m[0], 0.1, 1e-12);  // arena centre x 0.675
  EXPECT_NEAR(s.obj_pos_m[1], 0.2, 1e-12);
  EXPECT_NEAR(s.obj_pos_m[2], 0.05, 1e-12);
  EXPECT_NEAR(s.obj_rot_rad[2], 0.5, 1e-12);
  EXPECT_NEAR(s.hand_pos_m[0], -0.075, 1e-12);
  EXPECT_NEAR(s.wrist_rot_x_rad, 0.0, 1e-9);  // palm down
  ASSERT_EQ(s.hand_q_rad.size(), 16u);
  EXPECT_DOUBLE_EQ(s.hand_q_rad[15], 0.15);
  // Turned pi about world x: palm up.
  const double w[3] = {kPi, 0, 0};
  double up[4];
  rotate_quat_world(obs.ee_quat, w, up);
  for (int i = 0; i < 4; ++i) obs.ee_quat[i] = up[i];
  EXPECT_NEAR(std::abs(family_->state(obs, {}).wrist_rot_x_rad), kPi, 1e-9);
  // The home pose (docs/models.md): palm facing +y.
  obs.ee_quat[0] = 0.0003;
  obs.ee_quat[1] = 0.7071;
  obs.ee_quat[2] = 0.7071;
  obs.ee_quat[3] = 0.0003;
  EXPECT_NEAR(family_->state(obs, {}).wrist_rot_x_rad, kPi / 2, 1e-3);
  obs.n_joints = 4;
  obs.q.resize(4);
  EXPECT_THROW(family_->state(obs, {}), FamilyError);
}

TEST_F(ValveFamilyTest, FeaturesFollowTheDocumentedLayout) {
  const TaskState s = at({0.1, 0.2, 0.05}, {0.0, 0.1, 0.3}, kPi / 2, 0.5);
  std::vector<float> f(33);
  family_->features(s, f);
  EXPECT_FLOAT_EQ(f[0], 0.1F);
  EXPECT_FLOAT_EQ(f[5], static_cast<float>(std::sin(0.5)));
  EXPECT_FLOAT_EQ(f[8], static_cast<float>(std::cos(0.5)));
  EXPECT_FLOAT_EQ(f[11], 0.3F);
  EXPECT_FLOAT_EQ(f[12], 1.0F);
  EXPECT_FLOAT_EQ(f[14], 0.22F);
  EXPECT_FLOAT_EQ(f[30], 0.1F);
  EXPECT_FLOAT_EQ(f[32], static_cast<float>(0.05 - 0.3));
  std::vector<float> wrong(32);
  EXPECT_THROW(family_->features(s, wrong), FamilyError);
}

TEST_F(ValveFamilyTest, ActionIsTheReleased22DMappingScaledOntoTheTaskBox) {
  const observation_t obs = hand_arm_observation();
  std::vector<float> a(22, 0.5F);
  a[0] = 3.0F;  // saturates at 1, the top of recenter's [-1, 1]
  const action_t r = family_->action(task("recenter"), obs, a, 0);
  ASSERT_EQ(r.n_hand, 16);
  EXPECT_NEAR(r.hand_q_target[0], 0.0 + 0.1, 1e-12);
  EXPECT_NEAR(r.hand_q_target[15], 0.15 + 0.05, 1e-12);
  EXPECT_NEAR(r.ee_pos_target[0], 0.605, 1e-12);
  EXPECT_NEAR(r.ee_pos_target[2], 0.305, 1e-12);
  EXPECT_EQ(r.enable_mask, 0b11111);
  // flip_up: rotation about world y and z is boxed to 0, about x follows the policy.
  std::fill(a.begin(), a.end(), 0.0F);
  a[19] = 1.0F;
  a[20] = 1.0F;
  a[21] = 1.0F;
  const action_t f = family_->action(task("flip_up"), obs, a, 0);
  const double w[3] = {0.03, 0, 0};
  double expected[4];
  rotate_quat_world(obs.ee_quat, w, expected);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.ee_quat_target[i], expected[i], 1e-12) << i;
}

TEST_F(ValveFamilyTest, LiftScriptsTheArmDownThenUpWhileThePolicyMovesTheFingers) {
  const observation_t obs = hand_arm_observation();
  EXPECT_EQ(family_->action_box(task("lift")).enable_mask, 0b11110);  // the policy: fingers
  const std::vector<float> a(22, 1.0F);
  const action_t down = family_->action(task("lift"), obs, a, 0);
  EXPECT_EQ(down.enable_mask, 0b11111);            // the arm follows the script
  EXPECT_NEAR(down.ee_pos_target[0], 0.6, 1e-12);  // x, y held, policy ignored
  EXPECT_NEAR(down.ee_pos_target[1], 0.1, 1e-12);
  EXPECT_NEAR(down.ee_pos_target[2], 0.29, 1e-12);                // toward 0.17 by at most 1 cm
  const action_t up = family_->action(task("lift"), obs, a, 50);  // after 20 % of 100 steps
  EXPECT_NEAR(up.ee_pos_target[2], 0.31, 1e-12);                  // toward 0.35
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(up.ee_quat_target[i], obs.ee_quat[i], 1e-12);
  EXPECT_NEAR(up.hand_q_target[4], 0.04 + 0.1, 1e-12);
}

// Data sharing between valve tasks: lift's arm follows its script, not the policy, so nothing
// it does is an output of another task (nor theirs of lift); flip_up holds the y, z rotation
// that recenter moves, so recenter's output is flip_up's only with those at 0.
TEST_F(ValveFamilyTest, RelabellingNeedsTheSameScriptAndACommandInsideTheOtherBox) {
  std::vector<float> a(22, 0.2F), out(22);
  EXPECT_FALSE(family_->relabel_action(task("lift"), a, task("recenter"), out));
  EXPECT_FALSE(family_->relabel_action(task("recenter"), a, task("lift"), out));
  EXPECT_FALSE(family_->relabel_action(task("recenter"), a, task("flip_up"), out));
  ASSERT_TRUE(family_->relabel_action(task("flip_up"), a, task("recenter"), out));
  EXPECT_EQ(out[19], 0.2F);  // x rotation: the same box
  EXPECT_EQ(out[20], 0.0F);  // flip_up commanded 0 about y whatever its output
  a[20] = 0.0F;
  a[21] = 0.0F;
  ASSERT_TRUE(family_->relabel_action(task("recenter"), a, task("flip_up"), out));
  EXPECT_EQ(out, a);
}

TEST(HandArmGroups, MatchTheRobotDescription) {
  const robot::Description d =
      robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/dhand_sawyer.yaml");
  std::vector<std::string> names;
  for (const robot::ActionGroup& g : d.action_groups) names.push_back(g.name);
  EXPECT_EQ(names, HandArmFamily::action_group_names());
  // Hand joints are the last 16, in the action's ff, mf, rf, th order (group bits 1..4).
  ASSERT_EQ(d.joints.size(), 23u);
  for (int h = 0; h < 16; ++h) {
    EXPECT_EQ(d.joints[7 + static_cast<std::size_t>(h)].action_group_index,
              HandArmFamily::hand_group_bit(h))
        << h;
  }
}

// The shipped valve.yaml with edits, written to a scratch folder as valve.yaml.
class BrokenValveYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mtrf_valve_yaml_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    std::ifstream in(kConfigDir + "/valve.yaml");
    std::ostringstream text;
    text << in.rdbuf();
    text_ = text.str();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void replace(const std::string& from, const std::string& to) {
    const std::size_t at = text_.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text_.replace(at, from.size(), to);
  }
  std::string load_error() {
    std::ofstream(dir_ / "valve.yaml") << text_;
    try {
      make_family("valve", dir_.string());
    } catch (const FamilyError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
  std::string text_;
};

TEST_F(BrokenValveYaml, ShippedTextLoads) {
  EXPECT_EQ(load_error(), "");
}

TEST_F(BrokenValveYaml, EveryErrorNamesFileKeyValueAndRule) {
  replace("success_radius_m: 0.10", "success_radius_m: -0.5");
  replace("max_ee_delta_m: 0.01", "max_ee_delta_m: fast");
  replace("goal_xy_m: [-0.025, 0.10]", "goal_xy_m: [-0.025]");
  replace("enable: [finger_ff, finger_mf, finger_rf, finger_th]",
          "enable: [finger_ff, fingers, finger_rf, finger_th]");
  const std::string file = (dir_ / "valve.yaml").string();
  const std::string what = load_error();
  EXPECT_THAT(what,
              HasSubstr(file + ": tasks.recenter.success_radius_m = -0.5: must be in [0, 1]"));
  EXPECT_THAT(what, HasSubstr(file + ": action.max_ee_delta_m = 'fast': expected a finite number"));
  EXPECT_THAT(what, HasSubstr(file + ": tasks.recenter.goal_xy_m = [-0.025]: expected a sequence "
                                     "of exactly 2 numbers"));
  EXPECT_THAT(what, HasSubstr(file + ": tasks.lift.enable = 'fingers': not an action group"));
  EXPECT_THAT(what, HasSubstr("(line "));
}

TEST_F(BrokenValveYaml, MissingAndUnknownKeysAreReported) {
  replace("lifted_z_m: 0.115", "lifted_height: 0.115");
  replace("  perturb:\n", "  perturbation:\n");
  const std::string what = load_error();
  EXPECT_THAT(what, HasSubstr("lifted_z_m: missing key"));
  EXPECT_THAT(what, HasSubstr("tasks.perturbation: unknown key (known: recenter, lift, flip_up, "
                              "reorient, perturb)"));
}

TEST_F(BrokenValveYaml, ScriptedArmMustNotBeEnabledForThePolicy) {
  replace("enable: [finger_ff, finger_mf, finger_rf, finger_th]",
          "enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]");
  EXPECT_THAT(load_error(), HasSubstr("must not enable the arm"));
}

TEST(ValveYamlFixture, SyntaxErrorNamesFileLineAndColumn) {
  const std::string dir = std::string(MTRF_SOURCE_DIR) + "/tests/host_learner/fixtures/families";
  try {
    make_family("valve", dir);
    FAIL();
  } catch (const FamilyError& e) {
    EXPECT_THAT(e.what(), ::testing::ContainsRegex("fixtures/families/valve.yaml:[0-9]+:[0-9]+: "));
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
  }
}

}  // namespace
}  // namespace mtrf::host
