// load_description() rejects every kind of broken file with one line per problem that names the
// file, the key path, the value and the rule, and reports all problems of a file at once.
// Fixtures: tests/robot_description/broken/*.yaml, each minimal.yaml with the fault its name says.
#include "mtrf/robot_description/loader.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "test_paths.hpp"

namespace mtrf::robot {
namespace {

using testing::broken_fixture;
using testing::read_text;
using testing::source_path;

// The error lines load_description(path) throws; fails the test when it does not throw.
std::vector<std::string> errors_of_file(const std::string& path) {
  try {
    load_description(path);
  } catch (const ConfigError& e) {
    return e.errors();
  }
  ADD_FAILURE() << path << " loaded without error";
  return {};
}

// The error lines for minimal.yaml with `from` replaced by `to`, loaded as "mem.yaml".
std::vector<std::string> errors_with(const std::string& from, const std::string& to) {
  std::string text = read_text(source_path("tests/robot_description/minimal.yaml"));
  const std::size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' not in minimal.yaml";
    return {};
  }
  text.replace(at, from.size(), to);
  try {
    load_description_from_string(text, "mem.yaml");
  } catch (const ConfigError& e) {
    return e.errors();
  }
  ADD_FAILURE() << "replacing '" << from << "' by '" << to << "' loaded without error";
  return {};
}

// The fixture's path as it appears at the start of each message.
std::string fixture(const std::string& name) {
  return broken_fixture(name);
}

TEST(LoadDescription, AcceptsTheMinimalBaseOfTheFixtures) {
  const Description d = load_description(source_path("tests/robot_description/minimal.yaml"));
  EXPECT_EQ(d.n_joints(), 2);
  EXPECT_EQ(d.joints[1].bus_index, 0);
  EXPECT_EQ(d.joints[1].action_group_index, 1);
  EXPECT_DOUBLE_EQ(d.buses[0].max_load, 0.70);  // default when absent
}

TEST(LoadDescription, ReportsAMissingKeyWithItsFullPath) {
  EXPECT_EQ(errors_of_file(fixture("missing_key")),
            std::vector<std::string>{fixture("missing_key") +
                                     ": joints[1].gains.kp_Nm_per_rad: missing key (line 69)"});
}

TEST(LoadDescription, ReportsAStringWhereANumberBelongs) {
  EXPECT_EQ(errors_of_file(fixture("wrong_type")),
            std::vector<std::string>{
                fixture("wrong_type") +
                ": joints[0].limits.velocity_rad_s = 'fast': expected a number (line 43)"});
}

TEST(LoadDescription, ReportsANegativeGainWithItsValueAndRule) {
  EXPECT_EQ(
      errors_of_file(fixture("negative_limit")),
      std::vector<std::string>{fixture("negative_limit") +
                               ": joints[1].gains.kp_Nm_per_rad = -3: must be > 0 (line 69)"});
}

TEST(LoadDescription, ReportsAPositionMinimumAboveTheMaximum) {
  EXPECT_EQ(errors_of_file(fixture("position_min_above_max")),
            std::vector<std::string>{
                fixture("position_min_above_max") +
                ": joints[0].limits.position_min_rad = 2.5: must be < position_max_rad (1.2) "
                "(line 40)"});
}

TEST(LoadDescription, ReportsAWorkspaceBoxMinimumAboveTheMaximum) {
  EXPECT_EQ(errors_of_file(fixture("workspace_min_above_max")),
            std::vector<std::string>{
                fixture("workspace_min_above_max") +
                ": workspace.min_m[2] = 0.7: must be < workspace.max_m[2] (0.5) (line 26)"});
}

TEST(LoadDescription, ReportsADuplicateJointName) {
  EXPECT_EQ(errors_of_file(fixture("duplicate_joint")),
            std::vector<std::string>{
                fixture("duplicate_joint") +
                ": joints[1].name = 'shoulder': duplicate of joints[0].name (line 52)"});
}

TEST(LoadDescription, ReportsADuplicateNodeIdOnOneBus) {
  EXPECT_EQ(errors_of_file(fixture("duplicate_node_id")),
            std::vector<std::string>{fixture("duplicate_node_id") +
                                     ": joints[1].node_id = 1: duplicate on bus 'main' "
                                     "(joints[0] 'shoulder' has it) (line 56)"});
}

TEST(LoadDescription, ReportsAnUnknownBusAndListsTheKnownOnes) {
  EXPECT_EQ(errors_of_file(fixture("unknown_bus")),
            std::vector<std::string>{fixture("unknown_bus") +
                                     ": joints[1].bus = 'mian': unknown bus (known: main) "
                                     "(line 55)"});
}

TEST(LoadDescription, ReportsAnUnknownActionGroupAndListsTheKnownOnes) {
  EXPECT_EQ(errors_of_file(fixture("unknown_action_group")),
            std::vector<std::string>{fixture("unknown_action_group") +
                                     ": joints[1].action_group = 'gripper': unknown action group "
                                     "(known: arm, grip) (line 54)"});
}

TEST(LoadDescription, ReportsYamlSyntaxErrorsWithFileLineAndColumn) {
  EXPECT_EQ(errors_of_file(fixture("bad_syntax")),
            std::vector<std::string>{fixture("bad_syntax") +
                                     ":28:7: YAML syntax error: end of sequence flow not found"});
}

TEST(LoadDescription, ReportsAMisspeltKeyWithASuggestion) {
  const std::vector<std::string> errors = errors_of_file(fixture("unknown_key"));
  EXPECT_EQ(errors, (std::vector<std::string>{
                        fixture("unknown_key") + ": joints[1].limits: missing key (line 52)",
                        fixture("unknown_key") +
                            ": joints[1].limtis: unknown key (did you mean 'limits'?) (line 58)"}));
}

TEST(LoadDescription, ReportsEveryFaultOfAFileTogetherInFileOrder) {
  const std::string f = fixture("several_faults");
  EXPECT_EQ(
      errors_of_file(f),
      (std::vector<std::string>{
          f + ": rates.control_hz = 1000: must be a multiple of rates.policy_hz (30) (line 5)",
          f + ": joints[0].limits.velocity_rad_s = 'fast': expected a number (line 43)",
          f + ": joints[1].action_group = 'gripper': unknown action group (known: arm, grip) "
              "(line 54)",
          f + ": joints[1].gains.kp_Nm_per_rad = -3: must be > 0 (line 69)"}));
}

TEST(LoadDescription, WhatJoinsAllErrorLinesWithNewlines) {
  try {
    load_description(fixture("several_faults"));
    FAIL() << "several_faults.yaml loaded";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 3);
    EXPECT_NE(what.find("must be > 0 (line 69)"), std::string::npos);
  }
}

