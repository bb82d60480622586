// The robot description: every number the stack needs about one robot (joints, limits, gains,
// buses, rates, watchdogs, workspace, model files), as plain data in SI units with the unit in each
// field name (STYLE.md §1). Built once by load_description() (loader.hpp), which validates every
// field; code downstream may rely on the invariants stated here. Schema: docs/robot_description.md.
//
// This is the lowest layer of the stack: it depends on the standard library only (the loader adds
// yaml-cpp) and knows nothing of hw, safety, rt_controller or the message types.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mtrf::robot {

// Loop rates (docs/design.md §4). Invariants: all > 0, control_hz % policy_hz == 0,
// status_hz <= control_hz.
struct Rates {
  int control_hz = 1000;       // RT joint loop: read, safety, limiter, PD, write
  int status_hz = 100;         // controller_status_t / joint_state_t publication
  int policy_hz = 10;          // observation -> action
  int mocap_hz = 100;          // expected object-pose rate
  int task_phase_steps = 100;  // T: policy steps between task-graph queries
};

enum class BusProtocol { can_fd, classic };

// One CAN bus (docs/design.md §7). Invariants: for can_fd, data_bitrate_bps >= arbitration_bitrate_bps;
// for classic, data_bitrate_bps == arbitration_bitrate_bps.
struct BusSpec {
  std::string name;       // referenced by Joint::bus, e.g. "arm"
  std::string interface;  // OS interface name, e.g. "can0"
  BusProtocol protocol = BusProtocol::can_fd;
  std::int64_t arbitration_bitrate_bps = 1'000'000;
  std::int64_t data_bitrate_bps = 5'000'000;
  double max_load = 0.70;  // fraction of wire time the start-up budget allows
};

// A bit of the action's per-group enable mask: action_groups[i] is bit i (so at most 32 groups).
// joint_indices is derived at load: the joints (indices into Description::joints) naming it.
struct ActionGroup {
  std::string name;  // e.g. "arm", "finger_ff"
  std::vector<int> joint_indices;
};

enum class JointKind { arm, hand };

// Invariants: position_min_rad < position_max_rad; 0 <= soft_margin_rad < half the range;
// every other limit > 0.
struct Limits {
  double position_min_rad = 0.0;
  double position_max_rad = 0.0;
  double soft_margin_rad = 0.0;  // targets are clamped this far inside the hard range
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;
  double jerk_rad_s3 = 0.0;
  double torque_Nm = 0.0;
  double torque_rate_Nm_s = 0.0;
  double temperature_max_C = 0.0;
};

// Joint PD gains: tau = kp (q* - q) + kd (qd* - qd) + tau_ff (docs/design.md §6). kp > 0, kd >= 0.
struct Gains {
  double kp_Nm_per_rad = 0.0;
  double kd_Nm_s_per_rad = 0.0;
};

// One revolute joint. Invariants: name unique; bus and action_group name an entry of
// Description::buses / action_groups (bus_index / action_group_index are those entries' indices);
// node_id in 1..127 and unique on its bus; home_rad inside the range shrunk by soft_margin_rad.
struct Joint {
  std::string name;
  JointKind kind = JointKind::arm;
  std::string action_group;
  std::string bus;
  int bus_index = -1;
  int action_group_index = -1;
  int node_id = 0;
  double home_rad = 0.0;
  // Spring-applied brake that holds the joint while its drive has no power (an e-stop): the
  // static torque it holds [N·m]; 0 = no brake.
  double holding_brake_Nm = 0.0;
  Limits limits;
  Gains gains;
};

// Watchdog thresholds (docs/design.md §6). Invariants: all > 0, action_safe_idle_ms > action_hold_ms.
struct Watchdogs {
  double action_hold_ms = 200.0;        // no valid action for this long: RUNNING -> HOLD
  double action_safe_idle_ms = 2000.0;  // ... and for this long: HOLD -> SAFE_IDLE
  int reply_missing_cycles = 5;         // consecutive cycles without a joint reply: FAULT
  int overrun_consecutive_max = 20;     // consecutive deadline overruns: FAULT
  int overrun_single_max_periods = 5;   // one overrun longer than this many periods: FAULT
  double mocap_stale_ms = 50.0;         // older object pose: marked invalid in the observation
  double motor_timeout_ms = 25.0;       // motor firmware: no command this long -> zero torque
};

// End-effector box in the world frame (m). Invariant: min_m[i] < max_m[i] for each axis x, y, z.
struct Workspace {
  std::array<double, 3> min_m{};
  std::array<double, 3> max_m{};
};

// Model file paths exactly as written in the YAML; use Description::resolve_path() to open them.
// The loader does not require the files to exist: the component that opens them checks that.
struct Models {
  std::string robot_mjcf;       // full model (sim_bridge physics)
  std::string kinematics_mjcf;  // kinematic model (rt_controller IK and gravity compensation)
};

struct Description {
  std::string name;         // human-readable, e.g. "dhand_sawyer"
  std::string id;           // LCM channel prefix, e.g. "dhand0" -> "dhand0/STATE"
  std::string source_path;  // file (or source name) the description was loaded from
  Rates rates;
  std::vector<BusSpec> buses;
  std::vector<ActionGroup> action_groups;
  std::vector<Joint> joints;
  Watchdogs watchdogs;
  Workspace workspace;
  Models models;
  std::string ee_site;  // MJCF site whose pose is the end effector for IK

  int n_joints() const { return static_cast<int>(joints.size()); }
  // Indices into joints of kind arm / hand, in file order.
  std::vector<int> arm_joints() const;
  std::vector<int> hand_joints() const;
  // Index into joints, or std::nullopt when no joint has that name.
  std::optional<int> joint_index(std::string_view joint_name) const;
  std::optional<int> bus_index(std::string_view bus_name) const;
  std::optional<int> action_group_index(std::string_view group_name) const;
  // Indices into joints of the joints on buses[bus], in file order.
  std::vector<int> joints_on_bus(int bus) const;
  // FNV-1a 64 of the joint names in file order joined by '\n' (no trailing '\n'). The message
  // contract carries it in joint_state_t so a receiver detects a joint-layout mismatch.
  std::uint64_t joint_names_hash() const;
  // Resolves a path from the YAML (e.g. models.robot_mjcf). Absolute paths are returned unchanged.
  // Relative paths are relative to the repository root when source_path lies in
  // <root>/config/robots/, else to source_path's directory. Pure string work: no file is touched.
  std::string resolve_path(const std::string& path) const;
};

// 64-bit FNV-1a (offset basis 0xcbf29ce484222325, prime 0x100000001b3) of the bytes of text.
std::uint64_t fnv1a64(std::string_view text);

std::string_view to_string(BusProtocol protocol);
std::string_view to_string(JointKind kind);

}  // namespace mtrf::robot
