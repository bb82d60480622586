#include "mtrf/rt_controller/config_check.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "mtrf/hw/budget.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"

namespace mtrf::rt {
namespace {

// The end effector at the home pose against the workspace box: INIT and RECOVERING end at home
// and a measured EE outside the box faults, so a home outside it could never be left.
std::string check_home(const robot::Description& d, bool& ok) {
  MjcfModel model(d.resolve_path(d.models.kinematics_mjcf), d);
  MujocoGravity gravity(model);
  std::vector<double> q, tau(d.joints.size(), 0.0);
  for (const robot::Joint& j : d.joints) q.push_back(j.home_rad);
  gravity.gravity_rt(q.data(), tau.data());
  double ee[3];
  if (!gravity.ee_position_rt(ee)) return "home pose: the model has no end-effector site\n";
  char at[96];
  std::snprintf(at, sizeof at, "(%.3f, %.3f, %.3f) m", ee[0], ee[1], ee[2]);
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    const double lo = d.workspace.min_m[static_cast<std::size_t>(i)];
    const double hi = d.workspace.max_m[static_cast<std::size_t>(i)];
    if (ee[i] >= lo && ee[i] <= hi) continue;
    ok = false;
    char box[96];
    std::snprintf(box, sizeof box, "%c outside %.3f .. %.3f m", axes[i], lo, hi);
    std::string homes;
    for (const robot::Joint& j : d.joints) {
      char one[64];
      std::snprintf(one, sizeof one, "%s%s %.3f", homes.empty() ? "" : ", ", j.name.c_str(),
                    j.home_rad);
      homes += one;
    }
    return "refused: the home pose puts the end effector (" + d.ee_site + ") at " + at + ", " +
           box + " (workspace.min_m / max_m); change the box or the joints' home_rad (" + homes +
           ")\n";
  }
  return std::string("home pose: end effector at ") + at + ", inside the workspace box\n";
}

}  // namespace

ConfigCheck check_config(const std::string& robot_path) {
  ConfigCheck out;
  robot::Description d;
  try {
    d = robot::load_description(robot_path);
  } catch (const std::exception& e) {
    out.report = std::string("robot description refused:\n") + e.what() + "\n";
    return out;
  }
  out.report = "robot '" + d.name + "' (id " + d.id + "): " + std::to_string(d.joints.size()) +
               " joints, " + std::to_string(d.buses.size()) + " buses, control " +
               std::to_string(d.rates.control_hz) + " Hz\n";
  try {
    safety::check_limits(robot::to_safety_limits(d));
    const hw::Layout layout = robot::to_hw_layout(d);
    double max_load = 1.0;
    for (const auto& b : d.buses) max_load = std::min(max_load, b.max_load);
    const hw::BudgetReport budget =
        hw::budget(layout, static_cast<uint32_t>(d.rates.control_hz), max_load);
    out.report += hw::format_budget_table(budget);
    out.ok = budget.ok;
    out.report += check_home(d, out.ok);
  } catch (const std::exception& e) {
    out.report += std::string("refused: ") + e.what() + "\n";
    out.ok = false;
  }
  return out;
}

}  // namespace mtrf::rt
