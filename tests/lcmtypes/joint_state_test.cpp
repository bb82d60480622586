#include "mtrf/msg/joint_state.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class JointStateValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  joint_state_t good = testing::Factory(13).joint_state(layout);
};

TEST_F(JointStateValidation, AcceptsAWellFormedState) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(JointStateValidation, RejectsAnotherRobotsJointCount) {
  Layout seven = layout;
  seven.n_joints = 7;
  auto m = make_joint_state(seven);
  EXPECT_REJECTED(m, layout,
                  "joint_state_t.n_joints = 7: must equal 23 (joints in the robot description)");
}

TEST_F(JointStateValidation, RejectsAnotherJointOrder) {
  auto m = good;
  m.joint_names_hash ^= 1;
  EXPECT_REJECTED(m, layout, "joint_state_t.joint_names_hash");
}

TEST_F(JointStateValidation, RejectsNonFiniteMeasurements) {
  auto m = good;
  m.tau[22] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_REJECTED(m, layout, "joint_state_t.tau[22] = nan: must be finite");
  m = good;
  m.temperature[0] = std::numeric_limits<float>::infinity();
  EXPECT_REJECTED(m, layout, "joint_state_t.temperature[0] = inf: must be finite");
}

TEST_F(JointStateValidation, RejectsUnknownMode) {
  auto m = good;
  m.mode = 9;
  EXPECT_REJECTED(m, layout, "joint_state_t.mode = 9: unknown controller mode");
}

TEST_F(JointStateValidation, RejectsArraysShorterThanTheirSize) {
  auto m = good;
  m.qd.pop_back();
  EXPECT_REJECTED(m, layout, "joint_state_t.qd = array of 22: length must equal n_joints = 23");
}

}  // namespace
}  // namespace mtrf::msg
