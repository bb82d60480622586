#pragma once
// The two ways the controller runs (docs/design.md §4), with the same Controller and Comms:
//
// Realtime (robot, or sim paced by the wall clock): an RT thread sleeps to absolute deadlines
// (clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME), steps the controller and pushes its timing;
// a late cycle is counted as an overrun, and the deadlines it woke past are dropped and counted
// (controller_status_t.skipped_periods), not run back to back. The calling thread runs the
// comms side: LCM in, STATE and CTRL_STATUS at the status rate, OBS at the policy rate (wall
// clock).
//
// Lockstep (sim only, deterministic): one thread; the virtual bus is the clock. Each cycle
// steps the controller (commands go out), then waits for every bus's reply batch; time advances
// one period per cycle. At each policy step with a session running it publishes OBS and waits
// for the action answering it, so the host sets the pace. It blocks (futex) instead of spinning.

#include <atomic>
#include <cstdint>
#include <functional>

#include "mtrf/robot_description/description.hpp"
#include "mtrf/rt_controller/comms.hpp"
#include "mtrf/rt_controller/controller.hpp"
#include "mtrf/rt_controller/joint_bus.hpp"
#include "mtrf/rt_controller/rt_setup.hpp"

namespace mtrf::rt {

struct LoopOptions {
  RtSetup rt;               // realtime only
  bool require_rt = false;  // realtime: refuse to run when the RT set-up fails
  // Lockstep: the longest wait per cycle for the sim's replies (all buses), wall time. Beyond
  // it the cycle runs without them (a missing reply; five in a row fault): a sim stopped for
  // good but alive faults the controller within seconds, while no stall of a loaded machine
  // (seconds at most) counts.
  int reply_timeout_ms = 2000;
  int action_timeout_ms = 1000;  // lockstep: wait per policy step for the host's action
  int64_t max_cycles = -1;       // stop after this many cycles (-1: until stopped)
  // Lockstep with the simulated plant in this thread (sim_robot/): run after each cycle's
  // commands went out and before the wait for the replies, so the replies are there at once.
  // Empty: the plant is another process (sim_bridge), and the wait is for it.
  std::function<void()> step_plant;
};

struct LoopResult {
  int exit_code = 0;  // 0 ok, 3 RT set-up refused (--require-rt), 5 stopped by a shutdown command
  int64_t cycles = 0;
  std::string message;  // what the loop reports once (RT set-up, why it stopped)
};

// Both return when `stop` becomes true, the controller was asked to shut down, or max_cycles.
LoopResult run_realtime(const robot::Description& d, Controller& controller, Comms& comms,
                        ControllerChannels& channels, const LoopOptions& options,
                        const std::atomic<bool>& stop);
LoopResult run_lockstep(const robot::Description& d, Controller& controller, Comms& comms,
                        ControllerChannels& channels, JointBus& bus, const LoopOptions& options,
                        const std::atomic<bool>& stop);

}  // namespace mtrf::rt