TEST(LoadDescription, ReportsAFileThatCannotBeOpened) {
  EXPECT_EQ(errors_of_file("/nonexistent/robot.yaml"),
            std::vector<std::string>{
                "/nonexistent/robot.yaml: cannot open robot description (No such file or "
                "directory)"});
}

TEST(LoadDescription, DoesNotRequireTheModelFilesToExist) {
  // minimal.yaml names models/minimal/robot.xml, which does not exist.
  EXPECT_NO_THROW(load_description(source_path("tests/robot_description/minimal.yaml")));
}

// Rules without a fixture of their own: minimal.yaml with one substitution.

TEST(LoadDescriptionRules, HomeMustLieInsideTheRangeLessTheSoftMargin) {
  EXPECT_EQ(errors_with("home_rad: 0.2", "home_rad: 0.99"),
            std::vector<std::string>{"mem.yaml: joints[1].home_rad = 0.99: must be within the "
                                     "position range less the soft margin [0.05, 0.95] (line 57)"});
}

TEST(LoadDescriptionRules, AHoldingBrakeIsOptionalAndNeverNegative) {
  const std::string path = source_path("tests/robot_description/minimal.yaml");
  for (const auto& j : load_description(path).joints) EXPECT_EQ(j.holding_brake_Nm, 0.0) << j.name;
  EXPECT_EQ(errors_with("home_rad: 0.2", "home_rad: 0.2\n    holding_brake_Nm: -1"),
            std::vector<std::string>{
                "mem.yaml: joints[1].holding_brake_Nm = -1: must be >= 0 (line 58)"});
}

