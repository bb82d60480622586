#pragma once
// Fault injection on the sim's end of a virtual bus (docs/design.md §8): what a marginal cable, a
// noisy transceiver or a bus-off does to the frames between controller and motors. Wraps any
// hw::Bus; the firmware uses it as its bus. Frames are dropped or corrupted with a probability
// in both directions, commands can be delayed (up to kMaxDelayed frames in flight), and bus-off
// drops everything. Deterministic for a given seed. All *_rt calls allocate nothing.

#include <array>
#include <cstdint>
#include <random>

#include "mtrf/hw/bus.hpp"

namespace mtrf::sim {

struct BusFaults {
  double drop_probability = 0.0;     // per frame, each direction
  double corrupt_probability = 0.0;  // per frame: one payload bit flipped
  double delay_s = 0.0;              // commands reach the motors this late
  bool bus_off = false;              // nothing passes
};

class FaultyBus final : public hw::Bus {
 public:
  static constexpr std::size_t kMaxDelayed = 256;

  FaultyBus(hw::Bus& inner, uint32_t seed) : inner_(&inner), rng_(seed) {}

  void set_faults(const BusFaults& f) { faults_ = f; }
  const BusFaults& faults() const { return faults_; }
  // Sim time, for delays (set once per control period before the firmware reads).
  void set_time(double now_s) { now_s_ = now_s; }
  uint64_t dropped() const { return dropped_; }
  uint64_t corrupted() const { return corrupted_; }

  hw::TxResult send_rt(const hw::Frame& f) noexcept override;
  hw::RxResult receive_rt(hw::Frame& out) noexcept override;
  void flush_rt() noexcept override { inner_->flush_rt(); }
  hw::WaitResult wait_rt(std::chrono::nanoseconds timeout) noexcept override {
    return inner_->wait_rt(timeout);
  }
  hw::BusStats stats_rt() const noexcept override { return inner_->stats_rt(); }
  const char* name() const noexcept override { return inner_->name(); }

 private:
  bool lose_rt();  // draws drop; counts
  void maybe_corrupt_rt(hw::Frame& f);

  hw::Bus* inner_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  BusFaults faults_;
  double now_s_ = 0.0;
  struct Delayed {
    hw::Frame frame;
    double release_s;
  };
  std::array<Delayed, kMaxDelayed> delayed_{};
  std::size_t head_ = 0, size_ = 0;
  uint64_t dropped_ = 0, corrupted_ = 0;
};

}  // namespace mtrf::sim
