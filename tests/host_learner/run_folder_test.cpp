// RunFolder: a run's config is fixed once written, checkpoints become visible only when complete,
// and a failed checkpoint leaves the previous one valid.
#include "mtrf/host/run_folder.hpp"

#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace mtrf::host {
namespace {

namespace fs = std::filesystem;

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mtrf_run_folder_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static RunConfig config() {
    RunConfig c;
    c.family = "pincer";
    c.method = "mtrf";
    c.seed = 3;
    c.robots = {"pincer0"};
    c.phase_steps = 100;
    c.slots = {"grasp", "fill_drawer", "pull_open"};
    c.family_constants_json = R"({"tasks": {"grasp": {"reach_weight": 10}}})";
    return c;
  }
  fs::path dir_;
};

TEST_F(RunFolderTest, AcceptsTheSameConfigAndRefusesAChangedOneNamingTheKey) {
  RunFolder f(dir_);
  f.init_or_check(config());
  EXPECT_TRUE(fs::exists(dir_ / "config.json"));
  EXPECT_NO_THROW(RunFolder(dir_).init_or_check(config()));
  RunConfig other = config();
  other.method = "sac";
  try {
    RunFolder(dir_).init_or_check(other);
    FAIL() << "a changed method was accepted";
  } catch (const RunFolderError& e) {
    EXPECT_NE(std::string(e.what()).find("method = mtrf"), std::string::npos) << e.what();
  }
  other = config();
  other.robots = {"pincer0", "pincer1"};
  EXPECT_THROW(RunFolder(dir_).init_or_check(other), RunFolderError);
}

// A family YAML edited between a run's start and its resume would change the run's rewards
// without a trace: the resume is refused, naming family.json.
TEST_F(RunFolderTest, RefusesToResumeWithOtherFamilyConstants) {
  RunFolder(dir_).init_or_check(config());
  EXPECT_TRUE(fs::exists(dir_ / "family.json"));
  EXPECT_NO_THROW(RunFolder(dir_).init_or_check(config()));
  RunConfig edited = config();
  edited.family_constants_json = R"({"tasks": {"grasp": {"reach_weight": 20}}})";
  try {
    RunFolder(dir_).init_or_check(edited);
    FAIL() << "changed constants were accepted";
  } catch (const RunFolderError& e) {
    EXPECT_NE(std::string(e.what()).find("family.json: the family's constants differ"),
              std::string::npos)
        << e.what();
  }
  // A run folder from before family.json: the resume writes it.
  fs::remove(dir_ / "family.json");
  EXPECT_NO_THROW(RunFolder(dir_).init_or_check(edited));
  EXPECT_TRUE(fs::exists(dir_ / "family.json"));
}

TEST_F(RunFolderTest, HasNoCheckpointUntilOneIsCommitted) {
  RunFolder f(dir_);
  EXPECT_FALSE(f.latest_checkpoint().has_value());
  const fs::path c = f.begin_checkpoint(100);
  std::ofstream(c / "grasp.agent") << "x";
  EXPECT_FALSE(f.latest_checkpoint().has_value());  // written but not committed
  RunState s;
  s.env_steps = 100;
  s.phases = 1;
  s.learned_transitions = 97;
  s.skipped_transitions = 3;
  s.attempts["grasp"] = 1;
  s.successes["grasp"] = 0;
  s.robot_slot["pincer0"] = "fill_drawer";
  f.commit_checkpoint(c, s);
  ASSERT_TRUE(f.latest_checkpoint().has_value());
  EXPECT_EQ(*f.latest_checkpoint(), c);
  const RunState back = RunFolder::load_state(c);
  EXPECT_EQ(back.env_steps, 100);
  EXPECT_EQ(back.learned_transitions, 97);
  EXPECT_EQ(back.skipped_transitions, 3);
  EXPECT_EQ(back.attempts.at("grasp"), 1);
  EXPECT_EQ(back.robot_slot.at("pincer0"), "fill_drawer");
}

TEST_F(RunFolderTest, KeepsTheTwoNewestCheckpoints) {
  RunFolder f(dir_);
  for (int step : {100, 200, 300, 400}) {
    RunState s;
    s.env_steps = step;
    f.commit_checkpoint(f.begin_checkpoint(step), s);
  }
  int folders = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "checkpoints")) folders += e.is_directory();
  EXPECT_EQ(folders, 2);
  EXPECT_EQ(RunFolder::load_state(*f.latest_checkpoint()).env_steps, 400);
  EXPECT_TRUE(fs::exists(dir_ / "checkpoints" / "step-000000000300"));
}

TEST_F(RunFolderTest, AnInterruptedCheckpointLeavesThePreviousOneLatest) {
  RunFolder f(dir_);
  RunState s;
  s.env_steps = 100;
  f.commit_checkpoint(f.begin_checkpoint(100), s);
  // The next checkpoint's files were being written when the process died: never committed.
  const fs::path half = f.begin_checkpoint(200);
  std::ofstream(half / "grasp.agent") << "partial";
  EXPECT_EQ(RunFolder::load_state(*RunFolder(dir_).latest_checkpoint()).env_steps, 100);
}

TEST_F(RunFolderTest, RefusesALatestThatNamesAMissingCheckpoint) {
  RunFolder f(dir_);
  durable_write(dir_ / "checkpoints" / "LATEST", "step-000000000900\n");
  EXPECT_THROW(f.latest_checkpoint(), RunFolderError);
}

}  // namespace
}  // namespace mtrf::host