TEST(LoadDescriptionRules, SoftMarginMustBeLessThanHalfTheRange) {
  EXPECT_EQ(errors_with("soft_margin_rad: 0.05\n      velocity_rad_s: 4.0",
                        "soft_margin_rad: 0.5\n      velocity_rad_s: 4.0"),
            std::vector<std::string>{"mem.yaml: joints[1].limits.soft_margin_rad = 0.5: must be "
                                     "< half the position range (0.5) (line 61)"});
}

TEST(LoadDescriptionRules, ZeroLimitIsRejected) {
  EXPECT_EQ(errors_with("jerk_rad_s3: 80.0", "jerk_rad_s3: 0"),
            std::vector<std::string>{
                "mem.yaml: joints[0].limits.jerk_rad_s3 = 0: must be > 0 (line 45)"});
}

TEST(LoadDescriptionRules, NonFiniteNumberIsRejected) {
  EXPECT_EQ(errors_with("torque_Nm: 5.0", "torque_Nm: .inf"),
            std::vector<std::string>{
                "mem.yaml: joints[0].limits.torque_Nm = .inf: must be finite (line 46)"});
}

TEST(LoadDescriptionRules, NullValueIsAWrongType) {
  EXPECT_EQ(errors_with("kd_Nm_s_per_rad: 0.5", "kd_Nm_s_per_rad:"),
            std::vector<std::string>{
                "mem.yaml: joints[0].gains.kd_Nm_s_per_rad = null: expected a number (line 51)"});
}

TEST(LoadDescriptionRules, NodeIdMustBeAValidCanNodeId) {
  EXPECT_EQ(errors_with("node_id: 2", "node_id: 128"),
            std::vector<std::string>{
                "mem.yaml: joints[1].node_id = 128: must be in [1, 127] (CAN node id) (line 56)"});
  EXPECT_EQ(
      errors_with("node_id: 2", "node_id: 2.5"),
      std::vector<std::string>{"mem.yaml: joints[1].node_id = 2.5: expected an integer (line 56)"});
}

TEST(LoadDescriptionRules, ControlRateMustBeAMultipleOfThePolicyRate) {
  EXPECT_EQ(errors_with("policy_hz: 10", "policy_hz: 30"),
            std::vector<std::string>{"mem.yaml: rates.control_hz = 1000: must be a multiple of "
                                     "rates.policy_hz (30) (line 5)"});
}

TEST(LoadDescriptionRules, RatesMustBePositive) {
  EXPECT_EQ(errors_with("mocap_hz: 100", "mocap_hz: -100"),
            std::vector<std::string>{"mem.yaml: rates.mocap_hz = -100: must be > 0 (line 8)"});
}

TEST(LoadDescriptionRules, CanFdDataRateMustNotBeBelowTheArbitrationRate) {
  EXPECT_EQ(errors_with("data_bitrate_bps: 5000000", "data_bitrate_bps: 500000"),
            std::vector<std::string>{"mem.yaml: buses[0].data_bitrate_bps = 500000: must be >= "
                                     "arbitration_bitrate_bps (1000000) (line 15)"});
}

TEST(LoadDescriptionRules, ClassicBusDataRateMustEqualArbitrationOrBeAbsent) {
  EXPECT_EQ(errors_with("protocol: can_fd", "protocol: classic"),
            std::vector<std::string>{
                "mem.yaml: buses[0].data_bitrate_bps = 5000000: must equal "
                "arbitration_bitrate_bps (1000000) on a classic bus, or be absent (line 15)"});
  std::string text = read_text(source_path("tests/robot_description/minimal.yaml"));
  text.replace(text.find("protocol: can_fd"), 16, "protocol: classic");
  text.replace(text.find("    data_bitrate_bps: 5000000\n"), 30, "");
  const Description d = load_description_from_string(text, "mem.yaml");
  EXPECT_EQ(d.buses[0].protocol, BusProtocol::classic);
  EXPECT_EQ(d.buses[0].data_bitrate_bps, 1'000'000);
}

