#pragma once
// Per-joint limits applied in the RT thread (docs/design.md §6): soft position limits clamp
// targets, hard limits on measured position, velocity and temperature fault, implausible encoder
// jumps fault, commanded torque and torque rate are clamped before the wire. Each condition is
// reported once when it starts and once when it clears. Sizes are fixed at construction; every
// *_rt function is allocation-free.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "mtrf/safety/event_list.hpp"

namespace mtrf::safety {

// One joint's limits, SI units. Filled from the robot description by the controller.
struct JointLimits {
  double position_min_rad = 0.0;
  double position_max_rad = 0.0;
  double soft_margin_rad = 0.0;  // targets stay this far inside the hard range
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  double torque_rate_Nm_s = 0.0;
  double temperature_max_C = 0.0;
};

// Rules that are not per-joint limits, with the defaults documented in docs/safety.md.
struct LimitRules {
  // Measured |qd| above velocity_rad_s * this faults: the limiter keeps commanded velocities
  // within the limit, so tracking error alone stays well below 1.5x.
  double velocity_fault_factor = 1.5;
  // A measured position step larger than velocity_rad_s * dt * this in one cycle is not
  // physically possible: an encoder spike.
  double encoder_spike_factor = 10.0;
};

// Throws std::invalid_argument naming the joint and field when a limit is not usable.
void check_limits(const std::vector<JointLimits>& limits);

class SoftLimits {
 public:
  explicit SoftLimits(std::vector<JointLimits> limits);
  // Clamps q_target_rad[j] into [min + margin, max - margin] in place. Returns how many joints
  // were clamped; starts/ends of clamping are reported as PositionSoftLimit events (Clamp).
  // Returns -1 and changes nothing when any target is NaN/Inf: the caller must not use them.
  int clamp_rt(double* q_target_rad, Mode mode, EventList& events);

 private:
  std::vector<JointLimits> limits_;
  std::vector<uint8_t> clamped_;
};

class HardLimitMonitor {
 public:
  HardLimitMonitor(std::vector<JointLimits> limits, LimitRules rules, double dt_s);
  // Checks the measured state of every joint. Writes one event (code, joint, measured, limit) for
  // each joint outside its limits into `faults`, which has room for every joint: that joint's
  // first violation in the order position, velocity, temperature, encoder spike. Returns how
  // many it wrote (0: all inside). Every joint is named, not only the first, because the
  // reaction differs per joint (a joint whose reading jumped is no longer trusted).
  // `fresh` (nullptr: every joint) says which joints' measurements are new this cycle: the spike
  // check compares a joint's position with its previous fresh one and allows the step of every
  // cycle in between, so replies that come back after a gap are not taken for a spike.
  std::size_t check_rt(const double* q_rad, const double* qd_rad_s, const double* temperature_C,
                       std::span<Event> faults, const bool* fresh = nullptr);
  // Position, velocity and temperature only, without touching the spike history: "is the robot
  // inside its limits now?" (reset_fault's precondition). The first joint outside them, or -1.
  int first_outside_rt(const double* q_rad, const double* qd_rad_s,
                       const double* temperature_C) const;
  // Forget the previous position (after a reset or a bus outage) so no spike is reported.
  void reset_history_rt() { std::fill(have_previous_.begin(), have_previous_.end(), uint8_t{0}); }

 private:
  std::vector<JointLimits> limits_;
  LimitRules rules_;
  double dt_s_;
  std::vector<double> q_previous_;      // per joint: its previous fresh position ...
  std::vector<int> cycles_since_;       // ... this many cycles ago
  std::vector<uint8_t> have_previous_;  // ... when there is one
};

class TorqueLimiter {
 public:
  TorqueLimiter(std::vector<JointLimits> limits, double dt_s);
  // Clamps tau_Nm[j] to +-torque_Nm, then its change from the previous output to
  // +-torque_rate_Nm_s * dt. Reports starts/ends of clamping (TorqueClamp, TorqueRateClamp).
  void clamp_rt(double* tau_Nm, Mode mode, EventList& events);
  // The previous output (rate reference), e.g. zero after the motors were disabled.
  void reset_rt(const double* tau_previous_Nm);

 private:
  std::vector<JointLimits> limits_;
  double dt_s_;
  std::vector<double> tau_previous_;
  std::vector<uint8_t> clamped_;
  std::vector<uint8_t> rate_clamped_;
};

// End-effector box in the world frame [m].
class WorkspaceBox {
 public:
  WorkspaceBox(const double (&min_m)[3], const double (&max_m)[3]);
  // Clamps an EE position target into the box; true when it had to.
  bool clamp_rt(double* p_target_m) const;
  // True when the measured EE is inside the box grown by margin_m on each side.
  bool contains_rt(const double* p_m, double margin_m) const;
  // How far the measured EE is outside the box [m]: the largest excess over the three axes,
  // 0 inside; +inf for a non-finite position.
  double outside_by_rt(const double* p_m) const;

 private:
  double min_m_[3];
  double max_m_[3];
};

}  // namespace mtrf::safety
