#include "mtrf/sac/policy_mailbox.hpp"

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace mtrf::sac {
namespace {

constexpr int kObs = 4, kAct = 2;
const std::vector<int> kHidden{8};

void fill(Mlp& net, float value) {
  net.params().setConstant(value);
}

// Value of a snapshot whose parameters were all set to one constant, or NaN if they disagree
// (a torn copy).
float uniform_value(const PolicySnapshot& s) {
  const float v = s.weights().front()(0, 0);
  for (const auto& w : s.weights()) {
    if ((w.array() != v).any()) return std::nanf("");
  }
  for (const auto& b : s.biases()) {
    if ((b.array() != v).any()) return std::nanf("");
  }
  return v;
}

TEST(PolicyMailbox, AcquireReturnsTheNewestPublishedWeights) {
  Mlp actor(kObs, kHidden, 2 * kAct);
  fill(actor, 0.0f);
  PolicyMailbox box(actor, {}, 1);
  EXPECT_EQ(uniform_value(box.acquire_rt()), 0.0f);
  fill(actor, 1.0f);
  box.publish(actor);
  fill(actor, 2.0f);
  box.publish(actor);
  EXPECT_EQ(uniform_value(box.acquire_rt()), 2.0f);
  EXPECT_EQ(uniform_value(box.acquire_rt()), 2.0f);  // nothing new: same buffer
  fill(actor, 3.0f);
  box.publish(actor);
  EXPECT_EQ(uniform_value(box.acquire_rt()), 3.0f);
  EXPECT_EQ(box.published(), 3);
}

TEST(PolicyMailbox, SamplingStreamContinuesAcrossSwitches) {
  Mlp actor(kObs, kHidden, 2 * kAct);
  fill(actor, 0.0f);
  PolicyMailbox box(actor, {}, 9);
  PolicySnapshot reference(actor, {}, 9);
  const std::vector<float> obs(kObs, 0.0f);
  std::vector<float> a(kAct), b(kAct);
  for (int i = 0; i < 10; ++i) {
    box.publish(actor);  // same weights, new buffer each time
    box.acquire_rt().act_rt(obs, a, ActMode::kSample);
    reference.act_rt(obs, b, ActMode::kSample);
    EXPECT_EQ(a, b) << "step " << i;
  }
}

TEST(PolicyMailbox, ConcurrentActingNeverSeesTornOrOlderWeights) {
  // Fault: the learner publishes as fast as it can while the acting thread acquires as fast as it
  // can. Expected: every acquired snapshot is one complete published set, never an older one
  // than the previous acquire.
  Mlp actor(kObs, kHidden, 2 * kAct);
  fill(actor, 0.0f);
  PolicyMailbox box(actor, {}, 1);
  std::atomic<bool> done{false};
  std::thread learner([&] {
    Mlp local(kObs, kHidden, 2 * kAct);
    for (int k = 1; k <= 20000; ++k) {
      fill(local, static_cast<float>(k));
      box.publish(local);
    }
    done = true;
  });
  float last = 0.0f;
  long torn = 0, backwards = 0, acquires = 0;
  while (!done.load() || acquires < 10) {
    const float v = uniform_value(box.acquire_rt());
    torn += std::isnan(v) ? 1 : 0;
    backwards += v < last ? 1 : 0;
    last = std::isnan(v) ? last : v;
    ++acquires;
  }
  learner.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_EQ(uniform_value(box.acquire_rt()), 20000.0f);
}

}  // namespace
}  // namespace mtrf::sac
