// Fixed-point conversion and frame assembly for the joint protocol (docs/can_protocol.md §4-§6).
#include "mtrf/hw/codec.hpp"

#include <cmath>

namespace mtrf::hw {
namespace {

using protocol::WireScale;

constexpr std::uint64_t mask(unsigned bits) {
  return (std::uint64_t{1} << bits) - 1;
}

// Signed field: [-max, max] -> [-(2^(n-1)-1), 2^(n-1)-1], two's complement in n bits.
std::uint64_t encode_signed(double x, double max, unsigned bits, unsigned& saturated) {
  const double top = static_cast<double>((std::int64_t{1} << (bits - 1)) - 1);
  double code = std::nearbyint(x / max * top);
  if (code > top) {
    code = top;
    ++saturated;
  } else if (code < -top) {
    code = -top;
    ++saturated;
  }
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(code)) & mask(bits);
}

double decode_signed(std::uint64_t raw, double max, unsigned bits, unsigned& reserved) {
  const std::int64_t top = (std::int64_t{1} << (bits - 1)) - 1;
  std::int64_t v = static_cast<std::int64_t>(raw & mask(bits));
  if (v > top) v -= std::int64_t{1} << bits;  // sign extend
  if (v < -top) {                             // the reserved code -2^(n-1)
    ++reserved;
    v = -top;
  }
  return static_cast<double>(v) * max / static_cast<double>(top);
}

std::uint64_t encode_unsigned(double x, double max, unsigned bits, unsigned& saturated) {
  const double top = static_cast<double>(mask(bits));
  double code = std::nearbyint(x / max * top);
  if (code > top) {
    code = top;
    ++saturated;
  } else if (code < 0.0) {
    code = 0.0;
    ++saturated;
  }
  return static_cast<std::uint64_t>(code);
}

double decode_unsigned(std::uint64_t raw, double max, unsigned bits) {
  return static_cast<double>(raw & mask(bits)) * max / static_cast<double>(mask(bits));
}

std::uint64_t load_le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void store_le64(std::uint64_t v, std::uint8_t* p) {
  for (int i = 0; i < 8; ++i) {
    p[i] = static_cast<std::uint8_t>(v & 0xff);
    v >>= 8;
  }
}

bool finite(const JointCommand& c) {
  return std::isfinite(c.position_rad) && std::isfinite(c.velocity_rad_s) &&
         std::isfinite(c.kp_Nm_per_rad) && std::isfinite(c.kd_Nm_s_per_rad) &&
         std::isfinite(c.torque_ff_Nm);
}

bool finite(const JointReply& r) {
  return std::isfinite(r.position_rad) && std::isfinite(r.velocity_rad_s) &&
         std::isfinite(r.torque_Nm) && std::isfinite(r.temperature_C);
}

void start_frame(const GroupLayout& g, std::uint32_t id, Frame& out) {
  std::memset(&out.can, 0, sizeof(out.can));
  out.can.can_id = id;
  out.can.len = g.payload_bytes;
  out.can.flags = g.fd ? static_cast<std::uint8_t>(CANFD_FDF | CANFD_BRS) : 0;
  out.timestamp_ns = 0;
}

// Common frame checks; returns the group index or a failed result.
DecodeResult locate(const BusLayout& bus, const Frame& f, bool command) {
  DecodeResult r;
  if (f.is_error() || (f.can.can_id & CAN_RTR_FLAG) != 0 || f.is_extended()) {
    r.status = DecodeStatus::kWrongFormat;
    return r;
  }
  const std::int16_t g = command ? bus.group_of_command_id[f.id()] : bus.group_of_reply_id[f.id()];
  if (g < 0) {
    r.status = DecodeStatus::kUnknownId;
    return r;
  }
  r.group = g;
  const GroupLayout& grp = bus.groups[static_cast<std::size_t>(g)];
  if (grp.fd != f.is_fd()) {
    r.status = DecodeStatus::kWrongFormat;
    return r;
  }
  if (f.can.len != grp.payload_bytes) {
    r.status = DecodeStatus::kWrongLength;
    r.expected = grp.payload_bytes;
    r.actual = f.can.len;
    return r;
  }
  return r;
}

}  // namespace

const char* to_string(EncodeStatus s) noexcept {
  switch (s) {
    case EncodeStatus::kOk: return "ok";
    case EncodeStatus::kSaturated: return "saturated: a field was clamped to its wire range";
    case EncodeStatus::kNonFinite: return "non-finite input (NaN/Inf): no frame written";
    case EncodeStatus::kBadGroup: return "bus/group index outside the layout";
  }
  return "unknown";
}

