#include "mtrf/sac/sac_agent.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "grad_check.hpp"
#include "mtrf/sac/threads.hpp"

namespace mtrf::sac {
namespace {

constexpr int kObs = 4, kAct = 2, kBatch = 8;

SacConfig small_config(std::uint64_t seed = 1) {
  SacConfig c = SacConfig::released_mtrf(kObs, kAct);
  c.hidden = {16, 16};
  c.batch_size = kBatch;
  c.seed = seed;
  return c;
}

Matrix random_matrix(int rows, int cols, Rng& rng) {
  Matrix m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m(k) = rng.normal();
  return m;
}

TransitionBatch random_batch(Rng& rng, int n = kBatch) {
  TransitionBatch b;
  b.obs = random_matrix(kObs, n, rng);
  b.action = random_matrix(kAct, n, rng).array().tanh().matrix();
  b.reward = random_matrix(1, n, rng);
  b.next_obs = random_matrix(kObs, n, rng);
  b.done = RowVector::Zero(n);
  b.done(n - 1) = 1.0f;  // one terminal sample exercises the (1 - done) mask
  return b;
}

struct AgentFixture : ::testing::Test {
  void SetUp() override { set_num_threads(1); }
  SacAgent agent{small_config()};
  Rng rng{99};
  TransitionBatch batch = random_batch(rng);
  Matrix noise = random_matrix(kAct, kBatch, rng);
};

TEST_F(AgentFixture, TargetCriticsStartAsCopiesOfTheCritics) {
  EXPECT_EQ(agent.q1_target().params(), agent.q1().params());
  EXPECT_EQ(agent.q2_target().params(), agent.q2().params());
  EXPECT_NE(agent.q1().params(), agent.q2().params());
  EXPECT_FLOAT_EQ(agent.alpha(), 1.0f);
}

TEST_F(AgentFixture, CriticLossGradientMatchesFiniteDifferences) {
  // Perturb the target critics so the Bellman target is not the critics' own output.
  for (Eigen::Index k = 0; k < agent.q1_target().params().size(); ++k) {
    agent.q1_target().params()(k) += 0.05f * rng.normal();
  }
  agent.critic_loss(batch, noise);
  for (Mlp* q : {&agent.q1(), &agent.q2()}) {
    const Vector analytic = q->grads();
    const auto r = testing::check_gradient(q->params(), analytic, [&] {
      return static_cast<double>(agent.critic_loss(batch, noise));
    });
    EXPECT_LT(r.kink_fraction, 0.05);
    EXPECT_LT(r.relative_error, 2e-3);
    EXPECT_LT(r.outlier_fraction, 0.01);
  }
}

TEST_F(AgentFixture, CriticLossIsHalfTheMeanSquaredBellmanErrorOfEachCritic) {
  const float loss = agent.critic_loss(batch, noise);
  // Recompute by hand: y from the target critics at (s', a'), a' from the actor and `noise`.
  SquashedGaussian head;
  Matrix a_next;
  RowVector logp_next;
  head.forward(agent.actor().forward(batch.next_obs), noise, a_next, logp_next);
  Matrix x_next(kObs + kAct, kBatch);
  x_next << batch.next_obs, a_next;
  const RowVector q_next =
      agent.q1_target().forward(x_next).cwiseMin(agent.q2_target().forward(x_next));
  const RowVector y = batch.reward.array() +
                      0.99f * (1.0f - batch.done.array()) * (q_next.array() - logp_next.array());
  Matrix x(kObs + kAct, kBatch);
  x << batch.obs, batch.action;
  const RowVector q1 = agent.q1().forward(x);
  const RowVector q2 = agent.q2().forward(x);
  const float expected = 0.5f * ((q1 - y).squaredNorm() + (q2 - y).squaredNorm()) / kBatch;
  EXPECT_NEAR(loss, expected, 1e-5f * std::max(1.0f, expected));
}

TEST_F(AgentFixture, ActorLossGradientMatchesFiniteDifferences) {
  agent.log_alpha()(0) = std::log(0.3f);
  agent.actor_loss(batch.obs, noise);
  const Vector analytic = agent.actor().grads();
  const auto r = testing::check_gradient(agent.actor().params(), analytic, [&] {
    return static_cast<double>(agent.actor_loss(batch.obs, noise));
  });
  EXPECT_LT(r.kink_fraction, 0.05);
  EXPECT_LT(r.relative_error, 2e-3);
  EXPECT_LT(r.outlier_fraction, 0.01);
}

TEST_F(AgentFixture, ActorLossLeavesCriticGradientsAlone) {
  agent.critic_loss(batch, noise);
  const Vector q1_grads = agent.q1().grads();
  agent.actor_loss(batch.obs, noise);
  EXPECT_EQ(agent.q1().grads(), q1_grads);
}

TEST_F(AgentFixture, AlphaLossGradientMatchesFiniteDifferences) {
  agent.actor_loss(batch.obs, noise);
  const RowVector log_prob = agent.last_log_prob();
  float analytic = 0.0f;
  agent.alpha_loss(log_prob, &analytic);
  Vector grad(1);
  grad << analytic;
  const auto r = testing::check_gradient(agent.log_alpha(), grad, [&] {
    return static_cast<double>(agent.alpha_loss(log_prob, nullptr));
  });
  EXPECT_LT(r.relative_error, 1e-4);
  // J_a = -log_alpha (mean log_pi + target_entropy) with target entropy -|A| = -2.
  EXPECT_NEAR(analytic, -(log_prob.mean() - 2.0f), 1e-5f);
}

TEST_F(AgentFixture, UpdateMovesTargetsByTauTowardTheCritics) {
  const Vector target_before = agent.q1_target().params();
  agent.update(batch);
  const Vector expected = 0.995f * target_before + 0.005f * agent.q1().params();
  EXPECT_LT((agent.q1_target().params() - expected).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(agent.updates(), 1);
}

TEST_F(AgentFixture, TemperatureRisesWhenEntropyIsBelowTarget) {
  // A target entropy far above what the policy has must push alpha up.
  SacConfig c = small_config();
  c.target_entropy = 10.0f;
  SacAgent a(c);
  for (int i = 0; i < 20; ++i) a.update(batch);
  EXPECT_GT(a.alpha(), 1.0f);
  c.target_entropy = -50.0f;
  SacAgent b(c);
  for (int i = 0; i < 20; ++i) b.update(batch);
  EXPECT_LT(b.alpha(), 1.0f);
}

TEST_F(AgentFixture, RepeatedUpdatesFitTheCriticsToAFixedBatch) {
  SacConfig c = small_config();
  c.gamma = 0.0f;  // y = r: a plain regression problem
  SacAgent a(c);
  const float first = a.update(batch).critic_loss;
  float last = first;
  for (int i = 0; i < 1500; ++i) last = a.update(batch).critic_loss;
  EXPECT_LT(last, 0.02f * first);
}

TEST_F(AgentFixture, SameSeedGivesBitIdenticalUpdates) {
  SacAgent a(small_config(5)), b(small_config(5)), c(small_config(6));
  for (int i = 0; i < 5; ++i) {
    const auto sa = a.update(batch);
    const auto sb = b.update(batch);
    EXPECT_EQ(sa.critic_loss, sb.critic_loss);
    EXPECT_EQ(sa.actor_loss, sb.actor_loss);
    c.update(batch);
  }
  EXPECT_EQ(a.actor().params(), b.actor().params());
  EXPECT_EQ(a.q2_target().params(), b.q2_target().params());
  EXPECT_NE(a.actor().params(), c.actor().params());
}

TEST_F(AgentFixture, UpdateStatsAreFinite) {
  const auto s = agent.update(batch);
  for (float v : {s.critic_loss, s.actor_loss, s.alpha_loss, s.alpha, s.mean_log_prob, s.mean_q}) {
    EXPECT_TRUE(std::isfinite(v));
  }
}

TEST_F(AgentFixture, InvalidConfigIsRefused) {
  SacConfig c = small_config();
  c.batch_size = 0;
  EXPECT_THROW(SacAgent{c}, std::invalid_argument);
}

}  // namespace
}  // namespace mtrf::sac
