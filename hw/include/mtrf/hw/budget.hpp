#pragma once
// Bus-load budget: per bus, the frames sent per control cycle, their worst-case length on the wire
// (with bit stuffing; CAN FD arbitration and data phases at their own rates) and the resulting
// load at the control rate. Start-up code, not real-time. docs/bus_budget.md derives the formulas.

#include <cstdint>
#include <string>
#include <vector>

#include "mtrf/hw/layout.hpp"

namespace mtrf::hw {

// Worst-case bit counts of one frame, split by the rate they are sent at.
struct FrameBits {
  std::uint32_t nominal_bits = 0;  // at the arbitration (nominal) bit rate
  std::uint32_t data_bits = 0;     // at the data bit rate (CAN FD with BRS; 0 otherwise)
};

// Worst-case length, including stuff bits, CRC delimiter, ACK, EOF and the 3-bit intermission.
// Classic CAN: ISO 11898-1 2.0A/B frame, stuff bits floor((g - 1) / 4) over the g stuffable bits.
// CAN FD (ISO 11898-1:2015): dynamic stuff bits up to the end of the data field, stuff count,
// CRC-17 (<= 16 bytes) or CRC-21 with their fixed stuff bits; with brs the bits from BRS's sample
// point to the CRC delimiter's run at the data rate. Precondition: payload_bytes is a valid length.
FrameBits worst_case_frame_bits(bool fd, bool brs, bool extended_id, std::uint8_t payload_bytes);

// Wire time of a frame in microseconds.
double frame_time_us(const FrameBits& bits, std::uint32_t arbitration_bps, std::uint32_t data_bps);

struct FrameCost {
  std::string what;      // e.g. "command g0" / "reply g0"
  std::uint32_t id = 0;  // 11-bit id
  std::uint8_t payload_bytes = 0;
  FrameBits bits;
  double time_us = 0.0;
};

struct BusBudget {
  std::string bus;
  std::string interface;
  BusKind kind = BusKind::kCanFd;
  std::uint32_t arbitration_bitrate_bps = 0;
  std::uint32_t data_bitrate_bps = 0;
  std::size_t joints = 0;
  std::uint32_t frames_per_cycle = 0;
  std::uint64_t nominal_bits_per_cycle = 0;
  std::uint64_t data_bits_per_cycle = 0;
  double wire_time_us_per_cycle = 0.0;
  double load = 0.0;  // fraction of the cycle the bus is busy, worst case
  bool ok = true;     // load <= max_load
  std::vector<FrameCost> frames;
};

struct BudgetReport {
  std::uint32_t control_hz = 0;
  double max_load = 0.70;
  std::vector<BusBudget> buses;
  bool ok = true;
  // Empty when ok; otherwise one line per refused bus naming it, its load and what to change.
  std::string refusal;
};

inline constexpr double kDefaultMaxBusLoad = 0.70;  // docs/design.md §7

// One command and one reply frame per group per cycle. Precondition: control_hz > 0 and
// 0 < max_load <= 1 (std::invalid_argument otherwise).
BudgetReport budget(const Layout& layout, std::uint32_t control_hz,
                    double max_load = kDefaultMaxBusLoad);

// Printable table, one row per bus, plus a verdict line (and the refusal lines if any).
std::string format_budget_table(const BudgetReport& report);

}  // namespace mtrf::hw
