// Specification of TaskGraph (host_learner/src/host/family/task_graph.cpp) and the family
// registry (families.cpp): reset-free training refuses a graph with a dead end and names it; a
// transition outside the declared edges is an error; every shipped family loads. And the action
// box map every family shares: a policy output is scaled onto its task's box, never clipped, and
// data sharing re-expresses one task's output as another's only where that task can command it.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mtrf/host/task_family.hpp"

namespace mtrf::host {
namespace {

using ::testing::HasSubstr;

const std::string kConfigDir = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/families";

std::string validate_error(const TaskGraph& g) {
  try {
    g.validate("toy");
  } catch (const FamilyError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskGraph, StronglyConnectedGraphValidates) {
  const TaskGraph cycle({"a", "b", "c"}, {{0, 1}, {1, 2}, {2, 0}});
  EXPECT_NO_THROW(cycle.validate("toy"));
  const TaskGraph single({"only"}, {});
  EXPECT_NO_THROW(single.validate("toy"));
}

TEST(TaskGraph, DeadEndIsNamedWithTheTaskItCannotReachAndTheDeclaredEdges) {
  // c only loops on itself: nothing leads back from it.
  const TaskGraph g({"a", "b", "c"}, {{0, 1}, {1, 2}, {2, 2}, {1, 0}});
  const std::string what = validate_error(g);
  EXPECT_THAT(what, HasSubstr("family 'toy': task 'c' cannot reach 'a' through declared edges"));
  EXPECT_THAT(what, HasSubstr("(declared: a->b, b->c, c->c, b->a)"));
}

TEST(TaskGraph, UnreachableTaskIsADeadEndToo) {
  // Nothing leads to c, and c leads nowhere.
  const TaskGraph g({"a", "b", "c"}, {{0, 1}, {1, 0}});
  EXPECT_THAT(validate_error(g), HasSubstr("task 'c' cannot reach 'a'"));
}

TEST(TaskGraph, CheckTransitionRefusesUndeclaredEdges) {
  const TaskGraph g({"a", "b", "c"}, {{0, 1}, {1, 2}, {2, 0}});
  EXPECT_NO_THROW(g.check_transition(0, 1));
  EXPECT_NO_THROW(g.check_transition(-1, 2));  // the first phase may start anywhere
  try {
    g.check_transition(0, 2);
    FAIL() << "a -> c is not declared";
  } catch (const FamilyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'a' -> 'c' is not a declared edge"));
    EXPECT_THAT(e.what(), HasSubstr("declared successors of 'a': b"));
  }
  EXPECT_THROW(g.check_transition(0, 3), FamilyError);
  EXPECT_THROW(g.check_transition(-1, -1), FamilyError);
  EXPECT_TRUE(g.has_edge(2, 0));
  EXPECT_FALSE(g.has_edge(0, 0));
}

TEST(TaskGraph, ConstructorRefusesBadTasksAndEdges) {
  EXPECT_THROW(TaskGraph({}, {}), FamilyError);
  EXPECT_THROW(TaskGraph({"a", "a"}, {}), FamilyError);
  EXPECT_THROW(TaskGraph({"a", "b"}, {{0, 2}}), FamilyError);
  EXPECT_THROW(TaskGraph({"a", "b"}, {{-1, 0}}), FamilyError);
}

TEST(TaskGraph, DotListsEveryTaskAndEdge) {
  const TaskGraph g({"a", "b"}, {{0, 1}, {1, 0}});
  EXPECT_EQ(g.dot("toy"),
            "digraph \"toy\" {\n  \"a\";\n  \"b\";\n  \"a\" -> \"b\";\n"
            "  \"b\" -> \"a\";\n}\n");
}

TEST(Families, EveryShippedFamilyLoadsWithAStronglyConnectedGraph) {
  const std::vector<std::string> names = family_names();
  EXPECT_THAT(names, ::testing::Contains("valve"));
  EXPECT_THAT(names, ::testing::Contains("pincer"));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    std::unique_ptr<TaskFamily> family;
    ASSERT_NO_THROW(family = make_family(name, kConfigDir));
    EXPECT_EQ(family->name(), name);
    EXPECT_NO_THROW(family->graph().validate(name));
    EXPECT_GE(family->forward_task(), 0);
    EXPECT_LT(family->forward_task(), family->num_tasks());
    for (int t = 0; t < family->num_tasks(); ++t) {
      const ActionBox& box = family->action_box(t);
      EXPECT_EQ(box.lo.size(), static_cast<std::size_t>(family->act_dim()));
      EXPECT_EQ(box.hi.size(), static_cast<std::size_t>(family->act_dim()));
      EXPECT_NE(box.enable_mask, 0) << family->task_name(t) << " moves nothing";
    }
  }
}

TEST(Families, UnknownFamilyOrTaskIsNamedWithTheKnownOnes) {
  try {
    make_family("teapot", kConfigDir);
    FAIL();
  } catch (const FamilyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no task family 'teapot' (known: valve"));
  }
  const auto valve = make_family("valve", kConfigDir);
  try {
    valve->task_index("juggle");
    FAIL();
  } catch (const FamilyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no task 'juggle' (tasks: recenter, lift, flip_up, reorient, "
                                    "perturb)"));
  }
  EXPECT_THROW(make_family("valve", "/nonexistent"), FamilyError);
}

TEST(ScaleToBox, MapsMinusOneToLoOneToHiAndZeroToTheMidpoint) {
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, -1.0F), -0.1);
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, 1.0F), 0.3);
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, 0.0F), 0.1);
  // Linear in between: half way from the midpoint to hi, not the value clipped into the box.
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, 0.5F), 0.2);
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.1, 0.5F), 0.05);  // clipping would give 0.1
}

