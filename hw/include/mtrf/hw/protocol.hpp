#pragma once
// The MTRF joint protocol on the wire: identifiers, field widths, scales, fault bits and
// management verbs. docs/can_protocol.md is the normative description; this header is its
// machine-readable twin and the only place in the code base where these numbers live.

#include <cstdint>

namespace mtrf::hw::protocol {

// ---- 11-bit identifiers (lower id wins arbitration) ------------------------------------------
// Management (enable/disable/zero/clear) to node n: kManagementBase + n; n = 0 broadcasts.
inline constexpr std::uint32_t kManagementBase = 0x000;
// CAN FD group command / reply for group g (0..kMaxGroupsPerBus-1) of a bus.
inline constexpr std::uint32_t kGroupCommandBase = 0x080;
inline constexpr std::uint32_t kGroupReplyBase = 0x180;
// Classic-CAN single-joint command / reply for node n.
inline constexpr std::uint32_t kNodeCommandBase = 0x100;
inline constexpr std::uint32_t kNodeReplyBase = 0x200;
// Management acknowledgement from node n.
inline constexpr std::uint32_t kManagementAckBase = 0x280;

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint8_t kBroadcastNode = 0;
inline constexpr std::uint8_t kMaxGroupsPerBus = 16;
inline constexpr std::uint8_t kMaxJointsPerGroup = 8;  // 8 x 8-byte slots = 64-byte FD payload

// Every joint slot (command or reply) is 8 bytes, a little-endian uint64.
inline constexpr std::uint8_t kSlotBytes = 8;
inline constexpr std::uint8_t kManagementBytes = 8;

// ---- command slot: bit offset / width --------------------------------------------------------
inline constexpr unsigned kCmdPosShift = 0, kCmdPosBits = 16;   // signed
inline constexpr unsigned kCmdVelShift = 16, kCmdVelBits = 12;  // signed
inline constexpr unsigned kCmdKpShift = 28, kCmdKpBits = 12;    // unsigned
inline constexpr unsigned kCmdKdShift = 40, kCmdKdBits = 12;    // unsigned
inline constexpr unsigned kCmdTauShift = 52, kCmdTauBits = 12;  // signed

// ---- reply slot ------------------------------------------------------------------------------
inline constexpr unsigned kRepPosShift = 0, kRepPosBits = 16;      // signed
inline constexpr unsigned kRepVelShift = 16, kRepVelBits = 12;     // signed
inline constexpr unsigned kRepTauShift = 28, kRepTauBits = 12;     // signed
inline constexpr unsigned kRepTempShift = 40, kRepTempBits = 8;    // unsigned, degC + 40
inline constexpr unsigned kRepFaultShift = 48, kRepFaultBits = 8;  // bit set, see Fault
inline constexpr unsigned kRepCountShift = 56, kRepCountBits = 8;  // rolling counter
inline constexpr double kTemperatureOffset_C = -40.0;              // code 0 = -40 degC, LSB 1 degC

// ---- fault bits in a reply slot --------------------------------------------------------------
namespace fault {
inline constexpr std::uint8_t kOverTemperature = 1u << 0;  // winding/driver > limit: output off
inline constexpr std::uint8_t kDriverFault = 1u << 1;      // over-current, gate driver, supply
inline constexpr std::uint8_t kEncoderFault = 1u << 2;     // encoder read failed / implausible
inline constexpr std::uint8_t kCommandTimeout = 1u << 3;  // no valid command for 25 ms: zero torque
inline constexpr std::uint8_t kCommandSaturated = 1u << 4;      // a command field was out of range
inline constexpr std::uint8_t kMeasurementSaturated = 1u << 5;  // a reply field hit its range end
inline constexpr std::uint8_t kUnderVoltage = 1u << 6;          // supply below limit
inline constexpr std::uint8_t kDisabled = 1u << 7;              // output stage off (not enabled)
// Faults that latch until CLEAR_FAULTS (or ENABLE): everything except the two saturation flags
// (per-frame) and kDisabled (a state).
inline constexpr std::uint8_t kLatchedMask =
    kOverTemperature | kDriverFault | kEncoderFault | kCommandTimeout | kUnderVoltage;
}  // namespace fault

// Motor-side watchdog: no valid command for this long -> zero torque + kCommandTimeout.
inline constexpr std::uint32_t kMotorCommandTimeout_us = 25000;
// A motor answers a command within this time (documented firmware requirement).
inline constexpr std::uint32_t kReplyLatency_us = 200;
// Rolling counter (docs/can_protocol.md §6.3): a reply whose counter is 1 to this many steps
// past the previous one is fresh (the replies in between were lost on the wire) and accepted; a
// repeat, a step back or a longer jump is a duplicated, stale or misrouted frame and refused.
inline constexpr std::uint8_t kMaxCounterStep = 8;

// ---- management ------------------------------------------------------------------------------
enum class Verb : std::uint8_t {
  kEnable = 0x01,       // output stage on; clears latched faults; holds zero torque until a command
  kDisable = 0x02,      // output stage off (zero torque); replies continue
  kSetZero = 0x03,      // current position becomes 0 rad; only while disabled
  kClearFaults = 0x04,  // clears latched fault bits (if the cause is gone)
};
enum class AckStatus : std::uint8_t {
  kOk = 0x00,
  kRejectedWhileEnabled = 0x01,  // kSetZero while enabled
  kFaultPersists = 0x02,         // kClearFaults/kEnable while the cause is still present
  kMalformed = 0x03,             // bad check byte / length
};

// ---- per-joint wire scales -------------------------------------------------------------------
// Fixed-point ranges. Signed fields map [-max, +max] to codes [-(2^(n-1)-1), 2^(n-1)-1] (zero is
// exact, the code -2^(n-1) is reserved and treated as out of range); unsigned fields map [0, max]
// to [0, 2^n-1]. Each node is configured with one class; both ends must agree.
enum class ScaleClass : std::uint8_t {
  kArm80Nm = 0,  // Sawyer j0, j1 (80 N·m, docs/design.md §10)
  kArm40Nm = 1,  // Sawyer j2, j3 (40 N·m)
  kArm9Nm = 2,   // Sawyer j4..j6 (9 N·m)
  kFinger = 3,   // D'Hand finger joints (small servos)
};

struct WireScale {
  double position_max_rad;
  double velocity_max_rad_s;
  double torque_max_Nm;
  double kp_max_Nm_per_rad;
  double kd_max_Nm_s_per_rad;
};

constexpr WireScale wire_scale(ScaleClass c) noexcept {
  switch (c) {
    case ScaleClass::kArm80Nm: return {12.5, 8.0, 100.0, 2000.0, 100.0};
    case ScaleClass::kArm40Nm: return {12.5, 8.0, 50.0, 1000.0, 50.0};
    case ScaleClass::kArm9Nm: return {12.5, 10.0, 12.0, 300.0, 10.0};
    case ScaleClass::kFinger: return {6.25, 20.0, 2.0, 20.0, 1.0};
  }
  return {6.25, 20.0, 2.0, 20.0, 1.0};
}

// The smallest class whose torque range covers max_effort_Nm and velocity range covers
// max_velocity_rad_s; kArm80Nm if none is smaller.
constexpr ScaleClass scale_class_for(double max_effort_Nm, double max_velocity_rad_s) noexcept {
  constexpr ScaleClass kOrder[] = {ScaleClass::kFinger, ScaleClass::kArm9Nm, ScaleClass::kArm40Nm,
                                   ScaleClass::kArm80Nm};
  for (ScaleClass c : kOrder) {
    const WireScale s = wire_scale(c);
    if (max_effort_Nm <= s.torque_max_Nm && max_velocity_rad_s <= s.velocity_max_rad_s) return c;
  }
  return ScaleClass::kArm80Nm;
}

// Half a step of a reply's torque field in class `c`: a torque clamped at its limit reads up to
// this much above it (the pincer's 1 N·m as 1.00049).
constexpr double reply_torque_half_step_Nm(ScaleClass c) noexcept {
  return 0.5 * wire_scale(c).torque_max_Nm / static_cast<double>((1 << (kRepTauBits - 1)) - 1);
}

const char* to_string(ScaleClass c) noexcept;

}  // namespace mtrf::hw::protocol
