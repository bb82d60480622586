#pragma once
// Encode/decode of the joint protocol (docs/can_protocol.md): the one place where SI values become
// fixed-point and back. Everything here except the ReplyDecoder constructor is real-time safe
// (suffix _rt): no allocation, no exceptions, no locks, no I/O; errors are returned as values.

#include <cstdint>
#include <span>
#include <vector>

#include "mtrf/hw/frame.hpp"
#include "mtrf/hw/layout.hpp"
#include "mtrf/hw/protocol.hpp"

namespace mtrf::hw {

// Command to one joint (MIT-style impedance): tau = kp (q* - q) + kd (qd* - qd) + tau_ff.
struct JointCommand {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double kp_Nm_per_rad = 0.0;
  double kd_Nm_s_per_rad = 0.0;
  double torque_ff_Nm = 0.0;
};

// Reply of one joint.
struct JointReply {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  double temperature_C = 0.0;
  std::uint8_t faults = 0;   // protocol::fault bits
  std::uint8_t counter = 0;  // rolling counter, +1 per reply of this joint
};

enum class EncodeStatus : std::int8_t {
  kOk = 0,
  kSaturated = 1,   // frame written; at least one field was clamped to its range
  kNonFinite = -1,  // a NaN/Inf input: no frame written
  kBadGroup = -2,   // group/bus index outside the layout: no frame written
};

enum class DecodeStatus : std::int8_t {
  kOk = 0,
  kUnknownId = -1,    // id is not a reply/command id of this bus's layout
  kWrongLength = -2,  // payload length differs from the group's layout
  kCounterJump = -3,  // counter not 1..kMaxCounterStep past the last (repeat, stale); resynced
  kWrongFormat = -4,  // FD frame where classic expected or vice versa, or an RTR/error frame
  kOutOfRange = -5,   // a reserved code (-2^(n-1)) was found; value saturated (sim side)
  kMalformed = -6,    // management frame with a bad check byte or verb
};

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kOk;
  std::int16_t group = -1;    // group index on the bus, when known
  std::uint8_t expected = 0;  // expected length (kWrongLength) or counter (kCounterJump)
  std::uint8_t actual = 0;    // actual length or counter
  bool ok() const noexcept { return status == DecodeStatus::kOk; }
};

const char* to_string(EncodeStatus s) noexcept;
const char* to_string(DecodeStatus s) noexcept;

// ---- one slot (8 bytes as a little-endian uint64) ----------------------------------------------
// `saturated` is incremented once per field that was clamped.
std::uint64_t pack_command_rt(const JointCommand& c, const protocol::WireScale& s,
                              unsigned& saturated) noexcept;
// `out_of_range` is incremented once per reserved code found (the value is saturated).
JointCommand unpack_command_rt(std::uint64_t bits, const protocol::WireScale& s,
                               unsigned& out_of_range) noexcept;
std::uint64_t pack_reply_rt(const JointReply& r, const protocol::WireScale& s,
                            unsigned& saturated) noexcept;
JointReply unpack_reply_rt(std::uint64_t bits, const protocol::WireScale& s) noexcept;

// ---- controller side -------------------------------------------------------------------------
// Encodes the command frame of group `group` on bus `bus` from `commands` (indexed by global joint,
// size == layout.joint_count()). Timestamp left 0 (the bus stamps it).
EncodeStatus encode_command_rt(const Layout& layout, std::size_t bus, std::size_t group,
                               std::span<const JointCommand> commands, Frame& out) noexcept;

// Decodes reply frames of one bus and checks each joint's rolling counter. Before the first valid
// reply of a joint, any counter is accepted. On any error nothing is written to `replies`.
class ReplyDecoder {
 public:
  ReplyDecoder(const Layout& layout, std::size_t bus);  // precondition: bus < layout.buses.size()
  // `replies` indexed by global joint (size == layout.joint_count()); only the group's joints are
  // written. Counters that jump are reported and resynchronized to the received value.
  DecodeResult decode_rt(const Frame& f, std::span<JointReply> replies) noexcept;
  void reset_counters_rt() noexcept;

 private:
  const Layout* layout_;
  std::size_t bus_;
  std::vector<std::int16_t> last_counter_;  // per joint (global index), -1 = none yet
};

// ---- motor / simulator side ------------------------------------------------------------------
// Decodes a command frame of bus `bus` into `commands` (indexed by global joint). Reserved codes
// saturate and return kOutOfRange with the values written (firmware sets kCommandSaturated).
DecodeResult decode_command_rt(const Layout& layout, std::size_t bus, const Frame& f,
                               std::span<JointCommand> commands) noexcept;
// Encodes the reply frame of a group from `replies` (indexed by global joint; counters as given).
EncodeStatus encode_reply_rt(const Layout& layout, std::size_t bus, std::size_t group,
                             std::span<const JointReply> replies, Frame& out) noexcept;

// ---- management (classic 8-byte frames, also valid on FD buses) -----------------------------
// node = protocol::kBroadcastNode addresses every node on the bus.
void encode_management_rt(std::uint8_t node, protocol::Verb verb, Frame& out) noexcept;
DecodeResult decode_management_rt(const Frame& f, std::uint8_t& node,
                                  protocol::Verb& verb) noexcept;
void encode_management_ack_rt(std::uint8_t node, protocol::Verb verb, protocol::AckStatus status,
                              std::uint8_t faults, Frame& out) noexcept;
DecodeResult decode_management_ack_rt(const Frame& f, std::uint8_t& node, protocol::Verb& verb,
                                      protocol::AckStatus& status, std::uint8_t& faults) noexcept;

}  // namespace mtrf::hw
