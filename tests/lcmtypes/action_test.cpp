#include "mtrf/msg/action.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class ActionValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  action_t good = testing::Factory(11).action(layout);
};

TEST_F(ActionValidation, AcceptsAWellFormedAction) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(ActionValidation, RejectsAHandArrayOfTheWrongSize) {
  auto m = good;
  m.n_hand = 15;
  m.hand_q_target.resize(15);
  EXPECT_REJECTED(m, layout, "action_t.n_hand = 15: must equal 16");
}

TEST_F(ActionValidation, RejectsASizeFieldThatDisagreesWithTheArray) {
  auto m = good;
  m.hand_q_target.resize(17);
  EXPECT_REJECTED(m, layout, "action_t.hand_q_target = array of 17: length must equal n_hand = 16");
}

TEST_F(ActionValidation, RejectsNonFiniteTargets) {
  auto m = good;
  m.hand_q_target[3] = kNaN;
  EXPECT_REJECTED(m, layout, "action_t.hand_q_target[3] = nan: must be finite");
  m = good;
  m.ee_pos_target[2] = kInf;
  EXPECT_REJECTED(m, layout, "action_t.ee_pos_target[2] = inf: must be finite");
  m = good;
  m.ee_quat_target[0] = -kInf;
  EXPECT_REJECTED(m, layout, "action_t.ee_quat_target[0] = -inf: must be finite");
}

TEST_F(ActionValidation, RejectsANonUnitOrientation) {
  auto m = good;
  m.ee_quat_target[0] = 1.0;
  m.ee_quat_target[1] = 1.0;
  m.ee_quat_target[2] = m.ee_quat_target[3] = 0.0;
  EXPECT_REJECTED(m, layout, "action_t.ee_quat_target = norm 1.41421: must be a unit quaternion");
}

TEST_F(ActionValidation, RejectsEnableBitsBeyondTheActionGroups) {
  auto m = good;
  m.enable_mask = 1 << 5;
  EXPECT_REJECTED(m, layout, "action_t.enable_mask = 32: sets bits beyond the 5 action groups");
  m.enable_mask = -1;
  EXPECT_REJECTED(m, layout, "enable_mask = -1");
}

TEST_F(ActionValidation, RejectsMissingSessionAndNegativeCounters) {
  auto m = good;
  m.session_id = 0;
  EXPECT_REJECTED(m, layout, "action_t.session_id = 0: must be >= 1");
  m = good;
  m.seq = -4;
  EXPECT_REJECTED(m, layout, "action_t.seq = -4: must be >= 0");
  m = good;
  m.task_id = -1;
  EXPECT_REJECTED(m, layout, "action_t.task_id = -1: must be >= 0");
  m = good;
  m.obs_step = -1;
  EXPECT_REJECTED(m, layout, "action_t.obs_step = -1: must be >= 0");
}

}  // namespace
}  // namespace mtrf::msg