TEST(ScaleToBox, FullBoxIsTheIdentityAndAFlatBoxItsConstant) {
  for (float a : {-1.0F, -0.37F, 0.0F, 0.123456F, 1.0F})
    EXPECT_EQ(scale_to_box(-1.0, 1.0, a), static_cast<double>(a)) << a;  // exactly
  for (float a : {-1.0F, 0.0F, 0.8F}) EXPECT_EQ(scale_to_box(0.0, 0.0, a), 0.0) << a;
  for (float a : {-1.0F, 0.0F, 0.8F}) EXPECT_DOUBLE_EQ(scale_to_box(0.4, 0.4, a), 0.4) << a;
}

TEST(ScaleToBox, OutOfRangeOutputsSaturateAndNonFiniteOnesCountAsZero) {
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, 7.0F), 0.3);
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, -7.0F), -0.1);
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, std::numeric_limits<float>::quiet_NaN()), 0.1);
  EXPECT_DOUBLE_EQ(scale_to_box(-0.1, 0.3, std::numeric_limits<float>::infinity()), 0.1);
}

TEST(ScaleToBox, WholeActionMapsEachCoordinateThroughItsOwnBounds) {
  ActionBox box;
  box.lo = {-1.0, -0.1, 0.0};
  box.hi = {1.0, 0.1, 0.0};
  const std::vector<float> a = {0.25F, -1.0F, 1.0F};
  std::vector<double> u(3);
  scale_to_box(box, a, u);
  EXPECT_DOUBLE_EQ(u[0], 0.25);
  EXPECT_DOUBLE_EQ(u[1], -0.1);
  EXPECT_DOUBLE_EQ(u[2], 0.0);
  std::vector<double> short_u(2);
  EXPECT_THROW(scale_to_box(box, a, short_u), FamilyError);
}

// Three tasks with two action coordinates: `full` [-1, 1]^2, `narrow` x in [-0.1, 0.1] with y
// held at 0, and `other_mask` the full box moving another action group.
class BoxFamily final : public TaskFamily {
 public:
  BoxFamily() : TaskFamily("boxes", TaskGraph({"full", "narrow", "other_mask"}, {})) {
    boxes_.resize(3);
    boxes_[0] = {{-1.0, -1.0}, {1.0, 1.0}, 1};
    boxes_[1] = {{-0.1, 0.0}, {0.1, 0.0}, 1};
    boxes_[2] = {{-1.0, -1.0}, {1.0, 1.0}, 2};
  }
  std::string robot_file() const override { return ""; }
  std::string scene_file() const override { return ""; }
  std::vector<std::string> columns() const override { return {}; }
  std::string constants_json() const override { return "{}"; }
  int obs_dim() const override { return 1; }
  int act_dim() const override { return 2; }
  void features(const TaskState&, std::span<float> out) const override { out[0] = 0; }
  TaskState state(const observation_t&, const SceneBodies&) const override { return {}; }
  double reward(int, const TaskState&) const override { return 0; }
  bool success(int, const TaskState&) const override { return false; }
  bool is_perturbation(int) const override { return false; }
  int forward_task() const override { return 0; }
  int select(const TaskState&) const override { return 0; }
  const ActionBox& action_box(int task) const override {
    return boxes_.at(static_cast<std::size_t>(task));
  }
  action_t action(int, const observation_t&, std::span<const float>, int) const override {
    return {};
  }

 private:
  std::vector<ActionBox> boxes_;
};

TEST(RelabelAction, SameBoxGivesTheOutputBackUnchanged) {
  const BoxFamily f;
  const std::vector<float> a = {0.3F, -0.7F};
  std::vector<float> out(2);
  ASSERT_TRUE(f.relabel_action(0, a, 0, out));
  EXPECT_EQ(out, a);
}

TEST(RelabelAction, ANarrowBoxCommandIsTheFullBoxOutputThatCommandsTheSame) {
  const BoxFamily f;
  // narrow: x = 0.5 -> command 0.05, y held at 0. The full box commands that with (0.05, 0).
  std::vector<float> out(2);
  ASSERT_TRUE(f.relabel_action(1, std::vector<float>{0.5F, 0.9F}, 0, out));
  EXPECT_NEAR(out[0], 0.05F, 1e-7);
  EXPECT_EQ(out[1], 0.0F);
}

TEST(RelabelAction, AFullBoxCommandInsideTheNarrowBoxIsScaledUpToIt) {
  const BoxFamily f;
  std::vector<float> out(2);
  // (0.05, 0) is inside narrow's box: its output is (0.5, 0); y is held, so 0 stands for any.
  ASSERT_TRUE(f.relabel_action(0, std::vector<float>{0.05F, 0.0F}, 1, out));
  EXPECT_NEAR(out[0], 0.5F, 1e-6);
  EXPECT_EQ(out[1], 0.0F);
}

TEST(RelabelAction, ACommandTheOtherTaskCannotGiveIsNotRelabelled) {
  const BoxFamily f;
  std::vector<float> out(2);
  EXPECT_FALSE(f.relabel_action(0, std::vector<float>{0.5F, 0.0F}, 1, out));  // x beyond 0.1
  EXPECT_FALSE(f.relabel_action(0, std::vector<float>{0.0F, 0.2F}, 1, out));  // y not held at 0
  EXPECT_FALSE(f.relabel_action(0, std::vector<float>{0.0F, 0.0F}, 2, out));  // another group
  EXPECT_THROW(f.relabel_action(0, std::vector<float>{0.0F}, 1, out), FamilyError);
}

}  // namespace
}  // namespace mtrf::host
