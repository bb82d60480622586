#pragma once
// Small control problems with known answers for the SAC learning tests. Actions are in [-1, 1].
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "mtrf/sac/rng.hpp"

namespace mtrf::sac::testing {

// One-step continuous bandit: reward -||a - a*||^2, every step terminal. Optimum a = a*.
struct Bandit {
  static constexpr int kObs = 1, kAct = 2;
  static constexpr std::array<float, kAct> kBest{0.5f, -0.3f};
  std::array<float, kObs> obs{0.0f};
  float reward(const float* a) const {
    float r = 0.0f;
    for (int j = 0; j < kAct; ++j) r -= (a[j] - kBest[j]) * (a[j] - kBest[j]);
    return r;
  }
};

// 1-D point mass: x' = clip(x + 0.1 a, -1, 1), goal g drawn per episode in [-0.8, 0.8],
// observation (x, g), reward -|x - g|, 30-step episodes (time limit, not terminal).
struct PointMass {
  static constexpr int kObs = 2, kAct = 1, kHorizon = 30;
  float x = 0.0f, goal = 0.0f;
  int t = 0;
  std::array<float, kObs> reset(Rng& rng) {
    x = rng.uniform(-1.0f, 1.0f);
    goal = rng.uniform(-0.8f, 0.8f);
    t = 0;
    return {x, goal};
  }
  // Returns the reward; `done` is set at the time limit.
  float step(const float* a, std::array<float, kObs>& next, bool& time_limit) {
    x = std::clamp(x + 0.1f * a[0], -1.0f, 1.0f);
    ++t;
    next = {x, goal};
    time_limit = t >= kHorizon;
    return -std::abs(x - goal);
  }
};

// Pendulum swing-up, the classic OpenAI Gym Pendulum-v1 dynamics (g 10, m 1, l 1, dt 0.05, torque
// 2 a with |a| <= 1, speed clipped to 8 rad/s): reward -(theta^2 + 0.1 thetadot^2 + 0.001 u^2) with
// theta = 0 upright, observation (cos theta, sin theta, thetadot), 200-step episodes starting at a
// uniform angle. A random policy scores about -1200 per episode; a swing-up about -150.
struct Pendulum {
  static constexpr int kObs = 3, kAct = 1, kHorizon = 200;
  float theta = 0.0f, theta_dot = 0.0f;
  int t = 0;
  std::array<float, kObs> observe() const { return {std::cos(theta), std::sin(theta), theta_dot}; }
  std::array<float, kObs> reset(Rng& rng) {
    theta = rng.uniform(-std::numbers::pi_v<float>, std::numbers::pi_v<float>);
    theta_dot = rng.uniform(-1.0f, 1.0f);
    t = 0;
    return observe();
  }
  float step(const float* a, std::array<float, kObs>& next, bool& time_limit) {
    constexpr float kG = 10.0f, kM = 1.0f, kL = 1.0f, kDt = 0.05f;
    const float u = 2.0f * std::clamp(a[0], -1.0f, 1.0f);
    const float wrapped = std::remainder(theta, 2.0f * std::numbers::pi_v<float>);
    const float cost = wrapped * wrapped + 0.1f * theta_dot * theta_dot + 0.001f * u * u;
    theta_dot += (3.0f * kG / (2.0f * kL) * std::sin(theta) + 3.0f / (kM * kL * kL) * u) * kDt;
    theta_dot = std::clamp(theta_dot, -8.0f, 8.0f);
    theta += theta_dot * kDt;
    ++t;
    next = observe();
    time_limit = t >= kHorizon;
    return -cost;
  }
};

}  // namespace mtrf::sac::testing
