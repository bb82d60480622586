#include "mtrf/robot_description/loader.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "yaml_reader.hpp"

namespace mtrf::robot {

namespace {

using detail::at_index;
using detail::format_number;
using detail::join;
using detail::Reader;

// Sanity ranges for bit rates: ISO 11898-1 arbitration phase up to 1 Mbit/s; CAN FD data phase
// up to 8 Mbit/s (the fastest common transceivers).
constexpr std::int64_t kMinArbitrationBps = 10'000;
constexpr std::int64_t kMaxArbitrationBps = 1'000'000;
constexpr std::int64_t kMaxDataBps = 8'000'000;
constexpr int kMaxActionGroups = 32;            // bits of the action's enable mask
constexpr std::size_t kMaxInterfaceChars = 15;  // IFNAMSIZ - 1

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

constexpr const char* kIdentifierRule = "must be non-empty and use only letters, digits and '_'";

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  return out;
}

// Reads map[key] as an identifier; reports a bad one.
std::optional<std::string> identifier_at(Reader& r, const YAML::Node& map, const std::string& path,
                                         std::string_view key) {
  auto value = r.string_at(map, path, key);
  if (value && !is_identifier(*value)) {
    r.fail(map[std::string(key)], join(path, key), kIdentifierRule);
    return std::nullopt;
  }
  return value;
}

// Reads map[key] as a number and reports it unless it is > 0 (or >= 0 when allow_zero).
std::optional<double> positive_at(Reader& r, const YAML::Node& map, const std::string& path,
                                  std::string_view key, bool allow_zero = false) {
  auto value = r.number_at(map, path, key);
  if (!value) return std::nullopt;
  const bool ok = allow_zero ? *value >= 0.0 : *value > 0.0;
  if (!ok) {
    r.fail(map[std::string(key)], join(path, key), allow_zero ? "must be >= 0" : "must be > 0");
    return std::nullopt;
  }
  return value;
}

// Reads map[key] as an integer in [lo, hi]; reports it otherwise.
std::optional<std::int64_t> integer_in_at(Reader& r, const YAML::Node& map, const std::string& path,
                                          std::string_view key, std::int64_t lo, std::int64_t hi,
                                          const std::string& rule) {
  auto value = r.integer_at(map, path, key);
  if (!value) return std::nullopt;
  if (*value < lo || *value > hi) {
    r.fail(map[std::string(key)], join(path, key), rule);
    return std::nullopt;
  }
  return value;
}

std::optional<std::int64_t> positive_integer_at(Reader& r, const YAML::Node& map,
                                                const std::string& path, std::string_view key) {
  auto value = r.integer_at(map, path, key);
  if (!value) return std::nullopt;
  if (*value <= 0 || *value > 1'000'000'000) {
    r.fail(map[std::string(key)], join(path, key), *value <= 0 ? "must be > 0" : "must be <= 1e9");
    return std::nullopt;
  }
  return value;
}

void read_rates(Reader& r, const YAML::Node& root, Rates& out) {
  const std::string path = "rates";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_map(*node, path)) return;
  r.check_keys(*node, path,
               {"control_hz", "status_hz", "policy_hz", "mocap_hz", "task_phase_steps"});
  const auto control = positive_integer_at(r, *node, path, "control_hz");
  const auto status = positive_integer_at(r, *node, path, "status_hz");
  const auto policy = positive_integer_at(r, *node, path, "policy_hz");
  const auto mocap = positive_integer_at(r, *node, path, "mocap_hz");
  const auto phase = positive_integer_at(r, *node, path, "task_phase_steps");
  if (control) out.control_hz = static_cast<int>(*control);
  if (status) out.status_hz = static_cast<int>(*status);
  if (policy) out.policy_hz = static_cast<int>(*policy);
  if (mocap) out.mocap_hz = static_cast<int>(*mocap);
  if (phase) out.task_phase_steps = static_cast<int>(*phase);
  if (control && policy && *control % *policy != 0) {
    r.fail((*node)["control_hz"], join(path, "control_hz"),
           "must be a multiple of rates.policy_hz (" + std::to_string(*policy) + ")");
  }
  if (control && status && *status > *control) {
    r.fail((*node)["status_hz"], join(path, "status_hz"),
           "must be <= rates.control_hz (" + std::to_string(*control) + ")");
  }
}

