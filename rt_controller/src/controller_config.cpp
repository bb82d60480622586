#include "mtrf/rt_controller/controller_config.hpp"

#include "mtrf/robot_bindings/bindings.hpp"

namespace mtrf::rt {

ControllerConfig make_controller_config(const robot::Description& d) {
  ControllerConfig c;
  c.period_s = 1.0 / d.rates.control_hz;
  const std::vector<safety::JointLimits> limits = robot::to_safety_limits(d);
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const robot::Joint& rj = d.joints[j];
    JointConfig jc;
    jc.limits = limits[j];
    jc.acceleration_rad_s2 = rj.limits.acceleration_rad_s2;
    jc.jerk_rad_s3 = rj.limits.jerk_rad_s3;
    jc.kp_Nm_per_rad = rj.gains.kp_Nm_per_rad;
    jc.kd_Nm_s_per_rad = rj.gains.kd_Nm_s_per_rad;
    jc.home_rad = rj.home_rad;
    jc.arm = rj.kind == robot::JointKind::arm;
    c.joints.push_back(jc);
  }
  c.action_hold_s = d.watchdogs.action_hold_ms / 1000.0;
  c.action_safe_idle_s = d.watchdogs.action_safe_idle_ms / 1000.0;
  c.reply_missing_cycles = d.watchdogs.reply_missing_cycles;
  c.overrun_consecutive_max = d.watchdogs.overrun_consecutive_max;
  c.overrun_single_max_periods = d.watchdogs.overrun_single_max_periods;
  c.has_workspace = true;
  c.workspace_min_m = d.workspace.min_m;
  c.workspace_max_m = d.workspace.max_m;
  return c;
}

}  // namespace mtrf::rt
