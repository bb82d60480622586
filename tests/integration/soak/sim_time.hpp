#pragma once
// A lockstep soak's timeline on the sim clock. In lockstep the sim is the clock: sim_bridge steps
// once per controller cycle, and wall time runs faster or slower than both (a busy host, FAULTs
// running free, HOLDs waiting). The judge's deadlines are robot time, so a lockstep timeline is
// moved from the wall clock onto the sim clock before it is judged.

#include "judge.hpp"

namespace mtrf::soak {

// Rewrites every utime of `t` as a point on the sim clock (origin + sim time, in us):
//  - CTRL_STATUS: its own cycle count plus the offset of its controller run against the sim
//    (sim time minus control time at the SIM_STATE records published during that run, the
//    median of the nearest 51, rounded to the controller period); a controller restart starts a
//    new run with a new offset.
//  - OBS and limit excesses (published by the same controller thread): interpolated between the
//    statuses around them in wall time.
//  - SIM_STATE: origin + sim_s, with no lateness (a lockstep sim is never late).
// Throws std::runtime_error when the timeline cannot be placed: no SIM_STATE or no CTRL_STATUS,
// a sim clock that went back (sim_bridge restarted: one sim run per lockstep soak), or a
// controller run without a SIM_STATE during it.
void lockstep_to_sim_time(Timeline& t, double control_period_s);

}  // namespace mtrf::soak
