// Specification of the `graph` and `reward` subcommands (host_learner/src/host/tools/): runs the
// built host_learner binary on the fixture tests/host_learner/fixtures/valve_states.csv and checks
// its output lines against the valve family's hand-computed selections and rewards.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kBinary = std::string(MTRF_BINARY_DIR) + "/bin/host_learner";
const std::string kStates =
    std::string(MTRF_SOURCE_DIR) + "/tests/host_learner/fixtures/valve_states.csv";

struct ToolRun {
  int exit_code = -1;
  std::vector<std::string> lines;  // stdout (and stderr when merged), one entry per line
};

ToolRun run(const std::string& args, bool merge_stderr = false) {
  const std::string cmd = kBinary + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  ToolRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) r.lines.push_back(line);
  return r;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TEST(GraphTool, PrintsTasksAndDeclaredEdges) {
  const ToolRun r = run("graph --family valve");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_EQ(r.lines[0], "tasks: recenter lift flip_up reorient perturb");
  EXPECT_THAT(r.lines, ::testing::Contains("edge: reorient -> perturb"));
  EXPECT_THAT(r.lines, ::testing::Contains("edge: perturb -> recenter"));
  EXPECT_THAT(r.lines, ::testing::Not(::testing::Contains("edge: recenter -> reorient")));
}

TEST(GraphTool, DotIsAGraphvizDigraph) {
  const ToolRun r = run("graph --family pincer_arm --dot");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_GE(r.lines.size(), 2u);
  EXPECT_EQ(r.lines.front(), "digraph \"pincer_arm\" {");
  EXPECT_EQ(r.lines.back(), "}");
  EXPECT_THAT(r.lines, ::testing::Contains("  \"pull_open\" -> \"grasp\";"));
}

TEST(GraphTool, DescribeListsTheColumnsAsACsvHeader) {
  const ToolRun r = run("graph --family pincer_arm --describe");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_EQ(r.lines[0],
            "obj_x,obj_y,obj_z,hand_x,hand_y,hand_z,wrist_rot_x,hand_q0,drawer_open,prev_task");
}

TEST(GraphTool, StatesPrintConstantsThenTheSelectedTaskPerRow) {
  const ToolRun r = run("graph --family valve --states " + kStates);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 5u);
  EXPECT_THAT(r.lines[0], StartsWith("{"));
  EXPECT_THAT(r.lines[0], HasSubstr("\"lifted_z_m\": 0.115"));
  EXPECT_THAT(r.lines[0], HasSubstr("\"center_m\": [0.675, 0]"));
  EXPECT_THAT(r.lines[0], HasSubstr("\"success_radius_m\": 0.1"));
  EXPECT_EQ(r.lines[1], "row,prev_task,selected");
  EXPECT_EQ(r.lines[2], "0,,recenter");
  EXPECT_EQ(r.lines[3], "1,recenter,lift");
  EXPECT_EQ(r.lines[4], "2,reorient,perturb");
}

TEST(RewardTool, PrintsConstantsThenRewardAndSuccessPerRow) {
  const ToolRun r = run("reward --family valve --task recenter --states " + kStates);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 5u);
  EXPECT_THAT(r.lines[0], HasSubstr("\"span_weight\": 0.03"));
  EXPECT_EQ(r.lines[1], "row,reward,success");
  const double expected[3][2] = {{-0.4, 0}, {-0.325, 1}, {-0.05, 1}};
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::string> cells = split(r.lines[2 + static_cast<std::size_t>(i)]);
    ASSERT_EQ(cells.size(), 3u) << r.lines[2 + static_cast<std::size_t>(i)];
    EXPECT_EQ(cells[0], std::to_string(i));
    EXPECT_NEAR(std::stod(cells[1]), expected[i][0], 1e-9) << i;
    EXPECT_EQ(std::stoi(cells[2]), static_cast<int>(expected[i][1])) << i;
  }
}

TEST(Tools, ErrorsExitWithCodeOneAndAMessage) {
  const ToolRun unknown = run("graph --family teapot", true);
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_THAT(unknown.lines, ::testing::Contains(HasSubstr("no task family 'teapot'")));
  const ToolRun wrong_columns =
      run("reward --family pincer_arm --task grasp --states " + kStates, true);
  EXPECT_EQ(wrong_columns.exit_code, 1);
  EXPECT_THAT(wrong_columns.lines, ::testing::Contains(HasSubstr("missing column drawer_open")));
  const ToolRun no_task = run("reward --family valve --task juggle --states " + kStates, true);
  EXPECT_EQ(no_task.exit_code, 1);
  EXPECT_THAT(no_task.lines, ::testing::Contains(HasSubstr("no task 'juggle'")));
}

}  // namespace