void read_bus(Reader& r, const YAML::Node& node, const std::string& path, BusSpec& bus) {
  if (!r.expect_map(node, path)) return;
  r.check_keys(
      node, path,
      {"name", "interface", "protocol", "arbitration_bitrate_bps", "data_bitrate_bps", "max_load"});
  if (auto name = identifier_at(r, node, path, "name")) bus.name = *name;
  if (auto interface = r.string_at(node, path, "interface")) {
    const bool ok = !interface->empty() && interface->size() <= kMaxInterfaceChars &&
                    interface->find_first_of(" \t/") == std::string::npos;
    if (ok) {
      bus.interface = *interface;
    } else {
      r.fail(node["interface"], join(path, "interface"),
             "must be a network interface name (1..15 characters, no spaces or '/')");
    }
  }
  std::optional<BusProtocol> protocol;
  if (auto text = r.string_at(node, path, "protocol")) {
    if (*text == "can_fd") {
      protocol = BusProtocol::can_fd;
    } else if (*text == "classic") {
      protocol = BusProtocol::classic;
    } else {
      r.fail(node["protocol"], join(path, "protocol"), "must be one of can_fd, classic");
    }
  }
  if (protocol) bus.protocol = *protocol;
  const auto arbitration = integer_in_at(
      r, node, path, "arbitration_bitrate_bps", kMinArbitrationBps, kMaxArbitrationBps,
      "must be in [" + std::to_string(kMinArbitrationBps) + ", " +
          std::to_string(kMaxArbitrationBps) + "] (CAN arbitration phase)");
  if (arbitration) bus.arbitration_bitrate_bps = *arbitration;

  const bool classic = protocol == BusProtocol::classic;
  const auto data = r.integer_at(node, path, "data_bitrate_bps", /*required=*/!classic);
  const std::string data_path = join(path, "data_bitrate_bps");
  if (data && arbitration && protocol) {
    if (classic && *data != *arbitration) {
      r.fail(node["data_bitrate_bps"], data_path,
             "must equal arbitration_bitrate_bps (" + std::to_string(*arbitration) +
                 ") on a classic bus, or be absent");
    } else if (!classic && *data < *arbitration) {
      r.fail(node["data_bitrate_bps"], data_path,
             "must be >= arbitration_bitrate_bps (" + std::to_string(*arbitration) + ")");
    } else if (!classic && *data > kMaxDataBps) {
      r.fail(node["data_bitrate_bps"], data_path,
             "must be <= " + std::to_string(kMaxDataBps) + " (CAN FD data phase)");
    } else {
      bus.data_bitrate_bps = *data;
    }
  } else if (classic && arbitration) {
    bus.data_bitrate_bps = *arbitration;
  }

  if (const auto load = r.number_at(node, path, "max_load", /*required=*/false)) {
    if (*load > 0.0 && *load <= 1.0) {
      bus.max_load = *load;
    } else {
      r.fail(node["max_load"], join(path, "max_load"), "must be in (0, 1]");
    }
  }
}

// Returns false when some bus has no valid name (joints naming it would read as unknown).
bool read_buses(Reader& r, const YAML::Node& root, std::vector<BusSpec>& out) {
  const std::string path = "buses";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_sequence(*node, path)) return false;
  bool names_complete = true;
  if (node->size() == 0) r.fail(*node, path, "must list at least one bus");
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    const std::string item_path = at_index(path, i);
    BusSpec bus;
    read_bus(r, item, item_path, bus);
    if (bus.name.empty()) names_complete = false;
    for (std::size_t j = 0; j < out.size(); ++j) {
      if (!bus.name.empty() && out[j].name == bus.name) {
        r.fail(item["name"], join(item_path, "name"),
               "duplicate of " + at_index(path, j) + ".name");
      }
      if (!bus.interface.empty() && out[j].interface == bus.interface) {
        r.fail(item["interface"], join(item_path, "interface"),
               "duplicate of " + at_index(path, j) + ".interface");
      }
    }
    out.push_back(std::move(bus));
  }
  return names_complete;
}

// Returns false when some entry is not a valid name (see read_buses).
bool read_action_groups(Reader& r, const YAML::Node& root, std::vector<ActionGroup>& out) {
  const std::string path = "action_groups";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_sequence(*node, path)) return false;
  bool names_complete = true;
  if (node->size() == 0) r.fail(*node, path, "must list at least one action group");
  if (node->size() > static_cast<std::size_t>(kMaxActionGroups)) {
    r.fail(*node, path,
           "must list at most " + std::to_string(kMaxActionGroups) +
               " groups (one bit each in the action's enable mask)");
  }
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    const std::string item_path = at_index(path, i);
    auto name = r.string(item, item_path);
    if (!name) {
      names_complete = false;
      continue;
    }
    if (!is_identifier(*name)) {
      r.fail(item, item_path, kIdentifierRule);
      names_complete = false;
      continue;
    }
    for (std::size_t j = 0; j < out.size(); ++j) {
      if (out[j].name == *name) r.fail(item, item_path, "duplicate of " + at_index(path, j));
    }
    out.push_back({*name, {}});
  }
  return names_complete;
}

