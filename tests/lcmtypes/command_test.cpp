#include "mtrf/msg/command.hpp"

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class CommandValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  command_t good = testing::Factory(12).command();
};

TEST_F(CommandValidation, AcceptsEveryKnownVerb) {
  for (int8_t verb = 1; verb <= 6; ++verb) {
    auto m = good;
    m.verb = verb;
    EXPECT_TRUE(validate(m, layout)) << int{verb};
  }
}

TEST_F(CommandValidation, RejectsUnknownVerbs) {
  for (int8_t verb : {int8_t{0}, int8_t{7}, int8_t{-1}, int8_t{127}}) {
    auto m = good;
    m.verb = verb;
    EXPECT_REJECTED(m, layout, "command_t.verb = " + std::to_string(verb) + ": unknown verb");
  }
}

TEST_F(CommandValidation, StartSessionNeedsASessionId) {
  auto m = make_command(command_t::VERB_START_SESSION, 0);
  EXPECT_REJECTED(m, layout, "command_t.session_id = 0: must be >= 1");
  m = make_command(command_t::VERB_ESTOP, 0);  // an operator e-stop needs no session
  EXPECT_TRUE(validate(m, layout));
}

TEST_F(CommandValidation, RejectsNegativeTimeAndSequence) {
  auto m = good;
  m.utime = -1;
  EXPECT_REJECTED(m, layout, "command_t.utime = -1: must be >= 0");
  m = good;
  m.seq = -1;
  EXPECT_REJECTED(m, layout, "command_t.seq = -1: must be >= 0");
}

}  // namespace
}  // namespace mtrf::msg
