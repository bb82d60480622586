#include "mtrf/sim_bridge/mocap_emulator.hpp"

#include <stdexcept>

#include "mtrf/msg/mocap.hpp"

namespace mtrf::sim {

MocapEmulator::MocapEmulator(MocapConfig config, uint32_t seed)
    : config_(config), rng_(seed), noise_(0.0, config.noise_m > 0 ? config.noise_m : 1.0) {
  if (!(config.noise_m >= 0) || !(config.latency_s >= 0) ||
      !(config.dropout_probability >= 0 && config.dropout_probability <= 1)) {
    throw std::invalid_argument(
        "MocapEmulator: noise_m and latency_s must be >= 0, dropout_probability in [0, 1]");
  }
}

void MocapEmulator::capture(const BodyPose& truth, double now_s, int64_t utime) {
  mocap_t m = msg::make_mocap(config_.body_id);
  m.utime = utime;
  m.seq = seq_++;
  const bool lost = config_.dropout_probability > 0 && unit_(rng_) < config_.dropout_probability;
  m.valid = lost ? 0 : 1;
  for (int i = 0; i < 3; ++i) {
    m.pos[i] =
        truth.pos_m[static_cast<std::size_t>(i)] + (config_.noise_m > 0 ? noise_(rng_) : 0.0);
  }
  for (int i = 0; i < 4; ++i) m.quat[i] = truth.quat_wxyz[static_cast<std::size_t>(i)];
  pending_.emplace_back(now_s + config_.latency_s, m);
}

std::optional<mocap_t> MocapEmulator::due(double now_s) {
  if (pending_.empty() || pending_.front().first > now_s + 1e-12) return std::nullopt;
  mocap_t m = pending_.front().second;
  pending_.pop_front();
  return m;
}

}  // namespace mtrf::sim
