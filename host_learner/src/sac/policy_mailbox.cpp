#include "mtrf/sac/policy_mailbox.hpp"

namespace mtrf::sac {

PolicyMailbox::PolicyMailbox(const Mlp& actor, LogStdLimits limits, std::uint64_t seed) {
  for (auto& b : buffers_) b = std::make_unique<PolicySnapshot>(actor, limits, seed);
}

void PolicyMailbox::publish(const Mlp& actor) {
  buffers_[write_index_]->copy_from(actor);
  // acq_rel: the copy above happens-before the acquirer's exchange that picks this buffer up, and
  // the buffer we get back is no longer read by the acquirer.
  write_index_ = middle_.exchange(write_index_ | kFresh, std::memory_order_acq_rel) & 3u;
  published_.fetch_add(1, std::memory_order_relaxed);
}

PolicySnapshot& PolicyMailbox::acquire_rt() {
  if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
    // Read the RNG state before the old buffer goes back to the publisher.
    const RngState rng = buffers_[read_index_]->rng().state();
    read_index_ = middle_.exchange(read_index_, std::memory_order_acq_rel) & 3u;
    buffers_[read_index_]->rng().set_state(rng);
  }
  return *buffers_[read_index_];
}

}  // namespace mtrf::sac
