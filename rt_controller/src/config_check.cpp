#include "mtrf/rt_controller/config_check.hpp"

#include <algorithm>
#include <exception>

#include "mtrf/hw/budget.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"

namespace mtrf::rt {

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
  } catch (const std::exception& e) {
    out.report += std::string("refused: ") + e.what() + "\n";
    out.ok = false;
  }
  return out;
}

}  // namespace mtrf::rt
