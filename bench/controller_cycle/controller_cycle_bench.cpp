// Controller cycle cost: one full 23-joint RT cycle (bus read and decode, safety checks, limiter,
// joint PD + gravity feed-forward from the MuJoCo model, torque clamps, encode and bus write) of
// the real Controller on the loopback bus, answered by the virtual motor firmware and a simple
// plant (tests/rt_controller/loopback_rig.hpp, whose time is not counted).
//
//   steady      the target is unchanged: the limiter only evaluates its cached trajectory
//   new_target  a new target every cycle: a limiter re-plan every cycle
//
// Prints one JSON line per config: {"config": ..., "cycles": N, "p50_us": ..., "p99_us": ...,
// "max_us": ...} Usage: mtrf_bench_controller_cycle [cycles per config, default 20000]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "loopback_rig.hpp"
#include "mtrf/rt_controller/deadline_clock.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"
#include "mtrf/rt_controller/rt_setup.hpp"

#include "../common/percentile.hpp"

using mtrf::bench::percentile;

int main(int argc, char** argv) {
  using namespace mtrf;
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 10000;
  rt::testing::LoopbackRig rig;
  // The real gravity model instead of the rig's none: its mj_rne is part of the cycle.
  rt::MjcfModel model(rig.description.resolve_path(rig.description.models.kinematics_mjcf),
                      rig.description);
  rt::MujocoGravity gravity(model);
  rt::MujocoGravity plant_gravity(model);  // the plant feels the gravity the controller cancels
  rig.plant_gravity = &plant_gravity;
  rig.q = rig.home();  // the arm starts where it can hold itself once enabled
  rig.controller =
      std::make_unique<rt::Controller>(rig.config, *rig.joint_bus, gravity, rig.channels);
  if (!rig.bring_up()) {
    std::fprintf(stderr, "controller did not home\n");
    return 1;
  }
  rig.command(safety::Verb::StartSession, 1);
  rig.cycle();
  // Measure as the RT thread runs: SCHED_FIFO and locked memory where permitted, so the figures
  // are compute, not preemption by the rest of the machine.
  const std::string rt_setup = rt::apply_rt_setup(rt::RtSetup{}).summary();
  for (const safety::Event& e : rig.events()) {
    if (e.reaction == safety::Reaction::Fault) {
      std::fprintf(stderr, "fault: %s joint %d measured %g limit %g\n", safety::to_string(e.code),
                   e.joint, e.measured, e.limit);
    }
  }

  for (const char* config : {"steady", "new_target"}) {
    const bool moving = std::string(config) == "new_target";
    std::vector<double> target = rig.home();
    std::vector<double> samples;
    samples.reserve(static_cast<std::size_t>(cycles));
    rt::DeadlineClock clock(1'000'000);
    rt::TargetSet t;
    t.session_id = 1;
    for (std::size_t j = 0; j < rig.n; ++j) t.follow[j] = 1;
    for (int i = 0; i < cycles; ++i) {
      if (moving || i % 100 == 0) {  // steady: the policy-rate refresh of the same target
        for (std::size_t j = 0; j < rig.n; ++j) {
          t.q_target_rad[j] =
              target[j] + (moving ? 0.05 * std::sin(0.01 * i + static_cast<double>(j)) : 0.0);
        }
        t.action_seq = i;
        t.received_ns = rig.now_ns;
        rig.channels.targets.write(t);
      }
      clock.wait_rt();  // paced like the RT loop: a busy SCHED_FIFO loop would be throttled
      rig.cycle();
      samples.push_back(static_cast<double>(rig.last_step_ns) / 1000.0);
      for (const safety::Event& e : rig.events()) {
        if (e.reaction == safety::Reaction::Fault) {
          std::fprintf(stderr, "fault in %s at cycle %d: %s joint %d measured %g limit %g\n",
                       config, i, safety::to_string(e.code), e.joint, e.measured, e.limit);
        }
      }
    }
    std::printf(
        "{\"config\": \"%s\", \"joints\": %zu, \"cycles\": %d, \"p50_us\": %.2f, \"p99_us\": %.2f, "
        "\"max_us\": %.2f, \"mode\": \"%s\", \"rt_setup\": \"%s\"}\n",
        config, rig.n, cycles, percentile(samples, 0.50), percentile(samples, 0.99),
        *std::max_element(samples.begin(), samples.end()), safety::to_string(rig.mode()),
        rt_setup.c_str());
  }
  return 0;
}
