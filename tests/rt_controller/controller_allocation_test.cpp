// The RT thread allocates nothing (docs/design.md §6): 10 000 controller cycles in RUNNING with a new
// target every cycle (a limiter re-plan each time), soft clamps, torque clamps and events, on
// the loopback bus, make zero heap allocations on the calling thread.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "loopback_rig.hpp"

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

}  // namespace
}  // namespace mtrf::rt