void read_models(Reader& r, const YAML::Node& root, Models& out) {
  const std::string path = "models";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_map(*node, path)) return;
  r.check_keys(*node, path, {"robot_mjcf", "kinematics_mjcf"});
  for (const auto& [key, field] : {std::pair{"robot_mjcf", &out.robot_mjcf},
                                   std::pair{"kinematics_mjcf", &out.kinematics_mjcf}}) {
    if (auto value = r.string_at(*node, path, key)) {
      if (value->empty()) {
        r.fail((*node)[key], join(path, key), "must be a non-empty path");
      } else {
        *field = *value;
      }
    }
  }
}

std::optional<std::array<double, 3>> read_xyz(Reader& r, const YAML::Node& map,
                                              const std::string& path, std::string_view key) {
  const auto node = r.child(map, path, key);
  if (!node) return std::nullopt;
  const std::string key_path = join(path, key);
  if (!node->IsSequence() || node->size() != 3) {
    r.fail(*node, key_path, "must be a sequence of 3 numbers [x, y, z]");
    return std::nullopt;
  }
  std::array<double, 3> xyz{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = r.number((*node)[i], at_index(key_path, i));
    if (v) {
      xyz[i] = *v;
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return xyz;
}

void read_workspace(Reader& r, const YAML::Node& root, Workspace& out) {
  const std::string path = "workspace";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_map(*node, path)) return;
  r.check_keys(*node, path, {"min_m", "max_m"});
  const auto lo = read_xyz(r, *node, path, "min_m");
  const auto hi = read_xyz(r, *node, path, "max_m");
  if (lo) out.min_m = *lo;
  if (hi) out.max_m = *hi;
  if (!lo || !hi) return;
  for (std::size_t i = 0; i < 3; ++i) {
    if ((*lo)[i] >= (*hi)[i]) {
      r.fail(
          (*node)["min_m"][i], at_index(join(path, "min_m"), i),
          "must be < " + at_index(join(path, "max_m"), i) + " (" + format_number((*hi)[i]) + ")");
    }
  }
}

void read_watchdogs(Reader& r, const YAML::Node& root, Watchdogs& out) {
  const std::string path = "watchdogs";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_map(*node, path)) return;
  r.check_keys(
      *node, path,
      {"action_hold_ms", "action_safe_idle_ms", "reply_missing_cycles", "overrun_consecutive_max",
       "overrun_single_max_periods", "mocap_stale_ms", "motor_timeout_ms"});
  const auto hold = positive_at(r, *node, path, "action_hold_ms");
  const auto safe_idle = positive_at(r, *node, path, "action_safe_idle_ms");
  if (hold) out.action_hold_ms = *hold;
  if (safe_idle) out.action_safe_idle_ms = *safe_idle;
  if (hold && safe_idle && *safe_idle <= *hold) {
    r.fail((*node)["action_safe_idle_ms"], join(path, "action_safe_idle_ms"),
           "must be > watchdogs.action_hold_ms (" + format_number(*hold) + ")");
  }
  if (auto v = positive_integer_at(r, *node, path, "reply_missing_cycles")) {
    out.reply_missing_cycles = static_cast<int>(*v);
  }
  if (auto v = positive_integer_at(r, *node, path, "overrun_consecutive_max")) {
    out.overrun_consecutive_max = static_cast<int>(*v);
  }
  if (auto v = positive_integer_at(r, *node, path, "overrun_single_max_periods")) {
    out.overrun_single_max_periods = static_cast<int>(*v);
  }
  if (auto v = positive_at(r, *node, path, "mocap_stale_ms")) out.mocap_stale_ms = *v;
  if (auto v = positive_at(r, *node, path, "motor_timeout_ms")) out.motor_timeout_ms = *v;
}

