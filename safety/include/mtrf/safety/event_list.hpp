#pragma once
// Fixed-capacity list of the events one control cycle produced. RT-safe: no allocation; events
// past the capacity are counted, not stored.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mtrf/safety/types.hpp"

namespace mtrf::safety {

class EventList {
 public:
  static constexpr std::size_t kCapacity = 64;

  void clear_rt() { size_ = 0; }
  void push_rt(const Event& e) {
    if (size_ < kCapacity) {
      events_[size_++] = e;
    } else {
      ++dropped_;
    }
  }
  std::size_t size() const { return size_; }
  const Event& operator[](std::size_t i) const { return events_[i]; }
  const Event* begin() const { return events_.data(); }
  const Event* end() const { return events_.data() + size_; }
  uint64_t dropped() const { return dropped_; }  // since construction

 private:
  std::array<Event, kCapacity> events_{};
  std::size_t size_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace mtrf::safety