const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kUnknownId: return "unknown id for this bus";
    case DecodeStatus::kWrongLength: return "payload length differs from the layout";
    case DecodeStatus::kCounterJump: return "rolling counter repeated, went back or jumped too far";
    case DecodeStatus::kWrongFormat: return "wrong frame format (FD/classic, RTR, error, 29-bit)";
    case DecodeStatus::kOutOfRange: return "reserved out-of-range code (saturated)";
    case DecodeStatus::kMalformed: return "malformed management frame";
  }
  return "unknown";
}

std::uint64_t pack_command_rt(const JointCommand& c, const WireScale& s,
                              unsigned& saturated) noexcept {
  using namespace protocol;
  std::uint64_t v = 0;
  v |= encode_signed(c.position_rad, s.position_max_rad, kCmdPosBits, saturated) << kCmdPosShift;
  v |= encode_signed(c.velocity_rad_s, s.velocity_max_rad_s, kCmdVelBits, saturated)
       << kCmdVelShift;
  v |= encode_unsigned(c.kp_Nm_per_rad, s.kp_max_Nm_per_rad, kCmdKpBits, saturated) << kCmdKpShift;
  v |= encode_unsigned(c.kd_Nm_s_per_rad, s.kd_max_Nm_s_per_rad, kCmdKdBits, saturated)
       << kCmdKdShift;
  v |= encode_signed(c.torque_ff_Nm, s.torque_max_Nm, kCmdTauBits, saturated) << kCmdTauShift;
  return v;
}

JointCommand unpack_command_rt(std::uint64_t b, const WireScale& s,
                               unsigned& out_of_range) noexcept {
  using namespace protocol;
  JointCommand c;
  c.position_rad = decode_signed(b >> kCmdPosShift, s.position_max_rad, kCmdPosBits, out_of_range);
  c.velocity_rad_s =
      decode_signed(b >> kCmdVelShift, s.velocity_max_rad_s, kCmdVelBits, out_of_range);
  c.kp_Nm_per_rad = decode_unsigned(b >> kCmdKpShift, s.kp_max_Nm_per_rad, kCmdKpBits);
  c.kd_Nm_s_per_rad = decode_unsigned(b >> kCmdKdShift, s.kd_max_Nm_s_per_rad, kCmdKdBits);
  c.torque_ff_Nm = decode_signed(b >> kCmdTauShift, s.torque_max_Nm, kCmdTauBits, out_of_range);
  return c;
}

std::uint64_t pack_reply_rt(const JointReply& r, const WireScale& s, unsigned& saturated) noexcept {
  using namespace protocol;
  std::uint64_t v = 0;
  v |= encode_signed(r.position_rad, s.position_max_rad, kRepPosBits, saturated) << kRepPosShift;
  v |= encode_signed(r.velocity_rad_s, s.velocity_max_rad_s, kRepVelBits, saturated)
       << kRepVelShift;
  v |= encode_signed(r.torque_Nm, s.torque_max_Nm, kRepTauBits, saturated) << kRepTauShift;
  // Temperature: code = degC + 40, LSB 1 degC, [-40, 215] degC.
  v |= encode_unsigned(r.temperature_C - kTemperatureOffset_C, 255.0, kRepTempBits, saturated)
       << kRepTempShift;
  v |= std::uint64_t{r.faults} << kRepFaultShift;
  v |= std::uint64_t{r.counter} << kRepCountShift;
  return v;
}

JointReply unpack_reply_rt(std::uint64_t b, const WireScale& s) noexcept {
  using namespace protocol;
  unsigned reserved = 0;  // a reserved code in a reply reads as the range end
  JointReply r;
  r.position_rad = decode_signed(b >> kRepPosShift, s.position_max_rad, kRepPosBits, reserved);
  r.velocity_rad_s = decode_signed(b >> kRepVelShift, s.velocity_max_rad_s, kRepVelBits, reserved);
  r.torque_Nm = decode_signed(b >> kRepTauShift, s.torque_max_Nm, kRepTauBits, reserved);
  r.temperature_C = decode_unsigned(b >> kRepTempShift, 255.0, kRepTempBits) + kTemperatureOffset_C;
  r.faults = static_cast<std::uint8_t>((b >> kRepFaultShift) & 0xff);
  r.counter = static_cast<std::uint8_t>((b >> kRepCountShift) & 0xff);
  if (reserved != 0) r.faults |= fault::kMeasurementSaturated;
  return r;
}

