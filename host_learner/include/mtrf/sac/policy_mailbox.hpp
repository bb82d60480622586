#pragma once
// Hands policy weights from the learner thread to the acting thread without either waiting: a
// triple buffer of PolicySnapshots (one being written, one being read, one holding the newest
// published weights). publish() and acquire_rt() never block and never allocate; the acting
// thread always sees a complete set of weights, the newest published before its acquire_rt().
//
// Exactly one publishing thread and one acquiring thread.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>

#include "mtrf/sac/policy_snapshot.hpp"

namespace mtrf::sac {

class PolicyMailbox {
 public:
  // All three buffers start with `actor`'s weights.
  PolicyMailbox(const Mlp& actor, LogStdLimits limits, std::uint64_t seed);

  // Learner thread: copies `actor` into the free buffer and makes it the newest.
  void publish(const Mlp& actor);

  // Acting thread: switches to the newest published weights if there are any, and returns the
  // snapshot to act with (valid until the next acquire_rt()). The sampling RNG stream continues
  // across switches. Real-time safe.
  PolicySnapshot& acquire_rt();

  std::int64_t published() const { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr unsigned kFresh = 4;  // flag on the middle index: not yet picked up
  std::array<std::unique_ptr<PolicySnapshot>, 3> buffers_;
  unsigned write_index_ = 0;         // publisher's own
  unsigned read_index_ = 1;          // acquirer's own
  std::atomic<unsigned> middle_{2};  // index | kFresh
  std::atomic<std::int64_t> published_{0};
};

}  // namespace mtrf::sac
