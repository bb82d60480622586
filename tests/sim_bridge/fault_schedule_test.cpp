#include "mtrf/sim_bridge/fault_schedule.hpp"

#include <string>

#include <gtest/gtest.h>

namespace mtrf::sim {
namespace {

using S = sim_command_t;

TEST(FaultSchedule, ReleasesCommandsInTimeOrderWhenDue) {
  FaultSchedule s = FaultSchedule::from_string(R"(
faults:
  - {at_s: 8.0, fault: frame_drop, value: 0.02, duration_s: 2.0}
  - {at_s: 5.0, fault: bus_off, target: fingers12, duration_s: 0.05}
  - {at_s: 9.0, clear: mocap_dropout}
)",
                                               "test.yaml");
  ASSERT_EQ(s.size(), 3U);
  EXPECT_EQ(s.due(4.999), nullptr);
  const sim_command_t* first = s.due(5.0);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->verb, S::VERB_INJECT_FAULT);
  EXPECT_EQ(first->fault, S::FAULT_BUS_OFF);
  EXPECT_EQ(first->target, "fingers12");
  EXPECT_DOUBLE_EQ(first->duration_s, 0.05);
  EXPECT_EQ(s.due(5.0), nullptr);
  const sim_command_t* second = s.due(100.0);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second->fault, S::FAULT_FRAME_DROP);
  const sim_command_t* third = s.due(100.0);
  ASSERT_NE(third, nullptr);
  EXPECT_EQ(third->verb, S::VERB_CLEAR_FAULT);
  EXPECT_EQ(third->fault, S::FAULT_MOCAP_DROPOUT);
  EXPECT_EQ(s.due(100.0), nullptr);
}

TEST(FaultSchedule, ReportsEveryBadEntryWithFileKeyValueAndRule) {
  try {
    FaultSchedule::from_string(R"(
faults:
  - {at_s: -1, fault: bus_off}
  - {at_s: 1, fault: lightning}
  - {at_s: 2, fault: frame_drop, value: 3}
  - {at_s: 3, fault: estop, colour: red}
  - {fault: estop}
)",
                               "faults.yaml");
    FAIL() << "accepted a broken schedule";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("faults.yaml: faults[0].at_s = -1: must be >= 0"), std::string::npos)
        << what;
    EXPECT_NE(what.find("faults.yaml: faults[1].fault = lightning: unknown fault"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("faults.yaml: faults[2]: sim_command_t.value = 3: must be in [0, 1]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("faults.yaml: faults[3].colour = red: unknown key"), std::string::npos)
        << what;
    EXPECT_NE(what.find("faults.yaml: faults[4].at_s = (missing)"), std::string::npos) << what;
  }
}

TEST(FaultSchedule, RefusesAFileWithoutAFaultList) {
  EXPECT_THROW(FaultSchedule::from_string("other: 1\n", "x.yaml"), std::runtime_error);
  EXPECT_THROW(FaultSchedule::from_string("faults: [\n", "x.yaml"), std::runtime_error);
  EXPECT_EQ(FaultSchedule::from_string("faults: []\n", "x.yaml").size(), 0U);
}

}  // namespace
}  // namespace mtrf::sim
