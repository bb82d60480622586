#include "mtrf/msg/observation.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class ObservationValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  observation_t good = testing::Factory(14).observation(layout);
};

TEST_F(ObservationValidation, AcceptsAWellFormedObservation) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(ObservationValidation, RejectsWrongJointCount) {
  auto m = good;
  m.n_joints = 24;
  m.q.resize(24);
  m.qd.resize(24);
  EXPECT_REJECTED(m, layout, "observation_t.n_joints = 24: must equal 23");
}

TEST_F(ObservationValidation, RejectsNonFiniteState) {
  auto m = good;
  m.qd[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_REJECTED(m, layout, "observation_t.qd[5] = nan: must be finite");
  m = good;
  m.ee_pos[1] = std::numeric_limits<double>::infinity();
  EXPECT_REJECTED(m, layout, "observation_t.ee_pos[1] = inf: must be finite");
}

TEST_F(ObservationValidation, ChecksTheObjectPoseOnlyWhenValid) {
  auto m = good;
  m.object_quat[0] = 3.0;
  EXPECT_REJECTED(m, layout, "observation_t.object_quat = norm");
  m.object_valid = 0;
  EXPECT_TRUE(validate(m, layout));
  m.object_valid = 2;
  EXPECT_REJECTED(m, layout, "observation_t.object_valid = 2: must be 0 or 1");
}

TEST_F(ObservationValidation, RejectsImpossibleCounters) {
  auto m = good;
  m.action_seq_applied = -2;
  EXPECT_REJECTED(m, layout, "observation_t.action_seq_applied = -2: must be >= -1");
  m = good;
  m.object_age_us = -5;
  EXPECT_REJECTED(m, layout, "observation_t.object_age_us = -5: must be >= -1");
  m = good;
  m.mode = -1;
  EXPECT_REJECTED(m, layout, "observation_t.mode = -1: unknown controller mode");
}

}  // namespace
}  // namespace mtrf::msg
