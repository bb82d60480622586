// The robot files shipped in config/robots/ load and carry the figures docs/design.md §4, §6, §7
// and §10 give.
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "mtrf/robot_description/loader.hpp"
#include "test_paths.hpp"

namespace mtrf::robot {
namespace {

using testing::source_path;

const Description& dhand_sawyer() {
  static const Description d = load_description(source_path("config/robots/dhand_sawyer.yaml"));
  return d;
}

TEST(DhandSawyerConfig, HasSevenArmAndSixteenHandJoints) {
  const Description& d = dhand_sawyer();
  EXPECT_EQ(d.name, "dhand_sawyer");
  EXPECT_EQ(d.id, "dhand0");
  EXPECT_EQ(d.n_joints(), 23);
  EXPECT_EQ(d.arm_joints().size(), 7u);
  EXPECT_EQ(d.hand_joints().size(), 16u);
}

TEST(DhandSawyerConfig, ArmJointsCarryTheSawyerRangesVelocitiesAndEfforts) {
  // docs/design.md §10 (Sawyer URDF and SDK): {min, max, velocity, effort} for j0..j6.
  const double expected[7][4] = {{-3.05, 3.05, 1.74, 80}, {-3.81, 2.27, 1.33, 80},
                                 {-3.04, 3.04, 1.96, 40}, {-3.04, 3.04, 1.96, 40},
                                 {-2.98, 2.98, 3.49, 9},  {-2.98, 2.98, 3.49, 9},
                                 {-4.71, 4.71, 4.55, 9}};
  const Description& d = dhand_sawyer();
  const std::vector<int> arm = d.arm_joints();
  ASSERT_EQ(arm.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    const Joint& j = d.joints[static_cast<std::size_t>(arm[i])];
    SCOPED_TRACE(j.name);
    EXPECT_EQ(j.name, "arm_j" + std::to_string(i));
    EXPECT_DOUBLE_EQ(j.limits.position_min_rad, expected[i][0]);
    EXPECT_DOUBLE_EQ(j.limits.position_max_rad, expected[i][1]);
    EXPECT_DOUBLE_EQ(j.limits.velocity_rad_s, expected[i][2]);
    EXPECT_DOUBLE_EQ(j.limits.torque_Nm, expected[i][3]);
    EXPECT_EQ(j.bus, "arm");
    EXPECT_EQ(j.action_group, "arm");
  }
}

TEST(DhandSawyerConfig, HandJointsAreSmartServoClassWithinTheirRanges) {
  const Description& d = dhand_sawyer();
  for (const int i : d.hand_joints()) {
    const Joint& j = d.joints[static_cast<std::size_t>(i)];
    SCOPED_TRACE(j.name);
    EXPECT_GE(j.limits.torque_Nm, 0.5);
    EXPECT_LE(j.limits.torque_Nm, 2.0);
    EXPECT_GE(j.limits.velocity_rad_s, 1.0);
    EXPECT_LE(j.limits.velocity_rad_s, 6.0);
    EXPECT_LT(j.limits.position_max_rad - j.limits.position_min_rad, std::numbers::pi);
    EXPECT_GE(j.home_rad, j.limits.position_min_rad + j.limits.soft_margin_rad);
    EXPECT_LE(j.home_rad, j.limits.position_max_rad - j.limits.soft_margin_rad);
  }
}

TEST(DhandSawyerConfig, ThreeCanFdBusesSplitArmFingers12AndFingers34) {
  const Description& d = dhand_sawyer();
  ASSERT_EQ(d.buses.size(), 3u);
  const char* names[3] = {"arm", "fingers12", "fingers34"};
  const std::size_t joints_per_bus[3] = {7, 8, 8};
  for (int b = 0; b < 3; ++b) {
    const BusSpec& bus = d.buses[static_cast<std::size_t>(b)];
    EXPECT_EQ(bus.name, names[b]);
    EXPECT_EQ(bus.protocol, BusProtocol::can_fd);
    EXPECT_EQ(bus.arbitration_bitrate_bps, 1'000'000);
    EXPECT_EQ(bus.data_bitrate_bps, 5'000'000);
    EXPECT_DOUBLE_EQ(bus.max_load, 0.70);
    EXPECT_EQ(d.joints_on_bus(b).size(), joints_per_bus[b]) << bus.name;
  }
}

TEST(DhandSawyerConfig, NodeIdsAreUniqueAcrossAllBuses) {
  std::set<int> ids;
  for (const Joint& j : dhand_sawyer().joints) {
    EXPECT_TRUE(ids.insert(j.node_id).second) << j.name << " node id " << j.node_id;
  }
}

TEST(DhandSawyerConfig, OneActionGroupForTheArmAndOnePerFinger) {
  const Description& d = dhand_sawyer();
  ASSERT_EQ(d.action_groups.size(), 5u);
  EXPECT_EQ(d.action_groups[0].name, "arm");
  EXPECT_EQ(d.action_groups[0].joint_indices.size(), 7u);
  for (std::size_t g = 1; g < 5; ++g) {
    EXPECT_EQ(d.action_groups[g].joint_indices.size(), 4u) << d.action_groups[g].name;
  }
}

TEST(DhandSawyerConfig, RatesAndWatchdogsMatchTheDesign) {
  const Description& d = dhand_sawyer();
  EXPECT_EQ(d.rates.control_hz, 1000);
  EXPECT_EQ(d.rates.status_hz, 100);
  EXPECT_EQ(d.rates.policy_hz, 10);
  EXPECT_EQ(d.rates.mocap_hz, 100);
  EXPECT_EQ(d.rates.task_phase_steps, 100);
  EXPECT_DOUBLE_EQ(d.watchdogs.action_hold_ms, 200.0);
  EXPECT_DOUBLE_EQ(d.watchdogs.action_safe_idle_ms, 2000.0);
  EXPECT_EQ(d.watchdogs.reply_missing_cycles, 5);
  EXPECT_EQ(d.watchdogs.overrun_consecutive_max, 20);
  EXPECT_EQ(d.watchdogs.overrun_single_max_periods, 5);
  EXPECT_DOUBLE_EQ(d.watchdogs.motor_timeout_ms, 25.0);
}

TEST(DhandSawyerConfig, WorkspaceBoxLiesAboveTheTable) {
  const Workspace& w = dhand_sawyer().workspace;
  EXPECT_GT(w.min_m[2], 0.0);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(w.min_m[i], w.max_m[i]);
}

TEST(DhandSawyerConfig, ModelPathsResolveAgainstTheRepositoryRoot) {
  const Description& d = dhand_sawyer();
  EXPECT_EQ(d.models.robot_mjcf, "models/dhand_sawyer/robot.xml");
  EXPECT_EQ(d.models.kinematics_mjcf, "models/dhand_sawyer/robot.xml");
  EXPECT_EQ(d.resolve_path(d.models.robot_mjcf),
            std::string(MTRF_SOURCE_DIR) + "/models/dhand_sawyer/robot.xml");
  EXPECT_FALSE(d.ee_site.empty());
}

// Every pincer joint is kind hand: action_t.hand_q_target commands shoulder, elbow, wrist and the
// opening directly (the family's joint-space action; no IK). The opening is the last joint, in
// its own action group.
TEST(PincerConfig, IsAPlanarThreeLinkArmAndPincerAllCommandedByJointTargetsOnOneBus) {
  const Description d = load_description(source_path("config/robots/pincer_arm.yaml"));
  EXPECT_EQ(d.id, "pincer_arm0");
  EXPECT_EQ(d.n_joints(), 4);
  EXPECT_TRUE(d.arm_joints().empty());
  EXPECT_EQ(d.hand_joints(), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(d.joints[3].action_group_index, d.action_group_index("pincer"));
  ASSERT_EQ(d.buses.size(), 1u);
  EXPECT_EQ(d.joints_on_bus(0).size(), 4u);
  EXPECT_EQ(d.joint_index("pincer"), 3);
}

}  // namespace
}  // namespace mtrf::robot
