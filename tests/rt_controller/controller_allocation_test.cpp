// The RT thread allocates nothing (docs/design.md §6): 10 000 controller cycles in RUNNING with a
// new target every cycle (a limiter re-plan each time), soft clamps, torque clamps and events, on
// the loopback bus, make zero heap allocations on the calling thread; so do a workspace FAULT,
// its hold, the reset and RECOVERING's move into the box with the MuJoCo model (gravity, the
// end-effector Jacobian), through to IDLE.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "loopback_rig.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"

namespace mtrf::rt {
namespace {

TEST(ControllerAllocation, TheCounterSeesAllocations) {
  testing::start_counting_allocations();
  auto* v = new std::vector<double>(100);
  const uint64_t n = testing::stop_counting_allocations();
  delete v;
  EXPECT_GE(n, 1U) << "the counter is live (the compiler may merge the two allocations)";
}

TEST(ControllerAllocation, TenThousandCyclesAllocateNothing) {
  testing::LoopbackRig rig;
  ASSERT_TRUE(rig.bring_up());
  rig.command(safety::Verb::StartSession, 1);
  rig.cycle();
  ASSERT_EQ(rig.mode(), safety::Mode::Running);
  std::vector<double> target = rig.home();
  // Pre-built targets: building them is the comms thread's work, not the RT thread's.
  std::vector<TargetSet> sets(100);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    for (std::size_t j = 0; j < rig.n; ++j) {
      const auto& lim = rig.config.joints[j].limits;
      // Every 10th set pushes joint 9 past its soft limit: clamp events on the way.
      sets[k].q_target_rad[j] = target[j] + 0.1 * std::sin(0.3 * static_cast<double>(k + j));
      if (j == 9 && k % 10 == 0) sets[k].q_target_rad[j] = lim.position_max_rad + 0.5;
      sets[k].follow[j] = 1;
    }
    sets[k].session_id = 1;
  }
  safety::Event e;
  rt::StateSnapshot snapshot;
  testing::start_counting_allocations();
  for (int i = 0; i < 10'000; ++i) {
    TargetSet& t = sets[static_cast<std::size_t>(i) % sets.size()];
    t.action_seq = i;
    t.received_ns = rig.now_ns;
    rig.channels.targets.write(t);
    rig.cycle();
    // The comms side drains its rings as it would (also allocation-free).
    while (rig.channels.events.pop(e)) {
    }
    rig.channels.state.read(snapshot);
  }
  const uint64_t allocations = testing::stop_counting_allocations();
  EXPECT_EQ(rig.mode(), safety::Mode::Running);
  EXPECT_EQ(allocations, 0U);
}

TEST(ControllerAllocation, AWorkspaceFaultItsHoldResetAndRecoveryAllocateNothing) {
  testing::LoopbackRig rig;
  MjcfModel model(rig.description.resolve_path(rig.description.models.kinematics_mjcf),
                  rig.description);
  MujocoGravity gravity(model), plant_gravity(model);
  rig.controller = std::make_unique<Controller>(rig.config, *rig.joint_bus, gravity, rig.channels);
  rig.plant_gravity = &plant_gravity;
  rig.q = rig.home();
  ASSERT_TRUE(rig.bring_up());
  rig.command(safety::Verb::StartSession, 1);
  rig.cycle();
  ASSERT_EQ(rig.mode(), safety::Mode::Running);
  std::vector<double> out = rig.home();
  out[0] += 1.5;  // swings the EE out of the box sideways
  safety::Event e;
  auto drain = [&] {
    while (rig.channels.events.pop(e)) {
    }
  };
  bool faulted = false, recovering = false, idle = false;
  testing::start_counting_allocations();
  for (int i = 0; i < 30'000 && !idle; ++i) {
    if (!faulted && i % 100 == 0) rig.target(out, 1, i);
    rig.cycle();
    drain();
    if (!faulted && rig.mode() == safety::Mode::Fault) faulted = true;
    // Once the hold has come to rest (the reset is refused before), reset every 250 ms.
    if (faulted && !recovering && i % 250 == 0) rig.command(safety::Verb::ResetFault, 0);
    if (rig.mode() == safety::Mode::Recovering) recovering = true;
    if (recovering && rig.mode() == safety::Mode::Idle) idle = true;
  }
  const uint64_t allocations = testing::stop_counting_allocations();
  ASSERT_TRUE(faulted && recovering && idle)
      << "faulted " << faulted << ", recovering " << recovering << ", idle " << idle;
  EXPECT_EQ(allocations, 0U);
}

}  // namespace
}  // namespace mtrf::rt
