// Validation and grouping of the joint layout (docs/can_protocol.md §2-§3).
#include "mtrf/hw/layout.hpp"

#include <set>
#include <stdexcept>

#include "mtrf/hw/frame.hpp"

namespace mtrf::hw {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument(what);
}

void validate_bus(const BusSpec& b) {
  if (b.name.empty()) fail("a bus has an empty name: every bus needs a unique name");
  if (b.interface.empty()) fail("bus '" + b.name + "' has an empty interface: set e.g. can0");
  if (b.arbitration_bitrate_bps == 0 || b.arbitration_bitrate_bps > 1'000'000) {
    fail("bus '" + b.name + "' arbitration_bitrate_bps is " +
         std::to_string(b.arbitration_bitrate_bps) + ": must be in (0, 1000000]");
  }
  if (b.kind == BusKind::kCanFd &&
      (b.data_bitrate_bps < b.arbitration_bitrate_bps || b.data_bitrate_bps > 12'000'000)) {
    fail("bus '" + b.name + "' data_bitrate_bps is " + std::to_string(b.data_bitrate_bps) +
         ": must be >= the arbitration bit rate (" + std::to_string(b.arbitration_bitrate_bps) +
         ") and <= 12000000");
  }
}

}  // namespace

std::optional<BusKind> parse_bus_kind(std::string_view protocol) noexcept {
  if (protocol == "can_fd") return BusKind::kCanFd;
  if (protocol == "classic") return BusKind::kClassic;
  return std::nullopt;
}

const char* to_string(BusKind kind) noexcept {
  return kind == BusKind::kCanFd ? "can_fd" : "classic";
}

int Layout::find_bus(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < buses.size(); ++i) {
    if (buses[i].spec.name == name) return static_cast<int>(i);
  }
  return -1;
}

