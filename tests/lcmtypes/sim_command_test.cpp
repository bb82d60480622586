#include "mtrf/msg/sim_command.hpp"

#include <limits>

#include "expect_rejected.hpp"
#include "message_factory.hpp"

namespace mtrf::msg {
namespace {

class SimCommandValidation : public ::testing::Test {
 protected:
  Layout layout = testing::dhand_layout();
  sim_command_t good = testing::Factory(18).sim_command(layout);
};

TEST_F(SimCommandValidation, AcceptsASetStateOfTheModelsSize) {
  EXPECT_TRUE(validate(good, layout));
}

TEST_F(SimCommandValidation, RejectsASetStateOfAnotherModel) {
  auto m = good;
  m.n_qpos = 7;
  m.qpos.resize(7);
  EXPECT_REJECTED(m, layout, "sim_command_t.n_qpos = 7: must equal 30 (MuJoCo nq)");
}

TEST_F(SimCommandValidation, RejectsUnknownVerbAndFault) {
  auto m = good;
  m.verb = 0;
  EXPECT_REJECTED(m, layout, "sim_command_t.verb = 0: unknown verb");
  m = make_sim_command(sim_command_t::VERB_INJECT_FAULT);
  m.fault = 10;
  EXPECT_REJECTED(m, layout, "sim_command_t.fault = 10: unknown fault");
}

TEST_F(SimCommandValidation, RejectsFaultParametersOutsideTheirRange) {
  auto m = make_sim_command(sim_command_t::VERB_INJECT_FAULT);
  m.fault = sim_command_t::FAULT_FRAME_DROP;
  m.value = 1.5;
  EXPECT_REJECTED(m, layout, "sim_command_t.value = 1.5: must be in [0, 1]");
  m.value = 0.1;
  m.duration_s = -1;
  EXPECT_REJECTED(m, layout, "sim_command_t.duration_s = -1: must be >= 0");
  m.duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_REJECTED(m, layout, "sim_command_t.duration_s = nan: must be finite");
  m.duration_s = 1;
  m.fault = sim_command_t::FAULT_ALL;
  EXPECT_REJECTED(m, layout, "inject_fault needs one fault kind");
}

}  // namespace
}  // namespace mtrf::msg
