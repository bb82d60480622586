#include "mtrf/hw/capture_tap.hpp"

#include <algorithm>
#include <stdexcept>

#include "frame_ring.hpp"

namespace mtrf::hw {

struct CaptureTap::Ring {
  detail::RingControl control;
  std::vector<detail::RingSlot> slots;
  detail::FrameRing ring;
};

CaptureTap::CaptureTap(std::vector<std::string> interfaces, std::uint32_t capacity)
    : interfaces_(std::move(interfaces)) {
  if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
    throw std::invalid_argument("CaptureTap capacity " + std::to_string(capacity) +
                                " must be a power of two >= 2");
  }
  for (std::size_t i = 0; i < interfaces_.size(); ++i) {
    auto r = std::make_unique<Ring>();
    detail::init_ring_control(r->control);
    r->slots.resize(capacity);
    r->ring = detail::FrameRing(&r->control, r->slots.data(), capacity);
    rings_.push_back(std::move(r));
  }
}

CaptureTap::~CaptureTap() = default;

bool CaptureTap::record_rt(std::size_t bus, const Frame& f) noexcept {
  if (bus >= rings_.size()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  bool ok;
  if (f.timestamp_ns == 0) {
    Frame stamped = f;
    stamped.timestamp_ns = realtime_now_ns();
    ok = rings_[bus]->ring.push(stamped);
  } else {
    ok = rings_[bus]->ring.push(f);
  }
  if (!ok) dropped_.fetch_add(1, std::memory_order_relaxed);
  return ok;
}

std::size_t CaptureTap::drain(CaptureWriter& writer) {
  std::vector<std::pair<Frame, std::size_t>> batch;
  for (std::size_t b = 0; b < rings_.size(); ++b) {
    Frame f;
    while (rings_[b]->ring.pop(f)) batch.emplace_back(f, b);
  }
  std::stable_sort(batch.begin(), batch.end(), [](const auto& x, const auto& y) {
    return x.first.timestamp_ns < y.first.timestamp_ns;
  });
  for (const auto& [f, b] : batch) writer.write(f, interfaces_[b]);
  return batch.size();
}

}  // namespace mtrf::hw
