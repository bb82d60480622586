#pragma once
// The last kRecordCycles control cycles as the RT thread saw them, for reading a FAULT after the
// fact: which joints' replies arrived, how many frames went out and came in, how late the cycle
// woke. The RT thread appends every cycle (no allocation); when the controller enters FAULT it
// hands a copy, oldest first, to the comms thread (ControllerChannels::fault_record), which
// writes it to the controller's log (format_fault_record).

#include <array>
#include <cstdint>
#include <string>

#include "mtrf/robot_description/description.hpp"

namespace mtrf::rt {

inline constexpr int kRecordCycles = 200;

struct CycleRecord {
  int64_t cycle = 0;
  uint64_t replied_mask = 0;  // bit j: joint j's reply was read this cycle (joints 0..63)
  uint32_t tx_frames = 0;     // frames sent this cycle, every bus
  uint32_t rx_frames = 0;     // frames received this cycle, every bus
  int32_t late_us = 0;        // the cycle's lateness behind its deadline (0 in lockstep)
  int8_t mode = 0;            // safety::Mode after the cycle
};

struct FaultRecord {
  int64_t fault_cycle = 0;  // the cycle that entered FAULT
  uint64_t fault_bits = 0;  // latched causes then
  int count = 0;            // valid entries (fewer than kRecordCycles early in a run)
  std::array<CycleRecord, kRecordCycles> cycles{};  // oldest first
};

// The ring the RT thread writes.
class CycleRecorder {
 public:
  void add_rt(const CycleRecord& r) noexcept {
    ring_[static_cast<std::size_t>(next_)] = r;
    next_ = (next_ + 1) % kRecordCycles;
    if (count_ < kRecordCycles) ++count_;
  }
  void copy_rt(FaultRecord& out) const noexcept {
    out.count = count_;
    const int first = count_ < kRecordCycles ? 0 : next_;
    for (int k = 0; k < count_; ++k)
      out.cycles[static_cast<std::size_t>(k)] =
          ring_[static_cast<std::size_t>((first + k) % kRecordCycles)];
  }

 private:
  std::array<CycleRecord, kRecordCycles> ring_{};
  int next_ = 0, count_ = 0;
};

// The record as log text: one summary line, then one line per cycle that was not a normal one
// (a joint without a reply, frames not the usual count, a late wake-up), each naming the joints
// without a reply.
std::string format_fault_record(const FaultRecord& r, const robot::Description& d);

}  // namespace mtrf::rt
