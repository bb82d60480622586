#include "mtrf/safety/limits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mtrf::safety {
namespace {

Event joint_event(FaultCode code, std::size_t joint, double measured, double limit,
                  Reaction reaction, Mode mode, bool active) {
  Event e;
  e.code = code;
  e.joint = static_cast<int32_t>(joint);
  e.measured = measured;
  e.limit = limit;
  e.reaction = reaction;
  e.mode_before = mode;
  e.mode_after = mode;
  e.active = active;
  return e;
}

void require(bool ok, std::size_t joint, const char* what) {
  if (!ok) throw std::invalid_argument("joint " + std::to_string(joint) + ": " + what);
}

}  // namespace

void check_limits(const std::vector<JointLimits>& limits) {
  if (limits.empty()) throw std::invalid_argument("no joints");
  for (std::size_t j = 0; j < limits.size(); ++j) {
    const JointLimits& l = limits[j];
    require(std::isfinite(l.position_min_rad) && std::isfinite(l.position_max_rad) &&
                l.position_min_rad < l.position_max_rad,
            j, "position range must be finite with min < max");
    require(
        l.soft_margin_rad >= 0 && 2 * l.soft_margin_rad < l.position_max_rad - l.position_min_rad,
        j, "soft margin must be >= 0 and less than half the range");
    require(l.velocity_rad_s > 0 && std::isfinite(l.velocity_rad_s), j,
            "velocity limit must be > 0");
    require(l.torque_Nm > 0 && std::isfinite(l.torque_Nm), j, "torque limit must be > 0");
    require(l.torque_rate_Nm_s > 0 && std::isfinite(l.torque_rate_Nm_s), j,
            "torque rate limit must be > 0");
    require(std::isfinite(l.temperature_max_C), j, "temperature limit must be finite");
  }
}

SoftLimits::SoftLimits(std::vector<JointLimits> limits)
    : limits_(std::move(limits)), clamped_(limits_.size(), 0) {
  check_limits(limits_);
}

int SoftLimits::clamp_rt(double* q_target_rad, Mode mode, EventList& events) {
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    if (!std::isfinite(q_target_rad[j])) return -1;  // untrusted: the caller keeps its targets
  }
  int count = 0;
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    const JointLimits& l = limits_[j];
    const double lo = l.position_min_rad + l.soft_margin_rad;
    const double hi = l.position_max_rad - l.soft_margin_rad;
    const double wanted = q_target_rad[j];
    const double clamped = std::clamp(wanted, lo, hi);
    const bool now = clamped != wanted;
    if (now) {
      ++count;
      q_target_rad[j] = clamped;
    }
    if (now != (clamped_[j] != 0)) {
      events.push_rt(joint_event(FaultCode::PositionSoftLimit, j, wanted, wanted < lo ? lo : hi,
                                 Reaction::Clamp, mode, now));
      clamped_[j] = now ? 1 : 0;
    }
  }
  return count;
}

HardLimitMonitor::HardLimitMonitor(std::vector<JointLimits> limits, LimitRules rules, double dt_s)
    : limits_(std::move(limits)),
      rules_(rules),
      dt_s_(dt_s),
      q_previous_(limits_.size(), 0.0),
      cycles_since_(limits_.size(), 0),
      have_previous_(limits_.size(), 0) {
  check_limits(limits_);
  if (!(dt_s > 0)) throw std::invalid_argument("HardLimitMonitor: dt_s must be > 0");
}

std::size_t HardLimitMonitor::check_rt(const double* q_rad, const double* qd_rad_s,
                                       const double* temperature_C, std::span<Event> faults,
                                       const bool* fresh) {
  std::size_t count = 0;
  for (std::size_t j = 0; j < limits_.size(); ++j) ++cycles_since_[j];
  for (std::size_t j = 0; j < limits_.size() && count < faults.size(); ++j) {
    const JointLimits& l = limits_[j];
    const double q = q_rad[j];
    Event& fault = faults[count];
    bool outside = true;
    // Written so that NaN fails every check.
    if (!(q >= l.position_min_rad && q <= l.position_max_rad)) {
      fault = joint_event(FaultCode::PositionHardLimit, j, q,
                          q < l.position_min_rad ? l.position_min_rad : l.position_max_rad,
                          Reaction::Fault, Mode::Fault, true);
    } else if (const double v_max = l.velocity_rad_s * rules_.velocity_fault_factor;
               !(std::abs(qd_rad_s[j]) <= v_max)) {
      fault = joint_event(FaultCode::VelocityLimit, j, qd_rad_s[j], v_max, Reaction::Fault,
                          Mode::Fault, true);
    } else if (!(temperature_C[j] <= l.temperature_max_C)) {
      fault = joint_event(FaultCode::Temperature, j, temperature_C[j], l.temperature_max_C,
                          Reaction::Fault, Mode::Fault, true);
    } else if (const double step_max =
                   l.velocity_rad_s * dt_s_ * rules_.encoder_spike_factor * cycles_since_[j];
               (fresh == nullptr || fresh[j]) && have_previous_[j] != 0 &&
               !(std::abs(q - q_previous_[j]) <= step_max)) {
      fault = joint_event(FaultCode::EncoderSpike, j, q - q_previous_[j], step_max, Reaction::Fault,
                          Mode::Fault, true);
    } else {
      outside = false;
    }
    if (outside) ++count;
  }
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    if (fresh != nullptr && !fresh[j]) continue;
    q_previous_[j] = q_rad[j];
    cycles_since_[j] = 0;
    have_previous_[j] = 1;
  }
  return count;
}

