// Specifies hw/src/layout.cpp and hw/src/reference_layout.cpp: grouping, frame ids, validation.
#include "mtrf/hw/layout.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "mtrf/hw/reference_layout.hpp"

namespace mtrf::hw {
namespace {

// (Not "j" + std::to_string(i): GCC 12 raises a false -Wrestrict on that.)
std::string joint_name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "j%d", i);
  return buf;
}

TEST(Layout, ReferenceLayoutHasOneGroupPerBusWithDesignJointCounts) {
  const Layout L = reference_fd_layout();
  ASSERT_EQ(L.buses.size(), 3u);
  EXPECT_EQ(L.joint_count(), 23u);
  const std::size_t expected[3] = {7, 8, 8};
  for (std::size_t b = 0; b < 3; ++b) {
    ASSERT_EQ(L.buses[b].groups.size(), 1u);
    const GroupLayout& g = L.buses[b].groups[0];
    EXPECT_EQ(g.joints.size(), expected[b]);
    EXPECT_EQ(g.command_id, protocol::kGroupCommandBase);
    EXPECT_EQ(g.reply_id, protocol::kGroupReplyBase);
    EXPECT_EQ(g.payload_bytes, 64);
    EXPECT_EQ(L.buses[b].group_of_reply_id[g.reply_id], 0);
    EXPECT_EQ(L.buses[b].group_of_reply_id[g.command_id], -1);
  }
  const int j = L.find_joint("mf_j3");
  ASSERT_GE(j, 0);
  EXPECT_EQ(L.placement[static_cast<std::size_t>(j)].bus, 1);
  EXPECT_EQ(L.placement[static_cast<std::size_t>(j)].slot, 7);
}

TEST(Layout, AutomaticGroupingSplitsNineJointsIntoEightPlusOne) {
  std::vector<JointNode> joints;
  for (int i = 0; i < 9; ++i) {
    joints.push_back({joint_name(i), "b", static_cast<std::uint8_t>(i + 1)});
  }
  const Layout L = make_layout({{"b", "can0", BusKind::kCanFd, 1'000'000, 5'000'000}}, joints);
  ASSERT_EQ(L.buses[0].groups.size(), 2u);
  EXPECT_EQ(L.buses[0].groups[0].payload_bytes, 64);
  EXPECT_EQ(L.buses[0].groups[1].payload_bytes, 8);
  EXPECT_EQ(L.buses[0].groups[1].command_id, protocol::kGroupCommandBase + 1);
}

TEST(Layout, ExplicitGroupsGiveOneFramePerFinger) {
  std::vector<JointNode> joints;
  for (int i = 0; i < 8; ++i) {
    joints.push_back({joint_name(i), "f", static_cast<std::uint8_t>(i + 1),
                      protocol::ScaleClass::kFinger, i / 4});
  }
  const Layout L = make_layout({{"f", "can1", BusKind::kCanFd, 1'000'000, 5'000'000}}, joints);
  ASSERT_EQ(L.buses[0].groups.size(), 2u);
  EXPECT_EQ(L.buses[0].groups[1].joints.size(), 4u);
  EXPECT_EQ(L.buses[0].groups[1].payload_bytes, 32);
  EXPECT_EQ(L.buses[0].groups[1].reply_id, protocol::kGroupReplyBase + 1);
}

void expect_invalid(std::vector<BusSpec> buses, std::vector<JointNode> joints,
                    const std::string& needle) {
  try {
    make_layout(std::move(buses), std::move(joints));
    ADD_FAILURE() << "expected std::invalid_argument mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Layout, InvalidConfigurationsAreRefusedWithMessagesNamingTheCulprit) {
  const BusSpec fd{"arm", "can0", BusKind::kCanFd, 1'000'000, 5'000'000};
  expect_invalid({fd}, {{"a", "arm", 1}, {"b", "arm", 1}}, "'b' node_id 1 is already used");
  expect_invalid({fd}, {{"a", "nope", 1}}, "bus 'nope'");
  expect_invalid({fd}, {{"a", "arm", 0}}, "'a' node_id is 0");
  expect_invalid({fd}, {{"a", "arm", 200}}, "'a' node_id is 200");
  expect_invalid({fd, fd}, {}, "appears twice");
  expect_invalid({{"x", "can0", BusKind::kCanFd, 1'000'000, 500'000}}, {}, "data_bitrate_bps");
  expect_invalid({fd}, {{"a", "arm", 1, protocol::ScaleClass::kFinger, 1}}, "without gaps");
  std::vector<JointNode> nine;
  for (int i = 0; i < 9; ++i) {
    nine.push_back(
        {joint_name(i), "arm", static_cast<std::uint8_t>(i + 1), protocol::ScaleClass::kFinger, 0});
  }
  expect_invalid({fd}, nine, "at most 8");
}

TEST(Layout, ProtocolNamesOfTheRobotYamlParse) {
  EXPECT_EQ(parse_bus_kind("can_fd"), BusKind::kCanFd);
  EXPECT_EQ(parse_bus_kind("classic"), BusKind::kClassic);
  EXPECT_FALSE(parse_bus_kind("CAN-FD").has_value());
  EXPECT_STREQ(to_string(BusKind::kCanFd), "can_fd");
}

TEST(Layout, ScaleClassForCoversTheSawyerEfforts) {
  using protocol::ScaleClass;
  EXPECT_EQ(protocol::scale_class_for(80, 1.74), ScaleClass::kArm80Nm);
  EXPECT_EQ(protocol::scale_class_for(40, 1.96), ScaleClass::kArm40Nm);
  EXPECT_EQ(protocol::scale_class_for(9, 4.55), ScaleClass::kArm9Nm);
  EXPECT_EQ(protocol::scale_class_for(1.0, 10.0), ScaleClass::kFinger);
}

}  // namespace
}  // namespace mtrf::hw
