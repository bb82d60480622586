#pragma once
// Judging a soak run (scripts/soak) from what the controller and the simulator published, as
// recorded in the run's LCM log: for every injected fault, the reaction the controller showed
// against the documented one and its deadline, and the recovery (reset_fault -> IDLE, a new
// session RUNNING); FAULTs nobody injected (this VM's scheduling stalls), each of which must
// recover in time too; safety-limit violations in the measured joint states. Pure functions over time series, so every rule is
// unit-tested on hand-made series (judge_test.cpp); log_reader.hpp fills the series.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <mtrf/joint_state_t.hpp>

#include "fault_plan.hpp"
#include "mtrf/robot_description/description.hpp"

namespace mtrf::soak {

// One controller_status_t (CTRL_STATUS, 100 Hz): utime is the sender's CLOCK_REALTIME [us].
struct StatusSample {
  int64_t utime = 0;
  int8_t mode = 0;  // controller_status_t::MODE_*
  int64_t fault_bits = 0;
  int64_t session_id = 0;
  int64_t cycles = 0;
  int64_t overruns = 0;
  int64_t skipped_periods = 0;  // deadlines dropped after late wake-ups (deadline_clock.hpp)
};

// One observation_t (OBS, policy rate).
struct ObsSample {
  int64_t utime = 0;
  bool object_valid = false;
};

// One SIM_STATE record: sim_bridge's simulated time `sim_s` when it published at `utime`. In
// realtime mode these map the schedule's sim times to the wall clock; `late_s` is the latest any
// of its control periods started since the previous record (a stall of sim_bridge).
struct SimClockSample {
  int64_t utime = 0;
  double sim_s = 0;
  double late_s = 0;
};

// A measured value beyond its limit in one joint_state_t.
struct LimitExcess {
  int64_t utime = 0;
  int joint = -1;
  std::string quantity;  // "position" (rad, beyond the hard range) or "torque" (N·m, |tau|)
  double measured = 0, limit = 0;
};

struct Timeline {
  std::vector<StatusSample> status;
  std::vector<ObsSample> obs;
  std::vector<SimClockSample> sim_clock;
  std::vector<LimitExcess> excesses;  // every excess found by check_limits, not yet excused
  int64_t states = 0;                 // joint_state_t messages checked
};

// Appends every joint of `s` whose measured position is outside [position_min, position_max]
// or whose |measured torque| is above torque_Nm (no tolerance).
void check_limits(const joint_state_t& s, const robot::Description& robot,
                  std::vector<LimitExcess>& out);

// Wall time [us] at which sim_bridge reached sim time `sim_s` (from the SIM_STATE records of the
// sim run that reached it: its start is the least delayed record's utime - sim_s, since
// sim_bridge steps to absolute 1 ms deadlines); nullopt if never reached.
std::optional<int64_t> wall_time_of(const std::vector<SimClockSample>& clock, double sim_s);

struct FaultVerdict {
  PlannedFault fault;
  Expectation expected;
  std::optional<int64_t> injected_utime;  // nullopt: the run never reached its sim time
  std::string observed;                   // what the controller did, in words
  double reaction_ms = -1;          // injection to the first record showing the reaction (-1: none)
  double reaction_ms_at_least = 0;  // injection to the last record before it, still without it
  double judged_within_ms = 0;      // the deadline plus the measurement tolerance
  bool masked = false;     // the expected code was already latched by an earlier, unplanned FAULT
  bool recovered = false;  // FAULT -> IDLE (reset_fault) -> RUNNING in a newer session
  double recovery_s = -1;  // injection to RUNNING again
  bool ok = false;
};

struct UnplannedFault {
  int64_t utime = 0;          // first status in FAULT
  int64_t codes = 0;          // fault bits at that status (the cause)
  int64_t codes_latched = 0;  // every bit latched until the reset
  bool recovered = false;     // reset_fault -> IDLE -> RUNNING in a newer session in time
  double recovery_s = -1;     // first status in FAULT to RUNNING again (-1: never)
  double sim_late_ms = 0;     // sim_bridge's latest period start around it (sim_late_ms_near)
  bool stall = false;         // stall_explains(codes, sim_late_ms)
  bool ok = false;            // recovered, or raised too close to the run's end to be judged
};

// The latest any sim_bridge control period started [ms], over the SIM_STATE records published
// within `window_ms` of `utime` (a record reports the stalls of the 100 ms before it).
double sim_late_ms_near(const std::vector<SimClockSample>& clock, int64_t utime,
                        double window_ms = 150);

// A reply_timeout FAULT this VM's scheduling caused rather than lost frames: the controller's
// own cycle missed its deadline (deadline_miss with it), or sim_bridge started a period late by
// at least reply_missing_cycles - 2 periods. Why 2: a stall of S ms that begins after a period's
// work shows as S minus the rest of that period (>= S - 1) at the next start, and the controller
// reads each reply one cycle after its command, so replies stop for up to S + 1 of its cycles.
bool stall_explains(int64_t fault_bits, double sim_late_ms, const robot::Description& robot);

struct Judgement {
  std::vector<FaultVerdict> faults;
  std::vector<UnplannedFault> unplanned;
  std::vector<LimitExcess> violations;
  int64_t excused_readings = 0;  // excesses in readings an injected fault falsified (JudgeOptions)
  int64_t cycles = 0;            // controller cycles, summed over controller restarts
  int64_t overruns = 0;          // likewise
  int64_t skipped_periods = 0;   // likewise
  int64_t holds = 0;     // RUNNING -> HOLD (the host was late), recovered by the host's resume
  int64_t sessions = 0;  // distinct sessions seen RUNNING
  int64_t controller_restarts = 0;
};

struct JudgeOptions {
  // Added to each documented deadline: CTRL_STATUS reports every 10th cycle, and the sim's and
  // the controller's clocks (judge.cpp) are mapped onto each other to a few ms.
  double tolerance_ms = 20;
  double recovery_deadline_s = 60;  // injection to RUNNING again in a new session
  // An encoder spike moves the spiked joint's *reading*, not the joint (sim_bridge adds the offset
  // to its reply), and corrupted frames the codec cannot tell carry wrong readings of the joints
  // on that bus: those readings are not judged against the limits from the injection until this
  // long after the cause ends (counted as excused_readings).
  double spike_reading_margin_s = 0.05;
};

Judgement judge(const std::vector<PlannedFault>& plan, const robot::Description& robot,
                const Timeline& timeline, const JudgeOptions& options = {});

// Names of the fault codes in `bits` ("reply_timeout, deadline_miss").
std::string code_names(int64_t bits);

}  // namespace mtrf::soak
