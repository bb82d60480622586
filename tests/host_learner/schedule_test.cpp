// Schedule: which policies each method learns and which runs next.
#include "mtrf/host/schedule.hpp"

#include <gtest/gtest.h>

namespace mtrf::host {
namespace {

// A three-task cycle a -> b -> c -> a plus a perturbation task p reachable from and leading to
// every task. select() follows the cycle, or returns `forced` when set (to test the edge check).
class CycleFamily final : public TaskFamily {
 public:
  CycleFamily()
      : TaskFamily(
            "cycle",
            TaskGraph({"a", "b", "c", "p"},
                      {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {3, 0}, {1, 3}, {3, 1}, {2, 3}, {3, 2}})) {
    box_.lo.assign(2, -1.0);
    box_.hi.assign(2, 1.0);
  }
  int forced = -1;
  std::string robot_file() const override { return ""; }
  std::string scene_file() const override { return ""; }
  std::vector<std::string> columns() const override { return {"prev_task"}; }
  std::string constants_json() const override { return "{}"; }
  int obs_dim() const override { return 1; }
  int act_dim() const override { return 2; }
  void features(const TaskState&, std::span<float> out) const override { out[0] = 0; }
  TaskState state(const observation_t&, const SceneBodies&) const override { return {}; }
  double reward(int task, const TaskState&) const override { return task; }
  bool success(int, const TaskState&) const override { return false; }
  bool is_perturbation(int task) const override { return task == 3; }
  int forward_task() const override { return 2; }
  int select(const TaskState& s) const override {
    if (forced >= 0) return forced;
    if (s.prev_task.empty()) return 0;
    return (task_index(s.prev_task) + 1) % 3;
  }
  const ActionBox& action_box(int) const override { return box_; }
  action_t action(int, const observation_t&, std::span<const float>, int) const override {
    return {};
  }

 private:
  ActionBox box_;
};

TEST(Schedule, MtrfLearnsOnePolicyPerTaskAndFollowsTheSelectionFunction) {
  CycleFamily f;
  Schedule s(Method::Mtrf, f);
  ASSERT_EQ(s.slots().size(), 4U);
  EXPECT_EQ(s.slots()[1].name, "b");
  EXPECT_TRUE(s.slots()[3].novelty);  // the perturbation task learns from RND novelty
  EXPECT_FALSE(s.slots()[0].novelty);
  TaskState st;
  EXPECT_EQ(s.next(-1, st), 0);
  EXPECT_EQ(s.next(0, st), 1);
  EXPECT_EQ(s.next(2, st), 0);
}

TEST(Schedule, MtrfRefusesASelectionOutsideTheDeclaredEdges) {
  CycleFamily f;
  Schedule s(Method::Mtrf, f);
  f.forced = 2;  // a -> c is not declared
  EXPECT_THROW(s.next(0, TaskState{}), FamilyError);
  EXPECT_EQ(s.next(1, TaskState{}), 2);  // b -> c is
}

TEST(Schedule, SacRunsTheForwardTaskOnly) {
  CycleFamily f;
  Schedule s(Method::Sac, f);
  ASSERT_EQ(s.slots().size(), 1U);
  EXPECT_EQ(s.slots()[0].reward_task, 2);
  EXPECT_EQ(s.next(-1, TaskState{}), 0);
  EXPECT_EQ(s.next(0, TaskState{}), 0);
}

// The sac baseline can train another single task (host_learner train --method sac --task b);
// no other method takes one.
TEST(Schedule, SacTrainsTheTaskItIsGivenAndOtherMethodsRefuseOne) {
  CycleFamily f;
  Schedule s(Method::Sac, f, 1);
  ASSERT_EQ(s.slots().size(), 1U);
  EXPECT_EQ(s.slots()[0].name, "b");
  EXPECT_EQ(s.slots()[0].reward_task, 1);
  EXPECT_EQ(s.slots()[0].action_task, 1);
  EXPECT_EQ(s.next(0, TaskState{}), 0);
  EXPECT_THROW(Schedule(Method::Mtrf, f, 1), FamilyError);
}

TEST(Schedule, ResetControllerAlternatesForwardAndAResetRewardedByThePredecessorTask) {
  CycleFamily f;
  Schedule s(Method::ResetController, f);
  ASSERT_EQ(s.slots().size(), 2U);
  EXPECT_EQ(s.slots()[0].reward_task, 2);
  EXPECT_EQ(s.slots()[1].name, "reset");
  EXPECT_EQ(s.slots()[1].reward_task, 1);  // b leads into the forward task c
  EXPECT_EQ(s.reset_slot(), 1);
  EXPECT_EQ(s.next(-1, TaskState{}), 0);  // forward first, as Leave No Trace
  EXPECT_EQ(s.next(1, TaskState{}), 0);
  EXPECT_EQ(s.next(0, TaskState{}), 1);
}

TEST(Schedule, PerturbationAlternatesForwardAndANoveltyPolicyActingLikeThePerturbTask) {
  CycleFamily f;
  Schedule s(Method::Perturbation, f);
  ASSERT_EQ(s.slots().size(), 2U);
  EXPECT_TRUE(s.slots()[1].novelty);
  EXPECT_EQ(s.slots()[1].action_task, 3);
  EXPECT_EQ(s.next(0, TaskState{}), 1);
  EXPECT_EQ(s.next(1, TaskState{}), 0);
}

TEST(Schedule, ParsesTheFourMethodNamesAndRefusesOthers) {
  for (const char* m : {"mtrf", "sac", "reset_controller", "perturbation"})
    EXPECT_STREQ(to_string(parse_method(m)), m);
  EXPECT_THROW(parse_method("lnt"), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::host
