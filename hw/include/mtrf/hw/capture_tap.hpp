#pragma once
// Hands frames from the RT thread to a capture file without I/O in the RT thread: record_rt()
// copies a frame into a preallocated lock-free ring per bus (dropping and counting when full);
// a non-RT thread calls drain() to write everything recorded so far, oldest first across buses,
// to a CaptureWriter. One producer thread and one draining thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mtrf/hw/capture.hpp"
#include "mtrf/hw/frame.hpp"

namespace mtrf::hw {

namespace detail {
class FrameRing;
struct RingControl;
struct RingSlot;
}  // namespace detail

class CaptureTap {
 public:
  // interfaces[i] is the name written for bus i (e.g. "can0"); capacity per bus, power of two.
  // Throws std::invalid_argument on a bad capacity.
  CaptureTap(std::vector<std::string> interfaces, std::uint32_t capacity = 4096);
  ~CaptureTap();
  CaptureTap(const CaptureTap&) = delete;
  CaptureTap& operator=(const CaptureTap&) = delete;

  // RT: records one frame of bus `bus`; false (and counted) if that bus's ring is full or `bus`
  // is out of range. Frames without a timestamp are stamped now (CLOCK_REALTIME).
  bool record_rt(std::size_t bus, const Frame& f) noexcept;
  // Non-RT: writes all recorded frames, merged by timestamp. Returns the number written.
  std::size_t drain(CaptureWriter& writer);
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Ring;
  std::vector<std::string> interfaces_;
  std::vector<std::unique_ptr<Ring>> rings_;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace mtrf::hw
