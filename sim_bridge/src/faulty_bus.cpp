#include "mtrf/sim_bridge/faulty_bus.hpp"

namespace mtrf::sim {

bool FaultyBus::lose_rt() {
  if (faults_.bus_off || (faults_.drop_probability > 0 && unit_(rng_) < faults_.drop_probability)) {
    ++dropped_;
    return true;
  }
  return false;
}

void FaultyBus::maybe_corrupt_rt(hw::Frame& f) {
  if (faults_.corrupt_probability <= 0 || f.can.len == 0 ||
      unit_(rng_) >= faults_.corrupt_probability)
    return;
  const auto bit = std::uniform_int_distribution<unsigned>(0, 8U * f.can.len - 1)(rng_);
  f.can.data[bit / 8] ^= static_cast<uint8_t>(1U << (bit % 8));
  ++corrupted_;
}

hw::TxResult FaultyBus::send_rt(const hw::Frame& f) noexcept {
  if (lose_rt()) return hw::TxResult::kOk;  // lost on the wire: the sender cannot tell
  hw::Frame copy = f;
  maybe_corrupt_rt(copy);
  return inner_->send_rt(copy);
}

hw::RxResult FaultyBus::receive_rt(hw::Frame& out) noexcept {
  for (;;) {
    // Delayed frames whose time has come are delivered first, in order.
    if (size_ > 0 && delayed_[head_].release_s <= now_s_) {
      out = delayed_[head_].frame;
      head_ = (head_ + 1) % kMaxDelayed;
      --size_;
      return hw::RxResult::kFrame;
    }
    hw::Frame f;
    const hw::RxResult r = inner_->receive_rt(f);
    if (r != hw::RxResult::kFrame) return size_ > 0 ? hw::RxResult::kEmpty : r;
    if (lose_rt()) continue;
    maybe_corrupt_rt(f);
    if (faults_.delay_s > 0 || size_ > 0) {
      if (size_ == kMaxDelayed) {  // the wire holds no more: the oldest is lost
        head_ = (head_ + 1) % kMaxDelayed;
        --size_;
        ++dropped_;
      }
      delayed_[(head_ + size_) % kMaxDelayed] = {f, now_s_ + faults_.delay_s};
      ++size_;
      continue;
    }
    out = f;
    return hw::RxResult::kFrame;
  }
}

}  // namespace mtrf::sim