int HardLimitMonitor::first_outside_rt(const double* q_rad, const double* qd_rad_s,
                                       const double* temperature_C) const {
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    const JointLimits& l = limits_[j];
    if (!(q_rad[j] >= l.position_min_rad && q_rad[j] <= l.position_max_rad) ||
        !(std::abs(qd_rad_s[j]) <= l.velocity_rad_s * rules_.velocity_fault_factor) ||
        !(temperature_C[j] <= l.temperature_max_C))
      return static_cast<int>(j);
  }
  return -1;
}

TorqueLimiter::TorqueLimiter(std::vector<JointLimits> limits, double dt_s)
    : limits_(std::move(limits)),
      dt_s_(dt_s),
      tau_previous_(limits_.size(), 0.0),
      clamped_(limits_.size(), 0),
      rate_clamped_(limits_.size(), 0) {
  check_limits(limits_);
  if (!(dt_s > 0)) throw std::invalid_argument("TorqueLimiter: dt_s must be > 0");
}

void TorqueLimiter::reset_rt(const double* tau_previous_Nm) {
  for (std::size_t j = 0; j < limits_.size(); ++j) tau_previous_[j] = tau_previous_Nm[j];
}

void TorqueLimiter::clamp_rt(double* tau_Nm, Mode mode, EventList& events) {
  for (std::size_t j = 0; j < limits_.size(); ++j) {
    const JointLimits& l = limits_[j];
    const double wanted = std::isfinite(tau_Nm[j]) ? tau_Nm[j] : 0.0;  // never send a NaN
    double tau = std::clamp(wanted, -l.torque_Nm, l.torque_Nm);
    const bool clamped = tau != wanted || !std::isfinite(tau_Nm[j]);
    const double step_max = l.torque_rate_Nm_s * dt_s_;
    const double limited =
        std::clamp(tau, tau_previous_[j] - step_max, tau_previous_[j] + step_max);
    const bool rate_clamped = limited != tau;
    tau = limited;
    if (clamped != (clamped_[j] != 0)) {
      events.push_rt(joint_event(FaultCode::TorqueClamp, j, tau_Nm[j], l.torque_Nm, Reaction::Clamp,
                                 mode, clamped));
      clamped_[j] = clamped ? 1 : 0;
    }
    if (rate_clamped != (rate_clamped_[j] != 0)) {
      events.push_rt(joint_event(FaultCode::TorqueRateClamp, j, (wanted - tau_previous_[j]) / dt_s_,
                                 l.torque_rate_Nm_s, Reaction::Clamp, mode, rate_clamped));
      rate_clamped_[j] = rate_clamped ? 1 : 0;
    }
    tau_Nm[j] = tau;
    tau_previous_[j] = tau;
  }
}

WorkspaceBox::WorkspaceBox(const double (&min_m)[3], const double (&max_m)[3]) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(min_m[i]) && std::isfinite(max_m[i]) && min_m[i] < max_m[i])) {
      throw std::invalid_argument("WorkspaceBox: axis " + std::to_string(i) +
                                  " needs finite min < max");
    }
    min_m_[i] = min_m[i];
    max_m_[i] = max_m[i];
  }
}

bool WorkspaceBox::clamp_rt(double* p_target_m) const {
  bool clamped = false;
  for (int i = 0; i < 3; ++i) {
    const double c = std::clamp(p_target_m[i], min_m_[i], max_m_[i]);
    if (c != p_target_m[i] || !std::isfinite(p_target_m[i])) {
      clamped = true;
      p_target_m[i] = std::isfinite(p_target_m[i]) ? c : 0.5 * (min_m_[i] + max_m_[i]);
    }
  }
  return clamped;
}

bool WorkspaceBox::contains_rt(const double* p_m, double margin_m) const {
  for (int i = 0; i < 3; ++i) {
    if (!(p_m[i] >= min_m_[i] - margin_m && p_m[i] <= max_m_[i] + margin_m)) return false;
  }
  return true;
}

double WorkspaceBox::outside_by_rt(const double* p_m) const {
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p_m[i])) return HUGE_VAL;
    worst = std::max({worst, min_m_[i] - p_m[i], p_m[i] - max_m_[i]});
  }
  return worst;
}

}  // namespace mtrf::safety
