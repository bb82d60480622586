#pragma once
// A fault schedule: SIM_COMMANDs that sim_bridge applies by itself at given sim times
// (`sim_bridge --faults FILE`), so a long run can be exercised unattended. YAML:
//
//   faults:
//     - {at_s: 5.0, fault: bus_off, target: fingers12, duration_s: 0.05}
//     - {at_s: 8.0, fault: frame_drop, value: 0.02, duration_s: 2.0}
//     - {at_s: 9.0, clear: mocap_dropout}
//
// fault/clear names are sim_command_t's FAULT_* in snake case (all, frame_drop, frame_delay,
// frame_corrupt, bus_off, motor_fault, encoder_spike, mocap_dropout, estop, object_push).
// Every entry is validated at load like a received SIM_COMMAND; errors name the file, the key
// path, the value and the rule.

#include <cstddef>
#include <string>
#include <vector>

#include <mtrf/sim_command_t.hpp>

namespace mtrf::sim {

struct ScheduledCommand {
  double at_s = 0;  // sim time
  sim_command_t command;
};

class FaultSchedule {
 public:
  // Throws std::runtime_error listing every problem of the file, one per line.
  static FaultSchedule load(const std::string& path);
  static FaultSchedule from_string(const std::string& yaml, const std::string& source);

  // The next command due at sim time now_s, in schedule order, or nullptr.
  const sim_command_t* due(double now_s);
  std::size_t size() const { return entries_.size(); }

 private:
  std::vector<ScheduledCommand> entries_;  // sorted by at_s (stable)
  std::size_t next_ = 0;
};

}  // namespace mtrf::sim
