// Specification of the basketball family (host_learner/src/host/family/basketball_family.cpp)
// with the shipped constants (host_learner/config/families/basketball.yaml): rewards and success
// predicates at hand-picked states against hand-computed numbers, the selection function on
// hand-made states, and the YAML's error reports.
#include "mtrf/host/family/basketball_family.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mtrf::host {
namespace {

const std::string kConfigDir = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families";
const std::string kYaml = kConfigDir + "/basketball.yaml";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the YAML";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' twice in the YAML";
  std::string out = text;
  if (at != std::string::npos) out.replace(at, from.size(), to);
  return out;
}

std::string load_error(const std::string& from, const std::string& to) {
  FamilyConfig config =
      FamilyConfig::from_string(replaced(read_text(kYaml), from, to), "basketball.yaml");
  try {
    BasketballFamily family(config);
  } catch (const FamilyError& e) {
    return e.what();
  }
  return "";
}

// Ball centre at p (arena frame), palm at h.
TaskState at(std::array<double, 3> p, std::array<double, 3> h = {0, 0, 0.3},
             std::string prev = "") {
  TaskState s;
  s.obj_pos_m = p;
  s.hand_pos_m = h;
  s.hand_q_rad.assign(16, 0.0);
  s.prev_task = std::move(prev);
  return s;
}

class BasketballFamilyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    FamilyConfig config(kYaml);
    family_ = std::make_unique<BasketballFamily>(config);
  }
  std::unique_ptr<BasketballFamily> family_;
};

using T = BasketballFamily::Task;
// Dunk target: rim centre (0.125, 0.25, 0.35) + 0.12 m.
const std::array<double, 3> kTarget = {0.125, 0.25, 0.47};

TEST_F(BasketballFamilyTest, RegistryLoadsTheShippedYamlWithAValidGraph) {
  std::unique_ptr<TaskFamily> family = make_family("basketball", kConfigDir);
  EXPECT_EQ(family->name(), "basketball");
  ASSERT_EQ(family->num_tasks(), 4);
  EXPECT_EQ(family->task_name(T::kDunk), "dunk");
  EXPECT_NO_THROW(family->graph().validate("basketball"));
  EXPECT_EQ(family->forward_task(), T::kDunk);
  EXPECT_NE(family->constants_json().find("\"carry_z_m\": 0.3"), std::string::npos)
      << family->constants_json();
  const std::array<double, 3> target = family_->dunk_target_m();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(target[static_cast<std::size_t>(i)], kTarget[static_cast<std::size_t>(i)], 1e-12);
}

TEST_F(BasketballFamilyTest, OnlyThePerturbTaskIsAPerturbationAndItsRewardIsZero) {
  for (int t = 0; t < family_->num_tasks(); ++t) {
    EXPECT_EQ(family_->is_perturbation(t), t == T::kPerturb) << family_->task_name(t);
  }
  EXPECT_EQ(family_->reward(T::kPerturb, at({0.3, 0.3, 0.045})), 0.0);
}

TEST_F(BasketballFamilyTest, RecenterRewardIsMinusReachMinusXyDistance) {
  EXPECT_NEAR(family_->reward(T::kRecenter, at({0.3, 0.4, 0.045}, {0.3, 0.4, 0.245})), -0.7, 1e-12);
  EXPECT_TRUE(family_->success(T::kRecenter, at({0.06, 0.07, 0.045})));
  EXPECT_FALSE(family_->success(T::kRecenter, at({0.08, 0.07, 0.045})));
}

