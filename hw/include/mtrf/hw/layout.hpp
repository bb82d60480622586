#pragma once
// Which joints sit on which bus, which joints share a frame, and the frame ids of every group.
//
// hw knows nothing of the robot YAML (docs/design.md §2): the caller maps its description onto BusSpec and
// JointNode and calls make_layout() once at start-up. make_layout() validates and throws
// std::invalid_argument with a message naming the bus or joint and the bad value; the resulting
// Layout is immutable and is what the RT codec reads.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mtrf/hw/protocol.hpp"

namespace mtrf::hw {

enum class BusKind : std::uint8_t {
  kCanFd,    // CAN FD with bit-rate switch: several joints per frame
  kClassic,  // classic CAN 2.0: one joint per 8-byte frame
};

// "can_fd" / "classic" (the robot YAML's `protocol` values); std::nullopt for anything else.
std::optional<BusKind> parse_bus_kind(std::string_view protocol) noexcept;
const char* to_string(BusKind kind) noexcept;

struct BusSpec {
  std::string name;       // e.g. "arm"; unique
  std::string interface;  // e.g. "can0" (SocketCAN) or a ShmBus segment name
  BusKind kind = BusKind::kCanFd;
  std::uint32_t arbitration_bitrate_bps = 1'000'000;
  std::uint32_t data_bitrate_bps = 5'000'000;  // ignored for kClassic
};

struct JointNode {
  std::string name;          // e.g. "ff_j2"
  std::string bus;           // BusSpec::name
  std::uint8_t node_id = 0;  // 1..127, unique on its bus
  protocol::ScaleClass scale = protocol::ScaleClass::kFinger;
  // CAN FD only: the group (0..15) this joint's slot lives in; -1 = automatic (joints of the bus
  // in declaration order, kMaxJointsPerGroup per group).
  int group = -1;
};

// One command frame and one reply frame per cycle.
struct GroupLayout {
  std::uint8_t index = 0;             // group number on its bus (classic: index of the joint)
  std::uint32_t command_id = 0;       // 11-bit id of the command frame
  std::uint32_t reply_id = 0;         // 11-bit id of the reply frame
  bool fd = true;                     // CAN FD frame with BRS, else classic 8-byte frame
  std::uint8_t payload_bytes = 0;     // command and reply payload length (valid DLC length)
  std::vector<std::uint16_t> joints;  // global joint indices in slot order
};

struct BusLayout {
  BusSpec spec;
  std::vector<GroupLayout> groups;
  std::vector<std::uint16_t> joints;  // global joint indices on this bus
  // 11-bit id -> group index on this bus, -1 if the id is not ours. Filled by make_layout().
  std::array<std::int16_t, 2048> group_of_command_id{};
  std::array<std::int16_t, 2048> group_of_reply_id{};
};

struct JointPlacement {
  std::uint16_t bus = 0;    // index into Layout::buses
  std::uint16_t group = 0;  // index into BusLayout::groups
  std::uint8_t slot = 0;    // slot in the group's frame
};

struct Layout {
  std::vector<BusLayout> buses;
  std::vector<JointNode> joints;           // global joint order = declaration order
  std::vector<JointPlacement> placement;   // per joint
  std::vector<protocol::WireScale> scale;  // per joint

  std::size_t joint_count() const noexcept { return joints.size(); }
  // Index of the bus with this name, or -1.
  int find_bus(const std::string& name) const noexcept;
  // Index of the joint with this name, or -1.
  int find_joint(const std::string& name) const noexcept;
};

// Builds and validates a layout. Throws std::invalid_argument naming the offending bus or joint.
Layout make_layout(std::vector<BusSpec> buses, std::vector<JointNode> joints);

}  // namespace mtrf::hw
