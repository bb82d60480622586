#pragma once
// `rt_controller --robot FILE --check-config`: everything the controller verifies before it
// starts, printed as a report: the robot description (loader validation), the bus layout and
// its load budget (docs/design.md §7, refused above each bus's max_load), the safety limits.

#include <string>

namespace mtrf::rt {

struct ConfigCheck {
  bool ok = false;
  std::string report;  // human-readable; on failure it says what is wrong and what to change
};

ConfigCheck check_config(const std::string& robot_path);

}  // namespace mtrf::rt
