#pragma once
// Deterministic pseudo-random numbers for the SAC engine: xoshiro256** (Blackman & Vigna, 2018)
// seeded through splitmix64, with Box-Muller normals. Unlike the <random> distributions, the output
// sequence is fixed by this file alone (same seed -> same numbers on every standard library), and
// the whole state is four words plus one cached normal, so checkpoints can store it exactly.
#include <array>
#include <cstdint>

namespace mtrf::sac {

struct RngState {
  std::array<std::uint64_t, 4> s{};
  float cached_normal = 0.0f;
  bool has_cached_normal = false;
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  std::uint64_t next_u64();
  // Uniform in [0, 1) with 24 random bits (every float32 value in the range is reachable).
  float uniform();
  // Uniform in [lo, hi).
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias < n / 2^64).
  std::uint64_t below(std::uint64_t n);
  // Standard normal N(0, 1).
  float normal();

  const RngState& state() const { return state_; }
  void set_state(const RngState& state) { state_ = state; }

 private:
  RngState state_;
};

}  // namespace mtrf::sac