EncodeStatus encode_command_rt(const Layout& layout, std::size_t bus, std::size_t group,
                               std::span<const JointCommand> commands, Frame& out) noexcept {
  if (bus >= layout.buses.size() || group >= layout.buses[bus].groups.size() ||
      commands.size() < layout.joint_count()) {
    return EncodeStatus::kBadGroup;
  }
  const GroupLayout& g = layout.buses[bus].groups[group];
  for (std::uint16_t j : g.joints) {
    if (!finite(commands[j])) return EncodeStatus::kNonFinite;
  }
  start_frame(g, g.command_id, out);
  unsigned saturated = 0;
  std::size_t slot = 0;
  for (std::uint16_t j : g.joints) {
    store_le64(pack_command_rt(commands[j], layout.scale[j], saturated),
               out.can.data + slot * protocol::kSlotBytes);
    ++slot;
  }
  return saturated != 0 ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

ReplyDecoder::ReplyDecoder(const Layout& layout, std::size_t bus)
    : layout_(&layout), bus_(bus), last_counter_(layout.joint_count(), -1) {}

void ReplyDecoder::reset_counters_rt() noexcept {
  for (auto& c : last_counter_) c = -1;
}

DecodeResult ReplyDecoder::decode_rt(const Frame& f, std::span<JointReply> replies) noexcept {
  const BusLayout& bus = layout_->buses[bus_];
  DecodeResult r = locate(bus, f, /*command=*/false);
  if (!r.ok()) return r;
  if (replies.size() < layout_->joint_count()) {
    r.status = DecodeStatus::kWrongLength;
    return r;
  }
  const GroupLayout& g = bus.groups[static_cast<std::size_t>(r.group)];
  // Counter check first, for every slot, so a rejected frame writes nothing.
  bool jumped = false;
  std::size_t slot = 0;
  for (std::uint16_t j : g.joints) {
    const std::uint64_t bits = load_le64(f.can.data + slot * protocol::kSlotBytes);
    const auto counter = static_cast<std::uint8_t>(bits >> protocol::kRepCountShift);
    const std::int16_t last = last_counter_[j];
    const auto step = static_cast<std::uint8_t>(counter - last);  // mod 256
    if (last >= 0 && (step == 0 || step > protocol::kMaxCounterStep) && !jumped) {
      jumped = true;
      r.expected = static_cast<std::uint8_t>(last + 1);
      r.actual = counter;
    }
    last_counter_[j] = counter;  // resynchronize
    ++slot;
  }
  if (jumped) {
    r.status = DecodeStatus::kCounterJump;
    return r;
  }
  slot = 0;
  for (std::uint16_t j : g.joints) {
    replies[j] =
        unpack_reply_rt(load_le64(f.can.data + slot * protocol::kSlotBytes), layout_->scale[j]);
    ++slot;
  }
  return r;
}

DecodeResult decode_command_rt(const Layout& layout, std::size_t bus_index, const Frame& f,
                               std::span<JointCommand> commands) noexcept {
  DecodeResult r;
  if (bus_index >= layout.buses.size() || commands.size() < layout.joint_count()) {
    r.status = DecodeStatus::kUnknownId;
    return r;
  }
  const BusLayout& bus = layout.buses[bus_index];
  r = locate(bus, f, /*command=*/true);
  if (!r.ok()) return r;
  const GroupLayout& g = bus.groups[static_cast<std::size_t>(r.group)];
  unsigned out_of_range = 0;
  std::size_t slot = 0;
  for (std::uint16_t j : g.joints) {
    commands[j] = unpack_command_rt(load_le64(f.can.data + slot * protocol::kSlotBytes),
                                    layout.scale[j], out_of_range);
    ++slot;
  }
  if (out_of_range != 0) r.status = DecodeStatus::kOutOfRange;
  return r;
}

EncodeStatus encode_reply_rt(const Layout& layout, std::size_t bus, std::size_t group,
                             std::span<const JointReply> replies, Frame& out) noexcept {
  if (bus >= layout.buses.size() || group >= layout.buses[bus].groups.size() ||
      replies.size() < layout.joint_count()) {
    return EncodeStatus::kBadGroup;
  }
  const GroupLayout& g = layout.buses[bus].groups[group];
  for (std::uint16_t j : g.joints) {
    if (!finite(replies[j])) return EncodeStatus::kNonFinite;
  }
  start_frame(g, g.reply_id, out);
  unsigned saturated = 0;
  std::size_t slot = 0;
  for (std::uint16_t j : g.joints) {
    JointReply rep = replies[j];
    unsigned joint_saturated = 0;
    std::uint64_t bits = pack_reply_rt(rep, layout.scale[j], joint_saturated);
    if (joint_saturated != 0) {
      bits |= std::uint64_t{protocol::fault::kMeasurementSaturated} << protocol::kRepFaultShift;
    }
    saturated += joint_saturated;
    store_le64(bits, out.can.data + slot * protocol::kSlotBytes);
    ++slot;
  }
  return saturated != 0 ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

// Management payload: [verb, ~verb, 0, 0, 0, 0, 0, 0]; ack: [verb, status, faults, 0...].
void encode_management_rt(std::uint8_t node, protocol::Verb verb, Frame& out) noexcept {
  std::memset(&out.can, 0, sizeof(out.can));
  out.can.can_id = protocol::kManagementBase + node;
  out.can.len = protocol::kManagementBytes;
  out.can.data[0] = static_cast<std::uint8_t>(verb);
  out.can.data[1] = static_cast<std::uint8_t>(~static_cast<std::uint8_t>(verb));
  out.timestamp_ns = 0;
}

namespace {
bool valid_verb(std::uint8_t v) {
  return v >= 0x01 && v <= 0x04;
}
}  // namespace

DecodeResult decode_management_rt(const Frame& f, std::uint8_t& node,
                                  protocol::Verb& verb) noexcept {
  DecodeResult r;
  if (f.is_error() || f.is_extended() || (f.can.can_id & CAN_RTR_FLAG) != 0) {
    r.status = DecodeStatus::kWrongFormat;
    return r;
  }
  if (f.id() > protocol::kManagementBase + protocol::kMaxNodeId) {
    r.status = DecodeStatus::kUnknownId;
    return r;
  }
  if (f.can.len != protocol::kManagementBytes) {
    r.status = DecodeStatus::kWrongLength;
    r.expected = protocol::kManagementBytes;
    r.actual = f.can.len;
    return r;
  }
  const std::uint8_t v = f.can.data[0];
  if (!valid_verb(v) || f.can.data[1] != static_cast<std::uint8_t>(~v)) {
    r.status = DecodeStatus::kMalformed;
    return r;
  }
  node = static_cast<std::uint8_t>(f.id() - protocol::kManagementBase);
  verb = static_cast<protocol::Verb>(v);
  return r;
}

void encode_management_ack_rt(std::uint8_t node, protocol::Verb verb, protocol::AckStatus status,
                              std::uint8_t faults, Frame& out) noexcept {
  std::memset(&out.can, 0, sizeof(out.can));
  out.can.can_id = protocol::kManagementAckBase + node;
  out.can.len = protocol::kManagementBytes;
  out.can.data[0] = static_cast<std::uint8_t>(verb);
  out.can.data[1] = static_cast<std::uint8_t>(status);
  out.can.data[2] = faults;
  out.timestamp_ns = 0;
}

DecodeResult decode_management_ack_rt(const Frame& f, std::uint8_t& node, protocol::Verb& verb,
                                      protocol::AckStatus& status, std::uint8_t& faults) noexcept {
  DecodeResult r;
  if (f.is_error() || f.is_extended() || (f.can.can_id & CAN_RTR_FLAG) != 0) {
    r.status = DecodeStatus::kWrongFormat;
    return r;
  }
  if (f.id() <= protocol::kManagementAckBase ||
      f.id() > protocol::kManagementAckBase + protocol::kMaxNodeId) {
    r.status = DecodeStatus::kUnknownId;
    return r;
  }
  if (f.can.len != protocol::kManagementBytes) {
    r.status = DecodeStatus::kWrongLength;
    r.expected = protocol::kManagementBytes;
    r.actual = f.can.len;
    return r;
  }
  if (!valid_verb(f.can.data[0]) || f.can.data[1] > 0x03) {
    r.status = DecodeStatus::kMalformed;
    return r;
  }
  node = static_cast<std::uint8_t>(f.id() - protocol::kManagementAckBase);
  verb = static_cast<protocol::Verb>(f.can.data[0]);
  status = static_cast<protocol::AckStatus>(f.can.data[1]);
  faults = f.can.data[2];
  return r;
}

}  // namespace mtrf::hw
