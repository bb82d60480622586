#include "mtrf/msg/safety_event.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class SafetyEventValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  safety_event_t good = testing::Factory(16).safety_event(layout);
};

TEST_F(SafetyEventValidation, AcceptsAWellFormedEvent) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(SafetyEventValidation, EveryCodeHasAName) {
  for (int16_t code = 1; code <= 18; ++code)
    EXPECT_STRNE(safety_code_name(code), "unknown") << code;
  EXPECT_STREQ(safety_code_name(0), "unknown");
  EXPECT_STREQ(safety_code_name(19), "unknown");
}

TEST_F(SafetyEventValidation, RejectsUnknownCodesAndReactions) {
  auto m = good;
  m.code = 99;
  EXPECT_REJECTED(m, layout, "safety_event_t.code = 99: unknown safety code");
  m = good;
  m.reaction = 5;
  EXPECT_REJECTED(m, layout, "safety_event_t.reaction = 5: unknown reaction");
  m = good;
  m.mode_after = 7;
  EXPECT_REJECTED(m, layout, "safety_event_t.mode_after = 7: unknown controller mode");
}

TEST_F(SafetyEventValidation, AllowsANonFiniteMeasurementButNotANonFiniteLimit) {
  auto m = good;
  m.measured = std::numeric_limits<double>::quiet_NaN();  // e.g. an encoder reporting NaN
  EXPECT_TRUE(validate(m, layout));
  m.limit = std::numeric_limits<double>::infinity();
  EXPECT_REJECTED(m, layout, "safety_event_t.limit = inf: must be finite");
}

TEST_F(SafetyEventValidation, RejectsAJointOutsideTheRobot) {
  auto m = good;
  m.joint = -2;
  EXPECT_REJECTED(m, layout, "safety_event_t.joint = -2: must be -1 or a joint index below 23");
}

}  // namespace
}  // namespace mtrf::msg
