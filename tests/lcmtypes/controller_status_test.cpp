#include "mtrf/msg/controller_status.hpp"

#include <algorithm>
#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class ControllerStatusValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  controller_status_t good = testing::Factory(15).controller_status(layout);
};

TEST_F(ControllerStatusValidation, AcceptsAWellFormedStatus) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(ControllerStatusValidation, RejectsAnotherBusLayout) {
  Layout one_bus = layout;
  one_bus.bus_names = {"arm"};
  auto m = make_controller_status(one_bus);
  EXPECT_REJECTED(m, layout, "controller_status_t.n_buses = 1: must equal 3");
  m = good;
  m.bus_name[2] = "hand";
  EXPECT_REJECTED(m, layout, "controller_status_t.bus_name[2] = 'hand': must be 'fingers34'");
}

TEST_F(ControllerStatusValidation, RejectsUnknownEnums) {
  auto m = good;
  m.bus_state[1] = 4;
  EXPECT_REJECTED(m, layout, "controller_status_t.bus_state[1] = 4: unknown bus state");
  m = good;
  m.mode = 7;  // MODE_RECOVERING = 6 is the last mode
  EXPECT_REJECTED(m, layout, "controller_status_t.mode = 7: unknown controller mode");
}

TEST_F(ControllerStatusValidation, RejectsNonFiniteOrNegativeStatistics) {
  auto m = good;
  m.compute_p99_us = std::numeric_limits<float>::quiet_NaN();
  EXPECT_REJECTED(m, layout, "controller_status_t.compute_p99_us = nan: must be finite");
  m = good;
  m.period_max_us = -1.0F;
  EXPECT_REJECTED(m, layout, "controller_status_t.period_max_us = -1: must be >= 0");
  m = good;
  m.bus_load[0] = std::numeric_limits<float>::infinity();
  EXPECT_REJECTED(m, layout, "controller_status_t.bus_load[0] = inf: must be finite");
  m = good;
  m.rejected_command = -3;
  EXPECT_REJECTED(m, layout, "controller_status_t.rejected_command = -3: must be >= 0");
}

TEST_F(ControllerStatusValidation, RejectionsByReasonMustBeNonNegativeAndSumToTheirTotal) {
  auto m = good;
  m.rejected_action = 7;
  std::fill(std::begin(m.rejected_action_by_reason), std::end(m.rejected_action_by_reason), 0);
  m.rejected_action_by_reason[controller_status_t::REJECT_BAD_AUTH] = 7;
  EXPECT_TRUE(validate(m, layout));
  m.rejected_action_by_reason[controller_status_t::REJECT_REPLAYED] = 1;
  EXPECT_REJECTED(m, layout,
                  "controller_status_t.rejected_action_by_reason = sum 8: must equal "
                  "rejected_action (7)");
  m = good;
  m.rejected_command_by_reason[2] = -1;
  EXPECT_REJECTED(m, layout,
                  "controller_status_t.rejected_command_by_reason[2] = -1: must be >= 0");
}

TEST_F(ControllerStatusValidation, AuthEnabledIsABoolean) {
  auto m = good;
  m.auth_enabled = 2;
  EXPECT_REJECTED(m, layout, "controller_status_t.auth_enabled = 2: must be 0 or 1");
}

TEST_F(ControllerStatusValidation, RejectsAReplyJointOutsideTheRobot) {
  auto m = good;
  m.worst_reply_joint = 23;
  EXPECT_REJECTED(
      m, layout,
      "controller_status_t.worst_reply_joint = 23: must be -1 or a joint index below 23");
}

}  // namespace
}  // namespace mtrf::msg