TEST_F(BasketballFamilyTest, LiftRewardFollowsTheReleasedPickup) {
  // At the goal (0, 0, 0.45), palm 0.1 m above: -0.1 + 2 * 20 + 2 * 50.
  EXPECT_NEAR(family_->reward(T::kLift, at({0, 0, 0.45}, {0, 0, 0.55})), 139.9, 1e-9);
  EXPECT_TRUE(family_->success(T::kLift, at({0, 0, 0.45})));
  // At 0.2 m, 5 cm off (0.255 m from the goal): both bonuses, neither doubled;
  // -0.1 - 2 * 0.05 - 2 * 0.25 + 20 + 50. Below the 0.30 m carry height: not a success.
  EXPECT_NEAR(family_->reward(T::kLift, at({0.05, 0, 0.2}, {0.05, 0, 0.3})), 69.3, 1e-9);
  EXPECT_FALSE(family_->success(T::kLift, at({0.05, 0, 0.2})));
}

TEST_F(BasketballFamilyTest, DunkRewardsTheBallOverTheRim) {
  EXPECT_NEAR(family_->reward(T::kDunk, at(kTarget)), 60.0, 1e-9);
  EXPECT_TRUE(family_->success(T::kDunk, at(kTarget)));
  // 3 cm off in x, 4.5 cm high (0.054 m): small bonus only; -2 * 0.03 - 2 * 0.045 + 10.
  const TaskState off = at({kTarget[0] + 0.03, kTarget[1], kTarget[2] + 0.045});
  EXPECT_NEAR(family_->reward(T::kDunk, off), 9.85, 1e-9);
  EXPECT_FALSE(family_->success(T::kDunk, off));
  // Dropped under the hoop: -2 * 0.425 - 1.
  EXPECT_NEAR(family_->reward(T::kDunk, at({0.125, 0.25, 0.045})), -1.85, 1e-9);
}

// The 23-joint robot at rest: hand joints at 0, the palm at (0.6, 0.1, 0.3) facing down.
observation_t hand_arm_observation() {
  observation_t obs{};
  obs.n_joints = 23;
  obs.q.assign(23, 0.0);
  obs.qd.assign(23, 0.0);
  obs.ee_pos[0] = 0.6;
  obs.ee_pos[1] = 0.1;
  obs.ee_pos[2] = 0.3;
  const double s = std::sqrt(0.5);
  obs.ee_quat[0] = s;
  obs.ee_quat[2] = s;
  obs.object_valid = true;
  obs.object_quat[0] = 1;
  return obs;
}

// lift's x, y box is [-0.1, 0.1] (released slow x, y): the policy's whole [-1, 1] spans it, so a
// step of the output is a step of the command everywhere, and |a| <= 0.1 is not all it can use.
TEST_F(BasketballFamilyTest, LiftsNarrowXyBoxIsScaledOntoThePolicysWholeRange) {
  const observation_t obs = hand_arm_observation();
  std::vector<float> a(22, 0.0F);
  const double step_m = 0.01;  // action.max_ee_delta_m
  for (float x : {-1.0F, -0.5F, 0.0F, 0.5F, 1.0F}) {
    a[16] = x;
    a[17] = -x;
    const action_t r = family_->action(T::kLift, obs, a, 0);
    EXPECT_NEAR(r.ee_pos_target[0], 0.6 + 0.1 * x * step_m, 1e-12) << x;
    EXPECT_NEAR(r.ee_pos_target[1], 0.1 - 0.1 * x * step_m, 1e-12) << x;
  }
  // recenter's x box is [-1, 1]: the same output commands ten times the step.
  a[16] = 0.5F;
  EXPECT_NEAR(family_->action(T::kRecenter, obs, a, 0).ee_pos_target[0], 0.6 + 0.5 * step_m, 1e-12);
}

