// Policies::store (host_learner/src/host/train/policies.cpp): where a stored transition goes.
// Without data sharing only the acting policy's buffer grows (the paper's schedule). With it,
// every policy that learns from a family task reward gets the transition too, rewarded with its
// own task's reward of the state reached and with the action as its own output; RND novelty
// policies get only their own; a policy that could not have commanded what was done gets
// nothing; and every policy that stored it owes its updates.
#include "mtrf/host/policies.hpp"

#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/host/run_folder.hpp"
#include "mtrf/host/schedule.hpp"

namespace mtrf::host {
namespace {

namespace fs = std::filesystem;

// Tasks a, b, c and the perturbation task p; two action coordinates. c moves x only within
// [-0.1, 0.1]. Task t's reward of a state is 10 t + the object's x, so each relabelled reward
// says whose it is.
class ShareFamily final : public TaskFamily {
 public:
  ShareFamily() : TaskFamily("share", TaskGraph({"a", "b", "c", "p"}, {})) {
    boxes_.assign(4, ActionBox{{-1.0, -1.0}, {1.0, 1.0}, 1});
    boxes_[2].lo[0] = -0.1;
    boxes_[2].hi[0] = 0.1;
  }
  std::string robot_file() const override { return ""; }
  std::string scene_file() const override { return ""; }
  std::vector<std::string> columns() const override { return {}; }
  std::string constants_json() const override { return "{}"; }
  int obs_dim() const override { return 2; }
  int act_dim() const override { return 2; }
  void features(const TaskState&, std::span<float> out) const override { out[0] = out[1] = 0; }
  TaskState state(const observation_t&, const SceneBodies&) const override { return {}; }
  double reward(int task, const TaskState& s) const override {
    return 10.0 * task + s.obj_pos_m[0];
  }
  bool success(int, const TaskState&) const override { return false; }
  bool is_perturbation(int task) const override { return task == 3; }
  int forward_task() const override { return 2; }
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

class PoliciesStore : public ::testing::Test {
 protected:
  PoliciesStore()
      : dir_(fs::temp_directory_path() /
             ("mtrf_policies_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())),
        schedule_(Method::Mtrf, family_) {
    fs::remove_all(dir_);
    sac::SacConfig c = sac::SacConfig::released_mtrf(2, 2);
    c.hidden = {8, 8};
    c.batch_size = 2;
    c.replay_capacity = 100;
    c.initial_random_steps = 0;
    c.seed = 3;
    RndConfig rnd;
    rnd.hidden = {8};
    rnd.embedding_dim = 4;
    rnd.batch_size = 2;
    folder_ = std::make_unique<RunFolder>(dir_);
    policies_ = std::make_unique<Policies>(schedule_, *folder_, c, rnd);
    next_.obj_pos_m = {0.25, 0, 0};
  }
  ~PoliciesStore() override {
    policies_.reset();
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  // Stores (f, a, reward, f_next) of a step of `acting`; returns the slots that stored it.
  std::vector<int> store(int acting, std::vector<float> a, double reward, bool share) {
    std::vector<int> stored;
    policies_->store(family_, acting, f_, a, reward, next_, f_next_, share, stored);
    return stored;
  }
  std::int64_t size(int slot) { return policies_->learner(slot).replay().size(); }
  sac::TransitionView last(int slot) {
    const auto& replay = policies_->learner(slot).replay();
    return replay.at(replay.size() - 1);
  }

  fs::path dir_;
  ShareFamily family_;
  Schedule schedule_;
  std::unique_ptr<RunFolder> folder_;
  std::unique_ptr<Policies> policies_;
  TaskState next_;
  std::vector<float> f_ = {1.0F, 2.0F}, f_next_ = {3.0F, 4.0F};
};

TEST_F(PoliciesStore, WithoutSharingOnlyTheActingPolicysBufferGrows) {
  EXPECT_EQ(store(1, {0.3F, -0.2F}, -1.5, false), (std::vector<int>{1}));
  EXPECT_EQ(size(0), 0);
  EXPECT_EQ(size(1), 1);
  EXPECT_EQ(size(2), 0);
  EXPECT_EQ(size(3), 0);
  EXPECT_FLOAT_EQ(last(1).reward, -1.5F);
}

TEST_F(PoliciesStore, WithSharingEveryTaskRewardPolicyStoresItWithItsOwnReward) {
  // a acts: (0.05, 0.3) commands x = 0.05, which c commands with its output 0.5.
  EXPECT_EQ(store(0, {0.05F, 0.3F}, -7.0, true), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(size(3), 0);                   // p learns from RND novelty, not from a task reward
  EXPECT_FLOAT_EQ(last(0).reward, -7.0F);  // the acting policy's own reward, as given
  EXPECT_FLOAT_EQ(last(1).reward, static_cast<float>(family_.reward(1, next_)));  // 10.25
  EXPECT_FLOAT_EQ(last(2).reward, 20.25F);
  for (int slot : {0, 1, 2}) {
    const sac::TransitionView t = last(slot);
    EXPECT_EQ(std::vector<float>(t.obs.begin(), t.obs.end()), f_) << slot;
    EXPECT_EQ(std::vector<float>(t.next_obs.begin(), t.next_obs.end()), f_next_) << slot;
    EXPECT_FALSE(t.done);
  }
  EXPECT_FLOAT_EQ(last(1).action[0], 0.05F);
  EXPECT_NEAR(last(2).action[0], 0.5F, 1e-6);
  EXPECT_FLOAT_EQ(last(2).action[1], 0.3F);
}

TEST_F(PoliciesStore, EveryLearnableStepGrowsEachSharingBufferByOne) {
  for (int k = 1; k <= 5; ++k) {
    store(k % 3, {0.01F * static_cast<float>(k), 0.0F}, 0.0, true);
    for (int slot : {0, 1, 2}) EXPECT_EQ(size(slot), k) << "slot " << slot << " after " << k;
  }
}

TEST_F(PoliciesStore, APolicyThatCannotCommandWhatWasDoneDoesNotGetIt) {
  // x = 0.5 lies outside c's [-0.1, 0.1]: c could not have done this step.
  EXPECT_EQ(store(0, {0.5F, 0.0F}, 0.0, true), (std::vector<int>{0, 1}));
  EXPECT_EQ(size(2), 0);
}

TEST_F(PoliciesStore, ANoveltyPolicysStepsTeachTheTaskPolicies) {
  EXPECT_EQ(store(3, {0.0F, 0.0F}, 0.8, true), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_FLOAT_EQ(last(3).reward, 0.8F);  // its novelty
  EXPECT_FLOAT_EQ(last(0).reward, 0.25F);
}

TEST_F(PoliciesStore, EveryPolicyThatStoredItOwesItsUpdates) {
  store(0, {0.0F, 0.0F}, 0.0, true);
  const std::vector<int> stored = store(1, {0.0F, 0.0F}, 0.0, true);  // a batch of 2 each now
  ASSERT_EQ(stored, (std::vector<int>{0, 1, 2}));
  for (int slot : stored) EXPECT_EQ(policies_->learner(slot).train(), 1) << slot;
  EXPECT_EQ(policies_->learner(3).train(), 0);
}

}  // namespace
}  // namespace mtrf::host
