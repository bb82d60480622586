// host_learner/src/host/robot_env.cpp: describe_measured_state, the line a run stopped in FAULT
// ends with (trainer.cpp, the fault policy), so the log says why reset_fault was refused.

#include "mtrf/host/robot_env.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mtrf/msg/observation.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"

namespace mtrf::host {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class DescribeMeasuredState : public ::testing::Test {
 protected:
  void SetUp() override {
    d = robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/dhand_sawyer.yaml");
    o = msg::make_observation(robot::to_message_layout(d));
    o.step = 58477;
    for (std::size_t j = 0; j < d.joints.size(); ++j) o.q[j] = d.joints[j].home_rad;
  }
  int index_of(const std::string& name) const {
    for (std::size_t j = 0; j < d.joints.size(); ++j)
      if (d.joints[j].name == name) return static_cast<int>(j);
    return -1;
  }
  robot::Description d;
  observation_t o;
};

TEST_F(DescribeMeasuredState, NamesAJointPastItsHardRangeAndTheFastestJoint) {
  const int th_j1 = index_of("th_j1"), rf_j1 = index_of("rf_j1");
  ASSERT_GE(th_j1, 0);
  ASSERT_GE(rf_j1, 0);
  o.q[th_j1] = d.joints[th_j1].limits.position_max_rad + 0.003;  // pressed past its stop
  o.qd[rf_j1] = -2.0 * d.joints[rf_j1].limits.velocity_rad_s;
  o.qd[th_j1] = 0.5 * d.joints[th_j1].limits.velocity_rad_s;
  const std::string text = describe_measured_state(d, o);
  EXPECT_THAT(text, HasSubstr("step 58477"));
  EXPECT_THAT(text, HasSubstr("th_j1 q 1.5730 rad (hard range -0.3500..1.5700)"));
  EXPECT_THAT(text, HasSubstr("fastest: rf_j1 |qd| 8.000 rad/s (2.00 of its limit)"));
}

TEST_F(DescribeMeasuredState, SaysNoneWhenEveryJointIsInsideItsRange) {
  const std::string text = describe_measured_state(d, o);
  EXPECT_THAT(text, HasSubstr("outside the hard range: none"));
  EXPECT_THAT(text, Not(HasSubstr("hard range -")));
}

}  // namespace
}  // namespace mtrf::host