TEST(LoadDescriptionRules, BitRatesMustBeInTheCanRange) {
  EXPECT_EQ(errors_with("arbitration_bitrate_bps: 1000000", "arbitration_bitrate_bps: 2000000"),
            std::vector<std::string>{
                "mem.yaml: buses[0].arbitration_bitrate_bps = 2000000: must be in [10000, "
                "1000000] (CAN arbitration phase) (line 14)"});
  EXPECT_EQ(errors_with("data_bitrate_bps: 5000000", "data_bitrate_bps: 50000000"),
            std::vector<std::string>{"mem.yaml: buses[0].data_bitrate_bps = 50000000: must be <= "
                                     "8000000 (CAN FD data phase) (line 15)"});
}

TEST(LoadDescriptionRules, UnknownProtocolIsRejected) {
  EXPECT_EQ(errors_with("protocol: can_fd", "protocol: canfd"),
            std::vector<std::string>{
                "mem.yaml: buses[0].protocol = 'canfd': must be one of can_fd, classic (line 13)"});
}

TEST(LoadDescriptionRules, SafeIdleTimeoutMustExceedTheHoldTimeout) {
  EXPECT_EQ(errors_with("action_safe_idle_ms: 2000", "action_safe_idle_ms: 100"),
            std::vector<std::string>{"mem.yaml: watchdogs.action_safe_idle_ms = 100: must be > "
                                     "watchdogs.action_hold_ms (200) (line 19)"});
}

TEST(LoadDescriptionRules, WorkspaceCornersMustHaveThreeCoordinates) {
  EXPECT_EQ(errors_with("max_m: [0.5, 0.5, 0.5]", "max_m: [0.5, 0.5]"),
            std::vector<std::string>{"mem.yaml: workspace.max_m = <sequence of 2>: must be a "
                                     "sequence of 3 numbers [x, y, z] (line 27)"});
}

TEST(LoadDescriptionRules, DuplicateKeyIsRejected) {
  EXPECT_EQ(errors_with("ee_site: tip", "ee_site: tip\nee_site: tool"),
            std::vector<std::string>{"mem.yaml: ee_site: duplicate key (line 32)"});
}

TEST(LoadDescriptionRules, MissingSectionIsReportedAtTopLevel) {
  EXPECT_EQ(errors_with("ee_site: tip\n", ""),
            std::vector<std::string>{"mem.yaml: ee_site: missing key (line 2)"});
}

TEST(LoadDescriptionRules, RobotIdMustBeAnIdentifier) {
  EXPECT_EQ(errors_with("id: minimal0", "id: dhand/0"),
            std::vector<std::string>{"mem.yaml: id = 'dhand/0': must be non-empty and use only "
                                     "letters, digits and '_' (line 3)"});
}

TEST(LoadDescriptionRules, ABadBusNameIsReportedOnceNotAgainForEachJointOnIt) {
  EXPECT_EQ(errors_with("- name: main", "- name: main bus"),
            std::vector<std::string>{"mem.yaml: buses[0].name = 'main bus': must be non-empty and "
                                     "use only letters, digits and '_' (line 11)"});
}

TEST(LoadDescriptionRules, ABadActionGroupIsReportedOnceNotAgainForEachJointInIt) {
  EXPECT_EQ(
      errors_with("action_groups: [arm, grip]", "action_groups: [arm, {grip: 1}]"),
      std::vector<std::string>{"mem.yaml: action_groups[1] = <map>: expected a string (line 16)"});
}

TEST(LoadDescriptionRules, DocumentThatIsNotAMapIsRejected) {
  EXPECT_THROW(load_description_from_string("- just\n- a list\n", "mem.yaml"), ConfigError);
  try {
    load_description_from_string("", "empty.yaml");
    FAIL() << "empty document loaded";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(e.errors()[0].rfind("empty.yaml: (top level) = null: expected a map", 0), 0u)
        << e.errors()[0];
  }
}

TEST(WithId, ServesTheSameRobotUnderAnotherIdAndRefusesANonIdentifier) {
  const Description d =
      load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/pincer_arm.yaml");
  const Description copy = with_id(d, "pincer_arm1");
  EXPECT_EQ(copy.id, "pincer_arm1");
  EXPECT_EQ(copy.joints.size(), d.joints.size());
  try {
    with_id(d, "pincer 1");
    FAIL() << "an id with a space was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("id = pincer 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mtrf::robot