int Layout::find_joint(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Layout make_layout(std::vector<BusSpec> buses, std::vector<JointNode> joints) {
  using namespace protocol;
  Layout L;
  if (buses.empty()) fail("no buses: a layout needs at least one bus");
  if (joints.size() > 0xffff) fail("more than 65535 joints");
  std::set<std::string> bus_names;
  for (auto& b : buses) {
    validate_bus(b);
    if (!bus_names.insert(b.name).second) fail("bus name '" + b.name + "' appears twice");
    BusLayout bl;
    bl.spec = std::move(b);
    bl.group_of_command_id.fill(-1);
    bl.group_of_reply_id.fill(-1);
    L.buses.push_back(std::move(bl));
  }
  L.joints = std::move(joints);
  L.placement.resize(L.joints.size());
  L.scale.resize(L.joints.size());
  std::set<std::string> joint_names;
  std::vector<std::set<int>> node_ids(L.buses.size());
  // Explicit FD group -> joints, per bus.
  std::vector<std::vector<std::vector<std::uint16_t>>> fd_groups(L.buses.size());
  std::vector<std::vector<std::uint16_t>> auto_joints(L.buses.size());
  for (std::size_t j = 0; j < L.joints.size(); ++j) {
    const JointNode& n = L.joints[j];
    if (n.name.empty()) fail("joint #" + std::to_string(j) + " has an empty name");
    if (!joint_names.insert(n.name).second) fail("joint name '" + n.name + "' appears twice");
    const int b = L.find_bus(n.bus);
    if (b < 0) fail("joint '" + n.name + "' names bus '" + n.bus + "', which is not declared");
    if (n.node_id < kMinNodeId || n.node_id > kMaxNodeId) {
      fail("joint '" + n.name + "' node_id is " + std::to_string(n.node_id) + ": must be in [" +
           std::to_string(kMinNodeId) + ", " + std::to_string(kMaxNodeId) + "]");
    }
    if (!node_ids[static_cast<std::size_t>(b)].insert(n.node_id).second) {
      fail("joint '" + n.name + "' node_id " + std::to_string(n.node_id) +
           " is already used on bus '" + n.bus + "': node ids must be unique per bus");
    }
    L.scale[j] = wire_scale(n.scale);
    const auto bi = static_cast<std::size_t>(b);
    L.buses[bi].joints.push_back(static_cast<std::uint16_t>(j));
    if (L.buses[bi].spec.kind == BusKind::kCanFd && n.group >= 0) {
      if (n.group >= kMaxGroupsPerBus) {
        fail("joint '" + n.name + "' group is " + std::to_string(n.group) + ": must be in [0, " +
             std::to_string(kMaxGroupsPerBus - 1) + "] or -1 (automatic)");
      }
      auto& groups = fd_groups[bi];
      if (groups.size() <= static_cast<std::size_t>(n.group)) groups.resize(n.group + 1);
      groups[static_cast<std::size_t>(n.group)].push_back(static_cast<std::uint16_t>(j));
    } else {
      auto_joints[bi].push_back(static_cast<std::uint16_t>(j));
    }
  }
  for (std::size_t bi = 0; bi < L.buses.size(); ++bi) {
    BusLayout& bus = L.buses[bi];
    std::vector<std::vector<std::uint16_t>> members;
    if (bus.spec.kind == BusKind::kClassic) {
      for (std::uint16_t j : auto_joints[bi]) members.push_back({j});
    } else {
      members = fd_groups[bi];
      // Automatic joints fill new groups after the explicit ones.
      std::vector<std::uint16_t> cur;
      for (std::uint16_t j : auto_joints[bi]) {
        cur.push_back(j);
        if (cur.size() == kMaxJointsPerGroup) {
          members.push_back(cur);
          cur.clear();
        }
      }
      if (!cur.empty()) members.push_back(cur);
      if (members.size() > kMaxGroupsPerBus) {
        fail("bus '" + bus.spec.name + "' needs " + std::to_string(members.size()) +
             " groups: at most " + std::to_string(kMaxGroupsPerBus) +
             " (8 joints each); split its joints over more buses");
      }
    }
    for (std::size_t g = 0; g < members.size(); ++g) {
      if (members[g].empty()) {
        fail("bus '" + bus.spec.name + "' group " + std::to_string(g) +
             " has no joints: explicit groups must be numbered 0, 1, 2, ... without gaps");
      }
      if (members[g].size() > kMaxJointsPerGroup) {
        fail("bus '" + bus.spec.name + "' group " + std::to_string(g) + " has " +
             std::to_string(members[g].size()) + " joints: at most " +
             std::to_string(kMaxJointsPerGroup) + " fit one 64-byte CAN FD frame");
      }
      GroupLayout gl;
      gl.index = static_cast<std::uint8_t>(g);
      gl.joints = members[g];
      if (bus.spec.kind == BusKind::kClassic) {
        const std::uint8_t node = L.joints[members[g][0]].node_id;
        gl.fd = false;
        gl.command_id = kNodeCommandBase + node;
        gl.reply_id = kNodeReplyBase + node;
        gl.payload_bytes = kSlotBytes;
      } else {
        gl.fd = true;
        gl.command_id = kGroupCommandBase + static_cast<std::uint32_t>(g);
        gl.reply_id = kGroupReplyBase + static_cast<std::uint32_t>(g);
        gl.payload_bytes = fd_payload_length(kSlotBytes * members[g].size());
      }
      bus.group_of_command_id[gl.command_id] = static_cast<std::int16_t>(g);
      bus.group_of_reply_id[gl.reply_id] = static_cast<std::int16_t>(g);
      for (std::size_t s = 0; s < gl.joints.size(); ++s) {
        JointPlacement& p = L.placement[gl.joints[s]];
        p.bus = static_cast<std::uint16_t>(bi);
        p.group = static_cast<std::uint16_t>(g);
        p.slot = static_cast<std::uint8_t>(s);
      }
      bus.groups.push_back(std::move(gl));
    }
  }
  return L;
}

}  // namespace mtrf::hw
