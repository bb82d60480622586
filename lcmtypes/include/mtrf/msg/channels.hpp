#pragma once
// LCM channel names (docs/design.md §5). Every channel is prefixed by the robot id so one host can
// drive several robots: "<robot>/<NAME>", e.g. "dhand0/ACTION".

#include <string>
#include <string_view>

namespace mtrf::msg {

inline constexpr std::string_view kChannelState = "STATE";                   // joint_state_t
inline constexpr std::string_view kChannelObservation = "OBS";               // observation_t
inline constexpr std::string_view kChannelAction = "ACTION";                 // action_t
inline constexpr std::string_view kChannelCommand = "COMMAND";               // command_t
inline constexpr std::string_view kChannelControllerStatus = "CTRL_STATUS";  // controller_status_t
inline constexpr std::string_view kChannelSafetyEvent = "SAFETY_EVENT";      // safety_event_t
inline constexpr std::string_view kChannelMocap = "MOCAP";                   // mocap_t
inline constexpr std::string_view kChannelSimCommand = "SIM_COMMAND";        // sim_command_t
// sim_bridge's full MuJoCo state at the policy rate, as the set_state command that restores it
// (evaluation's start states; docs/sim_bridge.md "SIM_STATE").
inline constexpr std::string_view kChannelSimState = "SIM_STATE";  // sim_command_t
inline constexpr std::string_view kChannelTraining = "TRAINING";             // training_stats_t

// "<robot_id>/<name>".
inline std::string channel(std::string_view robot_id, std::string_view name) {
  std::string c(robot_id);
  c.append("/").append(name);
  return c;
}

}  // namespace mtrf::msg
