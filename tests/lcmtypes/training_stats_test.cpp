#include "mtrf/msg/training_stats.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class TrainingStatsValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  training_stats_t good = testing::Factory(19).training_stats();
};

TEST_F(TrainingStatsValidation, AcceptsWellFormedStats) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(TrainingStatsValidation, RejectsMoreSuccessesThanAttempts) {
  auto m = make_training_stats({"recenter"});
  m.attempts[0] = 3;
  m.successes[0] = 4;
  EXPECT_REJECTED(m, layout, "training_stats_t.successes[0] = 4: must not exceed attempts[0] = 3");
}

TEST_F(TrainingStatsValidation, RejectsACurrentTaskOutsideTheTasks) {
  auto m = make_training_stats({"recenter", "lift"});
  m.current_task = 2;
  EXPECT_REJECTED(m, layout,
                  "training_stats_t.current_task = 2: must be a task index below n_tasks = 2");
}

TEST_F(TrainingStatsValidation, AllowsNaNLossesButNotInfinite) {
  auto m = make_training_stats({"recenter"});
  EXPECT_TRUE(validate(m, layout));  // NaN: not trained yet
  m.critic_loss[0] = std::numeric_limits<float>::infinity();
  EXPECT_REJECTED(m, layout, "must not be infinite");
}

TEST_F(TrainingStatsValidation, RejectsResetsAndEmptyNames) {
  auto m = make_training_stats({""});
  EXPECT_REJECTED(m, layout, "training_stats_t.task_name[0] = '': must not be empty");
  m = make_training_stats({"a"});
  m.resets_used = -1;
  EXPECT_REJECTED(m, layout, "training_stats_t.resets_used = -1: must be >= 0");
  m = make_training_stats({});
  EXPECT_REJECTED(m, layout, "training_stats_t.n_tasks = 0: must be >= 1");
}

}  // namespace
}  // namespace mtrf::msg
