// RECOVERING (docs/safety.md "Workspace recovery"): the move back into the box, in Cartesian
// stages. First the end effector goes straight back into the box: the way it left is the way
// that is free. Then, from inside, straight to where it is at the home pose, so that training
// starts again from the middle rather than at the edge it left by, and there it stays: a
// joint-space line home from a pose far from home (the shoulder pitched down, the upper arm
// rolled) sweeps the hand behind the base and into contact, from inside the box as from outside.
// Only when the way into the box is blocked (a contact, a joint on its soft limit) or the model
// has no Jacobian does the arm go home in joint space.

#include <algorithm>
#include <cmath>
#include <limits>

#include "mtrf/rt_controller/controller.hpp"

namespace mtrf::rt {
namespace {

// x = A^-1 b for a symmetric positive definite 3x3 A (row-major), by its adjugate.
void solve_spd3_rt(const double* A, const double* b, double* x) noexcept {
  const double c00 = A[4] * A[8] - A[5] * A[7];
  const double c01 = A[5] * A[6] - A[3] * A[8];
  const double c02 = A[3] * A[7] - A[4] * A[6];
  const double c11 = A[0] * A[8] - A[2] * A[6];
  const double c12 = A[2] * A[3] - A[0] * A[5];
  const double c22 = A[0] * A[4] - A[1] * A[3];
  const double det = A[0] * c00 + A[1] * c01 + A[2] * c02;
  x[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) / det;
  x[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det;
  x[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
}

}  // namespace

void Controller::start_recovery_rt() {
  set_limiter_scale_rt(config_.recovery_limit_scale);
  recovery_cycles_ = 0;
  std::copy(hold_target_.begin(), hold_target_.end(), recovery_target_.begin());
  enter_recovery_stage_rt(has_arm_joints_ && workspace_ && home_ee_valid_ ? RecoveryStage::IntoBox
                                                                          : RecoveryStage::Home);
}

void Controller::enter_recovery_stage_rt(RecoveryStage stage) {
  recovery_stage_ = stage;
  recovery_best_m_ = std::numeric_limits<double>::infinity();
  recovery_best_cycle_ = recovery_cycles_;
}

void Controller::aim_into_box_rt() {
  const bool into_box = recovery_stage_ == RecoveryStage::IntoBox;
  if (!(into_box || recovery_stage_ == RecoveryStage::ToHomePoint) ||
      recovery_cycles_ % config_.recovery_retarget_cycles != 0)
    return;
  if (!ee_valid_ || !gravity_->ee_jacobian_rt(jacobian_.data())) {
    enter_recovery_stage_rt(RecoveryStage::Home);
    return;
  }
  if (into_box && workspace_->contains_rt(ee_m_, -0.5 * config_.recovery_inset_m))
    enter_recovery_stage_rt(RecoveryStage::ToHomePoint);
  // The aim: into the box, the nearest point recovery_inset_m inside every face (the middle of
  // an axis thinner than twice that); then the EE's position at the home pose.
  double e[3];
  double distance_m = 0.0;
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<std::size_t>(i);
    double lo = config_.workspace_min_m[a] + config_.recovery_inset_m;
    double hi = config_.workspace_max_m[a] - config_.recovery_inset_m;
    if (lo > hi) lo = hi = 0.5 * (config_.workspace_min_m[a] + config_.workspace_max_m[a]);
    const double aim =
        recovery_stage_ == RecoveryStage::IntoBox ? std::clamp(ee_m_[i], lo, hi) : home_ee_m_[i];
    e[i] = aim - ee_m_[i];
    distance_m += e[i] * e[i];
  }
  distance_m = std::sqrt(distance_m);
  if (recovery_stage_ == RecoveryStage::ToHomePoint && distance_m <= config_.recovery_arrive_m) {
    enter_recovery_stage_rt(RecoveryStage::Settle);  // there: the targets stay
    return;
  }
  if (distance_m < recovery_best_m_ - config_.recovery_progress_m) {
    recovery_best_m_ = distance_m;
    recovery_best_cycle_ = recovery_cycles_;
  } else if (static_cast<double>(recovery_cycles_ - recovery_best_cycle_) * config_.period_s >
             config_.recovery_stall_s) {
    // Blocked on the way in: home in joint space instead. Blocked on the way to the home point
    // (inside the box): the targets stay where they are.
    enter_recovery_stage_rt(recovery_stage_ == RecoveryStage::IntoBox ? RecoveryStage::Home
                                                                      : RecoveryStage::Settle);
    return;
  }
  if (distance_m > config_.recovery_step_m)
    for (double& c : e) c *= config_.recovery_step_m / distance_m;
  // Damped least squares over the arm's columns: dq = J^T (J J^T + lambda^2 I)^-1 e. From the
  // measured q, so that a blocked arm is never asked for more than one step past where it is.
  double A[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t j = 0; j < n_; ++j) {
    if (!config_.joints[j].arm) continue;
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 3; ++c)
        A[3 * r + c] += jacobian_[r * n_ + j] * jacobian_[c * n_ + j];
  }
  const double l2 = config_.recovery_dls_damping_m * config_.recovery_dls_damping_m;
  A[0] += l2;
  A[4] += l2;
  A[8] += l2;
  double x[3];
  solve_spd3_rt(A, e, x);
  for (std::size_t j = 0; j < n_; ++j) {
    const JointConfig& jc = config_.joints[j];
    if (!jc.arm) continue;
    const double dq = jacobian_[j] * x[0] + jacobian_[n_ + j] * x[1] + jacobian_[2 * n_ + j] * x[2];
    recovery_target_[j] =
        std::clamp(q_[j] + dq, jc.limits.position_min_rad + jc.limits.soft_margin_rad,
                   jc.limits.position_max_rad - jc.limits.soft_margin_rad);
  }
}

void Controller::step_recovery_rt(LimiterResult r) {
  // Arrived: the setpoint at its last target (home, or where the Cartesian stages left it), the
  // measured EE back where the workspace rule does not fault (inside the box grown by its
  // margin) and the robot still. Not "every joint at its target": contact (an object, the table)
  // may hold the arm, a finger or the wrist off it, and IDLE then holds the measured q instead of
  // pressing on.
  bool arrived =
      (recovery_stage_ == RecoveryStage::Home || recovery_stage_ == RecoveryStage::Settle) &&
      r == LimiterResult::Finished && ee_valid_ && workspace_ &&
      workspace_->contains_rt(ee_m_, config_.workspace_fault_margin_m);
  for (std::size_t j = 0; j < n_ && arrived; ++j)
    arrived = std::abs(qd_[j]) <= config_.recovery_start_velocity_max_rad_s;
  if (arrived) {
    modes_.recovery_done_rt(events_);
    reseed_from_measured_rt();  // IDLE as after any reset: targets at the measured q
    set_limiter_scale_rt(1.0);
    last_mode_ = modes_.mode();
    return;
  }
  if (++recovery_cycles_ * config_.period_s > config_.recovery_timeout_s) {
    safety::Event e;
    e.code = safety::FaultCode::Workspace;
    e.measured = ee_valid_ && workspace_ ? workspace_->outside_by_rt(ee_m_) : 0.0;
    e.limit = 0.0;  // recovery did not bring the EE inside the box in time
    fault_rt(e);
  }
}

}  // namespace mtrf::rt