void read_limits(Reader& r, const YAML::Node& map, const std::string& path, Limits& out,
                 bool& range_ok) {
  range_ok = false;
  if (!r.expect_map(map, path)) return;
  r.check_keys(
      map, path,
      {"position_min_rad", "position_max_rad", "soft_margin_rad", "velocity_rad_s",
       "acceleration_rad_s2", "jerk_rad_s3", "torque_Nm", "torque_rate_Nm_s", "temperature_max_C"});
  const auto lo = r.number_at(map, path, "position_min_rad");
  const auto hi = r.number_at(map, path, "position_max_rad");
  const auto margin = positive_at(r, map, path, "soft_margin_rad", /*allow_zero=*/true);
  if (lo) out.position_min_rad = *lo;
  if (hi) out.position_max_rad = *hi;
  if (margin) out.soft_margin_rad = *margin;
  if (lo && hi) {
    if (*lo >= *hi) {
      r.fail(map["position_min_rad"], join(path, "position_min_rad"),
             "must be < position_max_rad (" + format_number(*hi) + ")");
    } else if (margin && 2.0 * *margin >= *hi - *lo) {
      r.fail(map["soft_margin_rad"], join(path, "soft_margin_rad"),
             "must be < half the position range (" + format_number(0.5 * (*hi - *lo)) + ")");
    } else if (margin) {
      range_ok = true;
    }
  }
  for (const auto& [key, field] :
       {std::pair{"velocity_rad_s", &out.velocity_rad_s},
        std::pair{"acceleration_rad_s2", &out.acceleration_rad_s2},
        std::pair{"jerk_rad_s3", &out.jerk_rad_s3}, std::pair{"torque_Nm", &out.torque_Nm},
        std::pair{"torque_rate_Nm_s", &out.torque_rate_Nm_s},
        std::pair{"temperature_max_C", &out.temperature_max_C}}) {
    if (auto v = positive_at(r, map, path, key)) *field = *v;
  }
}

void read_gains(Reader& r, const YAML::Node& map, const std::string& path, Gains& out) {
  if (!r.expect_map(map, path)) return;
  r.check_keys(map, path, {"kp_Nm_per_rad", "kd_Nm_s_per_rad"});
  if (auto v = positive_at(r, map, path, "kp_Nm_per_rad")) out.kp_Nm_per_rad = *v;
  if (auto v = positive_at(r, map, path, "kd_Nm_s_per_rad", /*allow_zero=*/true)) {
    out.kd_Nm_s_per_rad = *v;
  }
}

// Reads joints[i] and checks it against the buses, action groups and earlier joints.
// Which name lists are complete enough to call a name missing from them unknown.
struct KnownNames {
  bool buses = true;
  bool action_groups = true;
};

void read_joint(Reader& r, const YAML::Node& node, const std::string& path, std::size_t index,
                const KnownNames& known_names, Description& d) {
  Joint joint;
  if (!r.expect_map(node, path)) {
    d.joints.push_back(std::move(joint));
    return;
  }
  r.check_keys(node, path,
               {"name", "kind", "action_group", "bus", "node_id", "home_rad", "holding_brake_Nm",
                "limits", "gains"});
  if (auto name = identifier_at(r, node, path, "name")) {
    for (std::size_t j = 0; j < index; ++j) {
      if (d.joints[j].name == *name) {
        r.fail(node["name"], join(path, "name"), "duplicate of " + at_index("joints", j) + ".name");
      }
    }
    joint.name = *name;
  }
  if (auto kind = r.string_at(node, path, "kind")) {
    if (*kind == "arm") {
      joint.kind = JointKind::arm;
    } else if (*kind == "hand") {
      joint.kind = JointKind::hand;
    } else {
      r.fail(node["kind"], join(path, "kind"), "must be one of arm, hand");
    }
  }
  if (auto group = r.string_at(node, path, "action_group")) {
    joint.action_group = *group;
    if (auto gi = d.action_group_index(*group)) {
      joint.action_group_index = *gi;
    } else if (known_names.action_groups) {
      std::vector<std::string> known;
      for (const ActionGroup& g : d.action_groups) known.push_back(g.name);
      r.fail(node["action_group"], join(path, "action_group"),
             "unknown action group (known: " + join_names(known) + ")");
    }
  }
  if (auto bus = r.string_at(node, path, "bus")) {
    joint.bus = *bus;
    if (auto bi = d.bus_index(*bus)) {
      joint.bus_index = *bi;
    } else if (known_names.buses) {
      std::vector<std::string> known;
      for (const BusSpec& b : d.buses) known.push_back(b.name);
      r.fail(node["bus"], join(path, "bus"), "unknown bus (known: " + join_names(known) + ")");
    }
  }
  if (auto id =
          integer_in_at(r, node, path, "node_id", 1, 127, "must be in [1, 127] (CAN node id)")) {
    joint.node_id = static_cast<int>(*id);
    if (joint.bus_index >= 0) {
      for (std::size_t j = 0; j < index; ++j) {
        const Joint& other = d.joints[j];
        if (other.bus_index == joint.bus_index && other.node_id == joint.node_id) {
          r.fail(node["node_id"], join(path, "node_id"),
                 "duplicate on bus '" + joint.bus + "' (" + at_index("joints", j) + " '" +
                     other.name + "' has it)");
        }
      }
    }
  }
  const auto home = r.number_at(node, path, "home_rad");
  if (home) joint.home_rad = *home;
  bool range_ok = false;
  if (auto limits = r.child(node, path, "limits")) {
    read_limits(r, *limits, join(path, "limits"), joint.limits, range_ok);
  }
  if (home && range_ok) {
    const Limits& l = joint.limits;
    const double lo = l.position_min_rad + l.soft_margin_rad;
    const double hi = l.position_max_rad - l.soft_margin_rad;
    if (*home < lo || *home > hi) {
      r.fail(node["home_rad"], join(path, "home_rad"),
             "must be within the position range less the soft margin [" + format_number(lo) + ", " +
                 format_number(hi) + "]");
    }
  }
  if (auto gains = r.child(node, path, "gains")) {
    read_gains(r, *gains, join(path, "gains"), joint.gains);
  }
  if (node["holding_brake_Nm"]) {
    if (auto brake = positive_at(r, node, path, "holding_brake_Nm", /*allow_zero=*/true))
      joint.holding_brake_Nm = *brake;
  }
  d.joints.push_back(std::move(joint));
}

