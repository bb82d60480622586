// Lockstep is deterministic (docs/design.md §4): the same scene, seed and host actions give
// bit-identical joint trajectories, run after run. Two fresh sim_bridge + rt_controller pairs are
// driven by the same scripted host (actions computed from the observed joint positions only) and
// their observed q and qd are compared exactly, step by step.
//
// Known limit: the object pose reaches the controller over UDP (MOCAP), asynchronously to the
// lockstep cycles, so observation_t's object fields are not part of the comparison.

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "host_fixture.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "process.hpp"

namespace mtrf {
namespace {

using namespace std::chrono_literals;
using C = controller_status_t;

std::vector<std::vector<double>> run_once(const robot::Description& d, const std::string& root,
                                          int steps) {
  testing::Host host(d);
  testing::Process sim(
      {MTRF_SIM_BRIDGE, "--robot", d.source_path, "--scene", root + "/models/scenes/valve.xml",
       "--lockstep", "--seed", "7", "--lcm-url", testing::kUrl},
      testing::log_path("det_sim"));
  testing::Process ctrl({MTRF_RT_CONTROLLER, "--robot", d.source_path, "--bus", "shm", "--lockstep",
                         "--no-auth", "--lcm-url", testing::kUrl},
                        testing::log_path("det_ctrl"));
  std::vector<std::vector<double>> trajectory;
  if (!host.spin_until([&] { return host.status && host.status->mode == C::MODE_IDLE; }, 30s))
    return trajectory;
  host.command(command_t::VERB_START_SESSION, 1);
  if (!host.spin_until([&] { return host.status && host.status->mode == C::MODE_RUNNING; }, 10s))
    return trajectory;
  const std::vector<int> hand = d.hand_joints();
  int64_t answered = -1;
  for (int k = 0; k < steps; ++k) {
    if (!host.spin_until(
            [&] {
              return host.obs && host.obs->step > answered && host.obs->mode == C::MODE_RUNNING;
            },
            10s))
      break;
    const observation_t obs = *host.obs;
    answered = obs.step;
    std::vector<double> sample(obs.q.begin(), obs.q.end());
    sample.insert(sample.end(), obs.qd.begin(), obs.qd.end());
    trajectory.push_back(sample);
    std::vector<double> targets(hand.size());
    for (std::size_t h = 0; h < hand.size(); ++h) {
      targets[h] = obs.q[static_cast<std::size_t>(hand[h])] +
                   0.05 * std::sin(0.7 * static_cast<double>(k) + static_cast<double>(h));
    }
    host.act(obs, targets, 1);
  }
  return trajectory;
}

TEST(LockstepDeterminism, SameSeedAndActionsGiveBitIdenticalJointTrajectories) {
  if (std::getenv("MTRF_IN_NETNS") == nullptr) GTEST_SKIP() << "not inside scripts/netns-run";
  const std::string root = MTRF_SOURCE_DIR;
  const robot::Description d = robot::load_description(root + "/config/robots/dhand_sawyer.yaml");
  constexpr int kSteps = 20;
  const auto a = run_once(d, root, kSteps);
  const auto b = run_once(d, root, kSteps);
  ASSERT_EQ(a.size(), static_cast<std::size_t>(kSteps));
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (std::size_t i = 0; i < a[k].size(); ++i) {
      ASSERT_EQ(a[k][i], b[k][i]) << "step " << k << ", value " << i << " differs";  // exact
    }
  }
  // And the robot did move: the comparison is not of two resting trajectories.
  double moved = 0;
  for (std::size_t i = 0; i < a[0].size() / 2; ++i)
    moved = std::max(moved, std::abs(a.back()[i] - a[0][i]));
  EXPECT_GT(moved, 0.01);
}

}  // namespace
}  // namespace mtrf
