// Learning tests: SacLearner (sac_learner.hpp) solving small problems with known answers within
// a bounded number of environment steps and gradient updates. Label `learning`.
// Training starts with the initial_random_steps-th stored transition, so N environment steps
// give N - initial_random_steps + 1 updates at UTD ratio 1.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "mtrf/sac/sac_learner.hpp"
#include "mtrf/sac/threads.hpp"
#include "toy_envs.hpp"

namespace mtrf::sac {
namespace {

// Under AddressSanitizer / ThreadSanitizer the point-mass and pendulum runs take 1.5 and 4 minutes
// (measured): they are skipped there; the unit tests run the same code paths instrumented.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

struct LearningFixture : ::testing::Test {
  void SetUp() override { set_num_threads(1); }
};

TEST_F(LearningFixture, ContinuousBanditFindsTheBestActionWithin1500Updates) {
  using Env = testing::Bandit;
  SacConfig c = SacConfig::released_mtrf(Env::kObs, Env::kAct);
  c.hidden = {32, 32};
  c.batch_size = 64;
  c.initial_random_steps = 200;
  c.actor_lr = c.critic_lr = c.alpha_lr = 1e-3f;
  c.seed = 1;
  SacLearner learner(c, ReplayBuffer::in_memory(Env::kObs, Env::kAct, 10000));
  Env env;
  std::array<float, Env::kAct> a{};
  for (int step = 0; step < 1699; ++step) {
    learner.act(env.obs, a);
    learner.observe(env.obs, a, env.reward(a.data()), env.obs, true);
  }
  EXPECT_LE(learner.agent().updates(), 1500);
  learner.act_deterministic(env.obs, a);
  for (int j = 0; j < Env::kAct; ++j) {
    EXPECT_NEAR(a[static_cast<std::size_t>(j)], Env::kBest[static_cast<std::size_t>(j)], 0.1f)
        << "action dimension " << j;
  }
}

TEST_F(LearningFixture, PointMassReachesRandomGoalsWithin6000Updates) {
  if (kSanitized) GTEST_SKIP() << "too slow under a sanitizer";
  using Env = testing::PointMass;
  SacConfig c = SacConfig::released_mtrf(Env::kObs, Env::kAct);
  c.hidden = {64, 64};
  c.batch_size = 128;
  c.initial_random_steps = 1000;
  c.actor_lr = c.critic_lr = c.alpha_lr = 1e-3f;
  c.gamma = 0.95f;
  c.seed = 2;
  SacLearner learner(c, ReplayBuffer::in_memory(Env::kObs, Env::kAct, 100000));
  Env env;
  Rng env_rng(3);
  std::array<float, Env::kAct> a{};
  auto o = env.reset(env_rng);
  for (int step = 0; step < 6999; ++step) {
    learner.act(o, a);
    std::array<float, Env::kObs> next{};
    bool time_limit = false;
    const float r = env.step(a.data(), next, time_limit);
    learner.observe(o, a, r, next, false);  // a time limit is not a terminal state
    o = time_limit ? env.reset(env_rng) : next;
  }
  EXPECT_LE(learner.agent().updates(), 6000);
  // Evaluation: deterministic policy, 50 fresh episodes; the final distance must be < 0.05.
  int reached = 0;
  Rng eval_rng(1000);
  for (int episode = 0; episode < 50; ++episode) {
    o = env.reset(eval_rng);
    bool time_limit = false;
    while (!time_limit) {
      learner.act_deterministic(o, a);
      std::array<float, Env::kObs> next{};
      env.step(a.data(), next, time_limit);
      o = next;
    }
    reached += std::abs(env.x - env.goal) < 0.05f ? 1 : 0;
  }
  EXPECT_GE(reached, 45) << "of 50 episodes ended within 0.05 of the goal";
}

TEST_F(LearningFixture, PendulumSwingsUpToAnAverageReturnAboveMinus200Within20000Updates) {
  if (kSanitized) GTEST_SKIP() << "too slow under a sanitizer";
  using Env = testing::Pendulum;
  SacConfig c = SacConfig::released_mtrf(Env::kObs, Env::kAct);
  c.hidden = {64, 64};
  c.batch_size = 128;
  c.initial_random_steps = 1000;
  c.actor_lr = c.critic_lr = c.alpha_lr = 1e-3f;
  c.seed = 4;
  constexpr int kTrainSteps = 20999;
  SacLearner learner(c, ReplayBuffer::in_memory(Env::kObs, Env::kAct, kTrainSteps));
  Env env;
  Rng env_rng(5);
  std::array<float, Env::kAct> a{};
  auto o = env.reset(env_rng);
  const auto t0 = std::chrono::steady_clock::now();
  for (int step = 0; step < kTrainSteps; ++step) {
    learner.act(o, a);
    std::array<float, Env::kObs> next{};
    bool time_limit = false;
    const float r = env.step(a.data(), next, time_limit);
    learner.observe(o, a, r, next, false);
    o = time_limit ? env.reset(env_rng) : next;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LE(learner.agent().updates(), 20000);
  double total = 0.0;
  constexpr int kEpisodes = 20;
  Rng eval_rng(2000);
  for (int episode = 0; episode < kEpisodes; ++episode) {
    o = env.reset(eval_rng);
    bool time_limit = false;
    while (!time_limit) {
      learner.act_deterministic(o, a);
      std::array<float, Env::kObs> next{};
      total += env.step(a.data(), next, time_limit);
      o = next;
    }
  }
  const double mean_return = total / kEpisodes;
  std::printf("pendulum: mean return %.1f over %d episodes after %lld updates (%.1f s)\n",
              mean_return, kEpisodes, static_cast<long long>(learner.agent().updates()), seconds);
  EXPECT_GT(mean_return, -200.0);  // random policy ~ -1200, swung up and balanced ~ -150
}

}  // namespace
}  // namespace mtrf::sac