void read_joints(Reader& r, const YAML::Node& root, const KnownNames& known_names, Description& d) {
  const std::string path = "joints";
  const auto node = r.child(root, "", path);
  if (!node || !r.expect_sequence(*node, path)) return;
  if (node->size() == 0) r.fail(*node, path, "must list at least one joint");
  for (std::size_t i = 0; i < node->size(); ++i) {
    read_joint(r, (*node)[i], at_index(path, i), i, known_names, d);
  }
  for (int i = 0; i < d.n_joints(); ++i) {
    const int g = d.joints[static_cast<std::size_t>(i)].action_group_index;
    if (g >= 0) d.action_groups[static_cast<std::size_t>(g)].joint_indices.push_back(i);
  }
}

Description read_description(Reader& r, const YAML::Node& root, const std::string& source) {
  Description d;
  d.source_path = source;
  if (!root.IsMap()) {
    r.fail(root, "", "expected a map of the description's sections");
    return d;
  }
  r.check_keys(root, "",
               {"name", "id", "rates", "buses", "action_groups", "joints", "watchdogs", "workspace",
                "models", "ee_site"});
  if (auto name = identifier_at(r, root, "", "name")) d.name = *name;
  if (auto id = identifier_at(r, root, "", "id")) d.id = *id;
  read_rates(r, root, d.rates);
  KnownNames known_names;
  known_names.buses = read_buses(r, root, d.buses);
  known_names.action_groups = read_action_groups(r, root, d.action_groups);
  read_watchdogs(r, root, d.watchdogs);
  read_workspace(r, root, d.workspace);
  read_models(r, root, d.models);
  if (auto site = r.string_at(root, "", "ee_site")) {
    if (site->empty()) {
      r.fail(root["ee_site"], "ee_site", "must be a non-empty MJCF site name");
    } else {
      d.ee_site = *site;
    }
  }
  read_joints(r, root, known_names, d);
  return d;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i > 0) out += '\n';
    out += lines[i];
  }
  return out;
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> errors)
    : std::runtime_error(join_lines(errors)), errors_(std::move(errors)) {}

Description load_description_from_string(const std::string& text, const std::string& source_name) {
  Reader r(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    r.fail_at(e.mark.line, e.mark.column, "YAML syntax error: " + e.msg);
    throw ConfigError(r.take_errors());
  }
  Description d;
  try {
    d = read_description(r, root, source_name);
  } catch (const YAML::Exception& e) {
    // The reader checks types before converting, so this means a yaml-cpp surprise: still say
    // where.
    r.fail_at(e.mark.line, e.mark.column, std::string("cannot read description: ") + e.what());
  }
  if (!r.ok()) throw ConfigError(r.take_errors());
  return d;
}

Description load_description(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(
        {path + ": cannot open robot description (" + std::generic_category().message(err) + ")"});
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError({path + ": cannot read robot description"});
  return load_description_from_string(text.str(), path);
}

Description with_id(Description d, const std::string& id) {
  if (!is_identifier(id)) {
    throw ConfigError({d.source_path + ": id = " + id + " (override): " + kIdentifierRule});
  }
  d.id = id;
  return d;
}

}  // namespace mtrf::robot
