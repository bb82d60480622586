#include "mtrf/sac/policy_snapshot.hpp"

#include <atomic>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/sac/sac_agent.hpp"
#include "mtrf/sac/threads.hpp"

// Allocation counter for the "act_rt() allocates nothing" test. Eigen allocates with std::malloc,
// not operator new, so this executable interposes glibc's malloc, calloc and realloc (operator new
// calls malloc too) and counts every call.
// The sanitizers own malloc themselves; there the counting tests are skipped.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MTRF_COUNT_ALLOCATIONS 0
#else
#define MTRF_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if MTRF_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);

void* malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(ptr, size);
}
}
#endif

namespace mtrf::sac {
namespace {

constexpr int kObs = 6, kAct = 3;

SacConfig small_config() {
  SacConfig c = SacConfig::released_mtrf(kObs, kAct);
  c.hidden = {32, 32};
  c.batch_size = 8;
  c.seed = 21;
  return c;
}

TransitionBatch random_batch(Rng& rng, int n) {
  TransitionBatch b;
  b.resize(kObs, kAct, n);
  for (auto* m : {&b.obs, &b.next_obs, &b.action}) {
    for (Eigen::Index k = 0; k < m->size(); ++k) (*m)(k) = rng.uniform(-1.0f, 1.0f);
  }
  for (int i = 0; i < n; ++i) b.reward(i) = rng.normal();
  b.done.setZero();
  return b;
}

struct SnapshotFixture : ::testing::Test {
  void SetUp() override { set_num_threads(1); }
  SacAgent agent{small_config()};
  PolicySnapshot snapshot{agent.actor(), agent.config().log_std, 1};
  std::vector<float> obs{0.1f, -0.2f, 0.3f, 0.9f, -1.0f, 0.05f};
  std::vector<float> action = std::vector<float>(kAct, 0.0f);
};

TEST_F(SnapshotFixture, MeanActionEqualsTheBatchedActorsTanhOfMean) {
  snapshot.act_rt(obs, action, ActMode::kMean);
  const Matrix x = Eigen::Map<const Matrix>(obs.data(), kObs, 1);
  Matrix expected;
  SquashedGaussian::mean_action(agent.actor().forward(x), expected);
  for (int j = 0; j < kAct; ++j)
    EXPECT_NEAR(action[static_cast<std::size_t>(j)], expected(j, 0), 1e-6f);
}

TEST_F(SnapshotFixture, SampledActionsAreInsideTheBoxAndReproducibleBySeed) {
  PolicySnapshot other(agent.actor(), agent.config().log_std, 1);
  std::vector<float> a2(kAct);
  for (int i = 0; i < 100; ++i) {
    snapshot.act_rt(obs, action, ActMode::kSample);
    other.act_rt(obs, a2, ActMode::kSample);
    for (int j = 0; j < kAct; ++j) {
      EXPECT_GT(action[static_cast<std::size_t>(j)], -1.0f);
      EXPECT_LT(action[static_cast<std::size_t>(j)], 1.0f);
    }
    EXPECT_EQ(action, a2);
  }
}

TEST_F(SnapshotFixture, IgnoresLearnerUpdatesUntilCopyFrom) {
  snapshot.act_rt(obs, action, ActMode::kMean);
  const auto before = action;
  Rng rng(4);
  for (int i = 0; i < 20; ++i) agent.update(random_batch(rng, 8));
  snapshot.act_rt(obs, action, ActMode::kMean);
  EXPECT_EQ(action, before);
  snapshot.copy_from(agent.actor());
  EXPECT_EQ(snapshot.version(), 1);
  snapshot.act_rt(obs, action, ActMode::kMean);
  EXPECT_NE(action, before);
}

TEST_F(SnapshotFixture, CounterSeesEigenAllocations) {
  if (!MTRF_COUNT_ALLOCATIONS) GTEST_SKIP() << "sanitizer build: malloc is not interposed";
  const long before = g_allocations.load();
  Matrix m = Matrix::Zero(64, 64);  // Eigen heap storage: std::malloc
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(m.sum(), 0.0f);
}

TEST_F(SnapshotFixture, ActRtAndCopyFromAllocateNothing) {
  if (!MTRF_COUNT_ALLOCATIONS) GTEST_SKIP() << "sanitizer build: malloc is not interposed";
  snapshot.act_rt(obs, action, ActMode::kSample);  // warm-up
  const long before = g_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    snapshot.act_rt(obs, action, ActMode::kSample);
    snapshot.act_rt(obs, action, ActMode::kMean);
  }
  snapshot.copy_from(agent.actor());
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST_F(SnapshotFixture, CopyFromRefusesAnotherShape) {
  std::vector<int> hidden{8};
  Mlp other(kObs, hidden, 2 * kAct);
  EXPECT_THROW(snapshot.copy_from(other), std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::sac
