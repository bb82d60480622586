#pragma once
// Motion-capture emulation (docs/design.md §8): the object's true pose turned into what a tracker
// delivers, at the mocap rate: Gaussian position noise, a fixed latency (a sample taken at t is
// published at t + latency), and dropouts (the tracker loses the body: valid = false).
// Deterministic for a given seed.

#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include <mtrf/mocap_t.hpp>

#include "mtrf/sim_bridge/simulation.hpp"

namespace mtrf::sim {

struct MocapConfig {
  double noise_m = 0.0;              // std of the noise on each position axis [m]
  double latency_s = 0.0;            // capture-to-publish delay [s]
  double dropout_probability = 0.0;  // per sample: the body is not tracked
  int32_t body_id = 0;
};

class MocapEmulator {
 public:
  MocapEmulator(MocapConfig config, uint32_t seed);

  // Captures the true pose at sim time now_s (call at the mocap rate).
  void capture(const BodyPose& truth, double now_s, int64_t utime);
  // The next sample due for publication at now_s, if any (oldest first).
  std::optional<mocap_t> due(double now_s);

 private:
  MocapConfig config_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::deque<std::pair<double, mocap_t>> pending_;
  int64_t seq_ = 0;
};

}  // namespace mtrf::sim
