#include "mtrf/msg/mocap.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class MocapValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  mocap_t good = testing::Factory(17).mocap();
};

TEST_F(MocapValidation, AcceptsAWellFormedSample) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(MocapValidation, RejectsANonFinitePoseWhenValid) {
  auto m = good;
  m.pos[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_REJECTED(m, layout, "mocap_t.pos[0] = nan: must be finite");
  m.valid = 0;  // a lost body carries no pose
  EXPECT_TRUE(validate(m, layout));
}

TEST_F(MocapValidation, RejectsANonUnitQuaternion) {
  auto m = good;
  m.quat[0] = m.quat[1] = m.quat[2] = m.quat[3] = 0.0;
  EXPECT_REJECTED(m, layout, "mocap_t.quat = norm 0: must be a unit quaternion");
}

TEST_F(MocapValidation, RejectsNegativeBodyAndBadFlag) {
  auto m = good;
  m.body_id = -1;
  EXPECT_REJECTED(m, layout, "mocap_t.body_id = -1: must be >= 0");
  m = good;
  m.valid = 5;
  EXPECT_REJECTED(m, layout, "mocap_t.valid = 5: must be 0 or 1");
}

}  // namespace
}  // namespace mtrf::msg
