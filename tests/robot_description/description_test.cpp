// Description's helpers: joint look-ups, the joint-names hash of the message contract, and path
// resolution.
#include "mtrf/robot_description/description.hpp"

#include <gtest/gtest.h>

namespace mtrf::robot {
namespace {

Description three_joints() {
  Description d;
  d.source_path = "/robots/config/robots/x.yaml";
  d.buses = {{"a", "can0", BusProtocol::can_fd, 1'000'000, 5'000'000, 0.7},
             {"b", "can1", BusProtocol::classic, 500'000, 500'000, 0.7}};
  for (const char* name : {"j0", "f0", "j1"}) {
    Joint j;
    j.name = name;
    j.kind = name[0] == 'j' ? JointKind::arm : JointKind::hand;
    j.bus_index = name[0] == 'j' ? 0 : 1;
    d.joints.push_back(j);
  }
  return d;
}

TEST(Fnv1a64, MatchesThePublishedTestVectors) {
  // Test vectors of the FNV reference code (draft-eastlake-fnv): "" and "a", "foobar".
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(JointNamesHash, IsFnv1a64OfTheNamesJoinedByNewlines) {
  EXPECT_EQ(three_joints().joint_names_hash(), fnv1a64("j0\nf0\nj1"));
}

TEST(JointNamesHash, ChangesWhenJointsAreReordered) {
  Description d = three_joints();
  const std::uint64_t before = d.joint_names_hash();
  std::swap(d.joints[0], d.joints[2]);
  EXPECT_NE(d.joint_names_hash(), before);
}

TEST(Description, ListsArmAndHandJointsInFileOrder) {
  const Description d = three_joints();
  EXPECT_EQ(d.n_joints(), 3);
  EXPECT_EQ(d.arm_joints(), (std::vector<int>{0, 2}));
  EXPECT_EQ(d.hand_joints(), (std::vector<int>{1}));
  EXPECT_EQ(d.joints_on_bus(0), (std::vector<int>{0, 2}));
  EXPECT_EQ(d.joints_on_bus(1), (std::vector<int>{1}));
}

TEST(Description, FindsJointsAndBusesByNameAndReportsUnknownNames) {
  const Description d = three_joints();
  EXPECT_EQ(d.joint_index("j1"), 2);
  EXPECT_EQ(d.joint_index("nope"), std::nullopt);
  EXPECT_EQ(d.bus_index("b"), 1);
  EXPECT_EQ(d.bus_index("c"), std::nullopt);
}

TEST(ResolvePath, TakesPathsInConfigRobotsRelativeToTheRepositoryRoot) {
  const Description d = three_joints();
  EXPECT_EQ(d.resolve_path("models/x/robot.xml"), "/robots/models/x/robot.xml");
}

TEST(ResolvePath, TakesPathsElsewhereRelativeToTheYamlFilesDirectory) {
  Description d = three_joints();
  d.source_path = "/tmp/custom/my_robot.yaml";
  EXPECT_EQ(d.resolve_path("models/robot.xml"), "/tmp/custom/models/robot.xml");
  EXPECT_EQ(d.resolve_path("../m.xml"), "/tmp/m.xml");
}

TEST(ResolvePath, LeavesAbsolutePathsUnchanged) {
  EXPECT_EQ(three_joints().resolve_path("/opt/m.xml"), "/opt/m.xml");
}

}  // namespace
}  // namespace mtrf::robot
