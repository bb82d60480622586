// Worst-case CAN / CAN FD frame lengths and bus load (docs/bus_budget.md).
#include "mtrf/hw/budget.hpp"

#include <cstdio>
#include <stdexcept>

namespace mtrf::hw {

FrameBits worst_case_frame_bits(bool fd, bool brs, bool extended_id, std::uint8_t payload_bytes) {
  const std::uint32_t data = 8u * payload_bytes;
  // ACK slot + ACK delimiter + EOF (7) + intermission (3): never stuffed, nominal rate.
  constexpr std::uint32_t kTail = 1 + 1 + 7 + 3;
  FrameBits b;
  if (!fd) {
    // SOF, id (11 | 11+SRR+IDE+18), RTR, IDE/r1, r0, DLC(4), data, CRC(15): stuffable.
    const std::uint32_t header =
        extended_id ? 1 + 11 + 1 + 1 + 18 + 1 + 1 + 1 + 4 : 1 + 11 + 1 + 1 + 1 + 4;
    const std::uint32_t stuffable = header + data + 15;
    const std::uint32_t stuff = (stuffable - 1) / 4;
    b.nominal_bits = stuffable + stuff + 1 /*CRC delimiter*/ + kTail;
    return b;
  }
  // CAN FD. Arbitration phase: SOF, id, RRS, IDE, FDF, res, BRS (std: 17 bits; ext: 36 bits).
  const std::uint32_t arbitration =
      extended_id ? 1 + 11 + 1 + 1 + 18 + 1 + 1 + 1 + 1 : 1 + 11 + 1 + 1 + 1 + 1 + 1;
  const std::uint32_t control_data = 1 /*ESI*/ + 4 /*DLC*/ + data;
  const std::uint32_t dynamic = arbitration + control_data;
  const std::uint32_t stuff_total = (dynamic - 1) / 4;
  const std::uint32_t stuff_arbitration = (arbitration - 1) / 4;
  const std::uint32_t stuff_data = stuff_total - stuff_arbitration;
  const std::uint32_t crc = payload_bytes <= 16 ? 17 : 21;
  // Stuff count (3 bits gray + parity) and CRC carry a fixed stuff bit before the first bit and
  // after every 4th bit: 6 for CRC-17, 7 for CRC-21.
  const std::uint32_t crc_field = 4 + crc;
  const std::uint32_t fixed_stuff = 1 + (crc_field - 1) / 4;
  const std::uint32_t after_brs = control_data + stuff_data + crc_field + fixed_stuff +
                                  1 /*CRC delimiter, switch back at its sample point*/;
  if (brs) {
    b.nominal_bits = arbitration + stuff_arbitration + kTail;
    b.data_bits = after_brs;
  } else {
    b.nominal_bits = arbitration + stuff_arbitration + kTail + after_brs;
  }
  return b;
}

double frame_time_us(const FrameBits& bits, std::uint32_t arbitration_bps, std::uint32_t data_bps) {
  double t = 1e6 * bits.nominal_bits / static_cast<double>(arbitration_bps);
  if (bits.data_bits != 0) t += 1e6 * bits.data_bits / static_cast<double>(data_bps);
  return t;
}

namespace {

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * x);
  return buf;
}

std::string advice(const BusBudget& b, std::uint32_t control_hz, double max_load) {
  std::string s;
  if (b.kind == BusKind::kClassic) {
    s = "switch it to protocol can_fd (1 Mbit/s arbitration, 5 Mbit/s data) so several joints "
        "share a frame, or move joints to other buses (classic CAN carries about " +
        std::to_string(
            static_cast<int>(max_load * 1e6 / control_hz / (2.0 * b.frames[0].time_us))) +
        " joints per bus at " + std::to_string(control_hz) + " Hz)";
  } else {
    s = "move joints to another bus, raise data_bitrate_bps (now " +
        std::to_string(b.data_bitrate_bps) + ")";
  }
  return s + ", or lower control_hz (now " + std::to_string(control_hz) + ")";
}

}  // namespace

