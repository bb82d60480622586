#pragma once
// A copy of the policy's weights for acting, separate from the learner (SacAgent), so the acting
// path never waits for a gradient update and never sees half-updated weights.
//
// act_rt() is the real-time path (the project's `_rt` suffix: no allocation, lock, exception or
// I/O): a batch-1 forward through the copied network into preallocated buffers. Callers pass
// obs_dim and act_dim floats (checked by assertion in debug builds only). copy_from() refreshes
// the weights from the learner's actor, also without allocation once the shapes match; it is not
// synchronised with act_rt(): the owner of the snapshot calls both from one thread, or guards them.
#include <cstdint>
#include <span>
#include <vector>

#include "mtrf/sac/mlp.hpp"
#include "mtrf/sac/rng.hpp"
#include "mtrf/sac/squashed_gaussian.hpp"
#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

enum class ActMode {
  kSample,  // a = tanh(mu + std * eps), eps from the snapshot's own RNG (exploration)
  kMean,    // a = tanh(mu) (evaluation)
};

class PolicySnapshot {
 public:
  PolicySnapshot(const Mlp& actor, LogStdLimits limits, std::uint64_t seed);

  // Copies the weights of `actor` (same shape as at construction; std::invalid_argument if not).
  void copy_from(const Mlp& actor);

  // obs: obs_dim floats; action: act_dim floats in (-1, 1). Real-time safe.
  void act_rt(std::span<const float> obs, std::span<float> action, ActMode mode);

  int obs_dim() const { return static_cast<int>(weights_.front().cols()); }
  int act_dim() const { return static_cast<int>(weights_.back().rows() / 2); }
  std::int64_t version() const { return version_; }  // number of copy_from() calls
  Rng& rng() { return rng_; }
  const std::vector<Matrix>& weights() const { return weights_; }
  const std::vector<Vector>& biases() const { return biases_; }

 private:
  std::vector<Matrix> weights_;
  std::vector<Vector> biases_;
  std::vector<Vector> activations_;
  LogStdLimits limits_;
  Rng rng_;
  std::int64_t version_ = 0;
};

}  // namespace mtrf::sac