// Data sharing: lift's slow x, y is a command recenter can give (its box is wider); recenter's is
// one lift can give only when it is inside lift's box and rotates about none of lift's held axes.
TEST_F(BasketballFamilyTest, LiftAndRecenterOutputsAreRelabelledThroughTheirBoxes) {
  std::vector<float> lift(22, 0.0F), out(22);
  lift[16] = 1.0F;   // x: +0.1 of the step
  lift[17] = -0.5F;  // y: -0.05
  lift[21] = 0.7F;   // lift holds the z rotation at 0: any output commands 0
  ASSERT_TRUE(family_->relabel_action(T::kLift, lift, T::kRecenter, out));
  EXPECT_NEAR(out[16], 0.1F, 1e-6);
  EXPECT_NEAR(out[17], -0.05F, 1e-6);
  EXPECT_EQ(out[21], 0.0F);  // recenter's z rotation is free: the command 0 is its output 0
  EXPECT_EQ(out[0], 0.0F);   // hand joints: the same box, the output unchanged

  std::vector<float> recenter(22, 0.0F);
  recenter[16] = 0.05F;
  ASSERT_TRUE(family_->relabel_action(T::kRecenter, recenter, T::kLift, out));
  EXPECT_NEAR(out[16], 0.5F, 1e-6);
  recenter[16] = 0.5F;  // beyond lift's 0.1
  EXPECT_FALSE(family_->relabel_action(T::kRecenter, recenter, T::kLift, out));
  recenter[16] = 0.0F;
  recenter[21] = 0.3F;  // a z rotation lift holds at 0
  EXPECT_FALSE(family_->relabel_action(T::kRecenter, recenter, T::kLift, out));
}

TEST_F(BasketballFamilyTest, SelectionFollowsTheReleasedBasketGraph) {
  // Under the hoop (0.28 m from the centre): recenter; after a failed recenter: perturb.
  EXPECT_EQ(family_->select(at({0.125, 0.25, 0.045}, {}, "dunk")), T::kRecenter);
  EXPECT_EQ(family_->select(at({0.125, 0.25, 0.045}, {}, "recenter")), T::kPerturb);
  EXPECT_EQ(family_->select(at({0.125, 0.25, 0.045}, {}, "perturb")), T::kRecenter);
  // Centred, on the table or held below the carry height: lift.
  EXPECT_EQ(family_->select(at({0.05, 0, 0.045}, {}, "recenter")), T::kLift);
  EXPECT_EQ(family_->select(at({0.0, 0.05, 0.2}, {}, "lift")), T::kLift);
  // Held below the carry height away from the centre: recenter (released graph).
  EXPECT_EQ(family_->select(at({0.2, 0.0, 0.2}, {}, "lift")), T::kRecenter);
  // Above the carry height, anywhere: dunk.
  EXPECT_EQ(family_->select(at({0.0, 0.0, 0.35}, {}, "lift")), T::kDunk);
  EXPECT_EQ(family_->select(at(kTarget, {}, "dunk")), T::kDunk);
  EXPECT_EQ(family_->select(at({0.1, 0.1, 0.35}, {}, "recenter")), T::kDunk);
}

TEST_F(BasketballFamilyTest, EverySelectionIsADeclaredSuccessor) {
  const std::vector<std::array<double, 3>> places = {
      {0.125, 0.25, 0.045}, {0.05, 0, 0.045}, {0, 0.05, 0.2}, {0.2, 0, 0.2}, kTarget};
  for (int prev = -1; prev < family_->num_tasks(); ++prev) {
    for (const auto& p : places) {
      for (bool valid : {true, false}) {
        TaskState s = at(p, {}, prev < 0 ? "" : family_->task_name(prev));
        s.object_valid = valid;
        const int next = family_->select(s);
        EXPECT_NO_THROW(family_->graph().check_transition(prev, next))
            << "prev " << prev << " -> " << family_->task_name(next);
      }
    }
  }
}

TEST(BasketballFamilyConfigTest, BrokenValueIsReportedWithFileKeyAndValue) {
  const std::string error = load_error("above_rim_m: 0.12", "above_rim_m: 0.9");
  EXPECT_NE(error.find("basketball.yaml: tasks.dunk.above_rim_m = 0.9: "), std::string::npos)
      << error;
}

TEST(BasketballFamilyConfigTest, CarryHeightBelowTheDropHeightIsRefused) {
  const std::string error = load_error("carry_z_m: 0.30", "carry_z_m: 0.10");
  EXPECT_NE(error.find("basketball.yaml: carry_z_m = 0.1: must be >= drop_z_m = 0.135"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace mtrf::host
