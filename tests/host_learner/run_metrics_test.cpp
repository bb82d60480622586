// RunMetrics: one parseable JSON line per phase and summary, success over a window of phases.
#include "mtrf/host/run_metrics.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace mtrf::host {
namespace {

namespace fs = std::filesystem;

std::vector<YAML::Node> lines(const fs::path& p) {
  std::vector<YAML::Node> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(YAML::Load(l));
  return out;
}

TEST(RunMetrics, WritesPhaseAndSummaryLinesWithWindowedSuccessAndTaskFrequency) {
  const fs::path path = fs::temp_directory_path() / ("mtrf_metrics_" + std::to_string(getpid()));
  fs::remove(path);
  {
    RunMetrics m(path.string(), {"grasp", "fill"}, 4, 1000, 0);
    // grasp: 6 phases, the last 4 of which are 3 successes; fill: 2 phases, none successful.
    const bool grasp_outcomes[] = {false, false, true, false, true, true};
    std::int64_t step = 0;
    for (bool ok : grasp_outcomes) {
      step += 100;
      m.phase({"pincer0", step, step / 100, 0, "fill", -1.5, ok, 100, false}, 0);
    }
    for (int k = 0; k < 2; ++k) {
      step += 100;
      m.phase({"pincer0", step, step / 100, 1, "grasp", -2.0, false, 100, false}, 0);
    }
    EXPECT_DOUBLE_EQ(m.success_rate(0), 0.75);
    EXPECT_DOUBLE_EQ(m.success_rate(1), 0.0);
    RunState s;
    s.env_steps = step;
    m.summary(s, {600, 200});
    m.stopped(step, "controller faulted (\"reply timeout\")");
  }
  const auto l = lines(path);
  ASSERT_EQ(l.size(), 10U);
  EXPECT_EQ(l[0]["type"].as<std::string>(), "phase");
  EXPECT_EQ(l[0]["task"].as<std::string>(), "grasp");
  EXPECT_EQ(l[0]["prev_task"].as<std::string>(), "fill");
  EXPECT_DOUBLE_EQ(l[0]["return"].as<double>(), -1.5);
  EXPECT_FALSE(l[0]["success"].as<bool>());
  EXPECT_EQ(l[0]["resets_used"].as<int>(), 0);
  const YAML::Node& s = l[8];
  EXPECT_EQ(s["type"].as<std::string>(), "summary");
  EXPECT_EQ(s["env_step"].as<int>(), 800);
  EXPECT_DOUBLE_EQ(s["success_rate"]["grasp"].as<double>(), 0.75);
  EXPECT_DOUBLE_EQ(s["task_frequency"]["grasp"].as<double>(), 0.75);  // 6 of 8 phases
  EXPECT_DOUBLE_EQ(s["task_frequency"]["fill"].as<double>(), 0.25);
  EXPECT_EQ(s["buffer"]["grasp"].as<int>(), 600);
  EXPECT_EQ(l[9]["type"].as<std::string>(), "stopped");
  EXPECT_NE(l[9]["reason"].as<std::string>().find("reply timeout"), std::string::npos);
  fs::remove(path);
}

TEST(RunMetrics, SummaryCarriesTheLinkCountsOfTheHost) {
  const fs::path path = fs::temp_directory_path() / ("mtrf_metrics3_" + std::to_string(getpid()));
  fs::remove(path);
  {
    RunMetrics m(path.string(), {"grasp"}, 4, 1000, 0);
    RunState s;
    s.env_steps = 200;
    LinkCounts link;
    link.observations_missed = 3;
    link.observation_duplicates = 5;
    link.actions_not_applied = 4;
    m.summary(s, {100}, link, 7);
  }
  const auto l = lines(path);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_EQ(l[0]["link"]["observations_missed"].as<int>(), 3);
  EXPECT_EQ(l[0]["link"]["observation_duplicates"].as<int>(), 5);
  EXPECT_EQ(l[0]["link"]["actions_not_applied"].as<int>(), 4);
  EXPECT_EQ(l[0]["link"]["resumes"].as<int>(), 7);
  fs::remove(path);
}

TEST(RunMetrics, SummaryCarriesEveryTasksTemperature) {
  const fs::path path = fs::temp_directory_path() / ("mtrf_metrics4_" + std::to_string(getpid()));
  fs::remove(path);
  {
    RunMetrics m(path.string(), {"grasp", "fill"}, 4, 1000, 0);
    RunState s;
    s.env_steps = 500;
    m.summary(s, {300, 200}, {}, 0, {}, {0.71, 1.0});
    EXPECT_THROW(m.summary(s, {300, 200}, {}, 0, {}, {0.5}), std::invalid_argument);
  }
  const auto l = lines(path);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_DOUBLE_EQ(l[0]["alpha"]["grasp"].as<double>(), 0.71);
  EXPECT_DOUBLE_EQ(l[0]["alpha"]["fill"].as<double>(), 1.0);
  fs::remove(path);
}

TEST(RunMetrics, SuccessRateIsUndefinedBeforeATaskRan) {
  const fs::path path = fs::temp_directory_path() / ("mtrf_metrics2_" + std::to_string(getpid()));
  RunMetrics m(path.string(), {"grasp"}, 4, 1000, 0);
  EXPECT_TRUE(std::isnan(m.success_rate(0)));
  fs::remove(path);
}

}  // namespace
}  // namespace mtrf::host