BudgetReport budget(const Layout& layout, std::uint32_t control_hz, double max_load) {
  if (control_hz == 0) throw std::invalid_argument("control_hz is 0: must be > 0");
  if (!(max_load > 0.0 && max_load <= 1.0)) {
    throw std::invalid_argument("max bus load is " + std::to_string(max_load) +
                                ": must be in (0, 1]");
  }
  BudgetReport r;
  r.control_hz = control_hz;
  r.max_load = max_load;
  const double period_us = 1e6 / control_hz;
  for (const BusLayout& bus : layout.buses) {
    BusBudget bb;
    bb.bus = bus.spec.name;
    bb.interface = bus.spec.interface;
    bb.kind = bus.spec.kind;
    bb.arbitration_bitrate_bps = bus.spec.arbitration_bitrate_bps;
    bb.data_bitrate_bps = bus.spec.kind == BusKind::kCanFd ? bus.spec.data_bitrate_bps : 0;
    bb.joints = bus.joints.size();
    for (const GroupLayout& g : bus.groups) {
      for (int dir = 0; dir < 2; ++dir) {
        FrameCost fc;
        fc.what = std::string(dir == 0 ? "command" : "reply") + " g" + std::to_string(g.index);
        fc.id = dir == 0 ? g.command_id : g.reply_id;
        fc.payload_bytes = g.payload_bytes;
        fc.bits = worst_case_frame_bits(g.fd, g.fd, false, g.payload_bytes);
        fc.time_us = frame_time_us(fc.bits, bus.spec.arbitration_bitrate_bps,
                                   g.fd ? bus.spec.data_bitrate_bps : 1);
        bb.nominal_bits_per_cycle += fc.bits.nominal_bits;
        bb.data_bits_per_cycle += fc.bits.data_bits;
        bb.wire_time_us_per_cycle += fc.time_us;
        ++bb.frames_per_cycle;
        bb.frames.push_back(std::move(fc));
      }
    }
    bb.load = bb.wire_time_us_per_cycle / period_us;
    bb.ok = bb.load <= max_load;
    if (!bb.ok) {
      r.ok = false;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%u frames/cycle need %.0f us of every %.0f us cycle",
                    bb.frames_per_cycle, bb.wire_time_us_per_cycle, period_us);
      r.refusal += "bus '" + bb.bus + "' (" + bb.interface + ") load " + percent(bb.load) + " at " +
                   std::to_string(control_hz) + " Hz exceeds the " + percent(max_load) +
                   " limit (" + buf + "): " + advice(bb, control_hz, max_load) + "\n";
    }
    r.buses.push_back(std::move(bb));
  }
  return r;
}

std::string format_budget_table(const BudgetReport& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line,
                "bus budget at %u Hz (limit %.0f %%, worst case with stuff bits)\n", r.control_hz,
                100.0 * r.max_load);
  out += line;
  std::snprintf(line, sizeof line, "%-12s %-8s %-7s %9s %9s %6s %7s %9s %9s %10s %7s  %s\n", "bus",
                "iface", "proto", "arb_bps", "data_bps", "joints", "frames", "nom_bits",
                "data_bits", "wire_us", "load", "verdict");
  out += line;
  for (const BusBudget& b : r.buses) {
    std::snprintf(line, sizeof line,
                  "%-12s %-8s %-7s %9u %9u %6zu %7u %9llu %9llu %10.1f %6.1f%%  %s\n",
                  b.bus.c_str(), b.interface.c_str(), to_string(b.kind), b.arbitration_bitrate_bps,
                  b.data_bitrate_bps, b.joints, b.frames_per_cycle,
                  static_cast<unsigned long long>(b.nominal_bits_per_cycle),
                  static_cast<unsigned long long>(b.data_bits_per_cycle), b.wire_time_us_per_cycle,
                  100.0 * b.load, b.ok ? "ok" : "REFUSED");
    out += line;
  }
  out += r.ok ? "verdict: ok, every bus within the limit\n" : "verdict: REFUSED\n" + r.refusal;
  return out;
}

}  // namespace mtrf::hw
