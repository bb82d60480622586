// The soak's random fault schedule (fault_plan.hpp): reproducible from its seed, spaced so each
// fault is judged before the next, every kind represented, targets the robot has, and a file
// sim_bridge's own schedule loader accepts with the same entries.
#include "fault_plan.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

#include <gtest/gtest.h>

#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sim_bridge/fault_schedule.hpp"

namespace mtrf::soak {
namespace {

robot::Description load(const char* name) {
  return robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/" + name);
}

TEST(FaultPlan, SameSeedSamePlanOtherSeedOtherPlan) {
  const auto d = load("pincer_arm.yaml");
  PlanOptions o;
  o.run_s = 600;
  EXPECT_EQ(to_yaml(random_plan(d, 7, o)), to_yaml(random_plan(d, 7, o)));
  EXPECT_NE(to_yaml(random_plan(d, 7, o)), to_yaml(random_plan(d, 8, o)));
}

TEST(FaultPlan, FaultsAreSpacedInsideTheRunAndEveryKindAppearsOncePerRound) {
  for (const char* robot : {"pincer_arm.yaml", "dhand_sawyer.yaml"}) {
    const auto d = load(robot);
    PlanOptions o;
    o.run_s = 30 * 60;
    const auto plan = random_plan(d, 3, o);
    ASSERT_GE(plan.size(), 2 * fault_kinds().size()) << robot;
    EXPECT_GE(plan.front().at_s, o.first_s);
    EXPECT_LE(plan.back().at_s, o.run_s - o.tail_s);
    for (std::size_t i = 1; i < plan.size(); ++i) {
      EXPECT_GE(plan[i].at_s - plan[i - 1].at_s, o.spacing_s - 1e-3);
      EXPECT_LT(plan[i].at_s - plan[i - 1].at_s, o.spacing_s + o.jitter_s + 1e-3);
      EXPECT_LT(cause_end_s(plan[i - 1]) + 5.0, plan[i].at_s) << "cause still active at the next";
    }
    std::set<std::string> first_round;
    for (std::size_t i = 0; i < fault_kinds().size(); ++i) first_round.insert(plan[i].kind);
    EXPECT_EQ(first_round.size(), fault_kinds().size()) << robot;
    for (const auto& f : plan) {
      if (f.target.empty()) continue;
      EXPECT_TRUE(d.bus_index(f.target) || d.joint_index(f.target)) << f.target;
    }
  }
}

TEST(FaultPlan, EncoderSpikeIsAboveTheControllersSpikeThreshold) {
  const auto d = load("dhand_sawyer.yaml");
  PlanOptions o;
  o.run_s = 3600;
  int spikes = 0;
  for (const auto& f : random_plan(d, 11, o)) {
    if (f.kind != "encoder_spike") continue;
    ++spikes;
    const auto& l = d.joints[static_cast<std::size_t>(*d.joint_index(f.target))].limits;
    EXPECT_GT(std::abs(f.value), 2.0 * l.velocity_rad_s / d.rates.control_hz * 10.0);
  }
  EXPECT_GT(spikes, 0);
}

TEST(FaultPlan, SimBridgeLoadsTheScheduleAndLoadPlanReadsItBack) {
  const auto d = load("pincer_arm.yaml");
  PlanOptions o;
  o.run_s = 300;
  const auto plan = random_plan(d, 5, o);
  const auto path = std::filesystem::temp_directory_path() /
                    ("mtrf_soak_plan_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << to_yaml(plan);
  sim::FaultSchedule s = sim::FaultSchedule::load(path.string());
  EXPECT_EQ(s.size(), plan.size());
  const auto back = load_plan(path.string());
  ASSERT_EQ(back.size(), plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(back[i].kind, plan[i].kind);
    EXPECT_EQ(back[i].target, plan[i].target);
    EXPECT_NEAR(back[i].at_s, plan[i].at_s, 1e-6);
    EXPECT_NEAR(back[i].value, plan[i].value, 1e-6);
    EXPECT_NEAR(back[i].duration_s, plan[i].duration_s, 1e-6);
    const sim_command_t* c = s.due(plan[i].at_s);
    ASSERT_NE(c, nullptr) << i;
    EXPECT_EQ(c->verb, sim_command_t::VERB_INJECT_FAULT);
    EXPECT_EQ(c->target, plan[i].target);
  }
  std::filesystem::remove(path);
}

TEST(FaultPlan, ExpectationsFollowTheSafetyTable) {
  const auto d = load("pincer_arm.yaml");
  auto e = [&](const std::string& kind, double value = 0) {
    return expectation(PlannedFault{kind, 10, 0.1, value, ""}, d);
  };
  EXPECT_EQ(e("bus_off").reaction, Reaction::Fault);
  EXPECT_TRUE(e("bus_off").codes & (1U << 10)) << "reply_timeout";
  EXPECT_DOUBLE_EQ(e("bus_off").deadline_ms, 5.0) << "5 missing cycles at 1 kHz";
  EXPECT_TRUE(e("motor_fault").codes & (1U << 13));
  EXPECT_TRUE(e("estop").codes & (1U << 13)) << "UNDER_VOLTAGE on every drive";
  EXPECT_TRUE(e("encoder_spike").codes & (1U << 17));
  EXPECT_EQ(e("frame_drop").reaction, Reaction::None);
  EXPECT_EQ(e("object_push").reaction, Reaction::None);
  EXPECT_EQ(e("mocap_dropout").reaction, Reaction::ObjectInvalid);
  EXPECT_DOUBLE_EQ(e("mocap_dropout").deadline_ms, 50.0 + 100.0 + 10.0);
}

}  // namespace
}  // namespace mtrf::soak
