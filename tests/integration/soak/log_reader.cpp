#include "log_reader.hpp"

#include <stdexcept>

#include <lcm/lcm-cpp.hpp>
#include <mtrf/controller_status_t.hpp>
#include <mtrf/joint_state_t.hpp>
#include <mtrf/observation_t.hpp>
#include <mtrf/sim_command_t.hpp>

#include "mtrf/msg/channels.hpp"

namespace mtrf::soak {

LogStats read_logs(const std::vector<std::string>& files, const robot::Description& robot,
                   const std::string& robot_id, Timeline& out) {
  const std::string status_ch = msg::channel(robot_id, msg::kChannelControllerStatus);
  const std::string obs_ch = msg::channel(robot_id, msg::kChannelObservation);
  const std::string state_ch = msg::channel(robot_id, msg::kChannelState);
  const std::string sim_ch = msg::channel(robot_id, msg::kChannelSimState);
  LogStats stats;
  for (const std::string& file : files) {
    lcm::LogFile log(file, "r");
    if (!log.good()) throw std::runtime_error("cannot read LCM log '" + file + "'");
    while (const lcm::LogEvent* ev = log.readNextEvent()) {
      ++stats.events;
      const void* data = ev->data;
      const int size = ev->datalen;
      if (ev->channel == status_ch) {
        controller_status_t m;
        if (m.decode(data, 0, size) < 0) {
          ++stats.undecodable;
          continue;
        }
        out.status.push_back({m.utime, m.mode, m.fault_bits, m.session_id, m.cycles, m.overruns,
                              m.skipped_periods});
      } else if (ev->channel == obs_ch) {
        observation_t m;
        if (m.decode(data, 0, size) < 0) {
          ++stats.undecodable;
          continue;
        }
        out.obs.push_back({m.utime, m.object_valid != 0});
      } else if (ev->channel == state_ch) {
        joint_state_t m;
        if (m.decode(data, 0, size) < 0) {
          ++stats.undecodable;
          continue;
        }
        ++out.states;
        check_limits(m, robot, out.excesses);
      } else if (ev->channel == sim_ch) {
        sim_command_t m;
        if (m.decode(data, 0, size) < 0) {
          ++stats.undecodable;
          continue;
        }
        out.sim_clock.push_back({m.utime, m.value, m.duration_s});
      }
    }
  }
  return stats;
}

}  // namespace mtrf::soak
