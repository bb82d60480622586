// Specification of mtrf::rt::Limiter (rt_controller/include/mtrf/rt_controller/limiter.hpp).
//
// Property tests on seeded random cases. Each simulated trajectory feeds the output back as the
// next current state (the RT loop's usage) and checks at every cycle k:
//   |v_k| <= V, |a_k| <= A                                   (1e-9 relative),
//   |p_k+1 - p_k| / dt <= V, |v_k+1 - v_k| / dt <= A, |a_k+1 - a_k| / dt <= J
//                                                          (1e-9 relative + float slop),
// where the float slop is 8 * eps * (|x_k| + |x_k+1|) / dt: the rounding of a difference of two
// doubles divided by dt (for p ~ 3 rad, dt = 1 ms it is ~1e-11 rad/s, far below 1e-9 * V).
#include "mtrf/rt_controller/limiter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace {

using mtrf::rt::Dynamic;
using mtrf::rt::Limiter;
using mtrf::rt::LimiterResult;

constexpr double kDt = 1e-3;
constexpr double kRel = 1e-9;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Independent closed-form minimal time of a rest-to-rest jerk-limited motion over |d| (the
// seven-phase S-curve; e.g. Biagiotti and Melchiorri, "Trajectory Planning for Automatic Machines
// and Robots", Springer 2008, §3.4). The acceleration phase to a peak velocity vp lasts
// 2 sqrt(vp/J) if vp <= A^2/J (A not reached) else vp/A + A/J, and covers vp * t_acc / 2.
double MinimalRestToRestTime(double d, double V, double A, double J) {
  d = std::fabs(d);
  if (d == 0.0) return 0.0;
  const auto t_acc = [&](double vp) {
    return vp <= A * A / J ? 2.0 * std::sqrt(vp / J) : vp / A + A / J;
  };
  if (V * t_acc(V) <= d) return d / V + t_acc(V);  // cruises at V
  const double v_a = A * A / J;                    // peak velocity at which A is just reached
  if (v_a * t_acc(v_a) >= d) {
    // vp * 2 sqrt(vp/J) = d
    const double vp = std::pow(0.5 * d * std::sqrt(J), 2.0 / 3.0);
    return 2.0 * t_acc(vp);
  }
  // vp (vp/A + A/J) = d
  const double vp = 0.5 * A * (-A / J + std::sqrt(A * A / (J * J) + 4.0 * d / A));
  return 2.0 * t_acc(vp);
}

struct JointLimits {
  double V, A, J;
};

JointLimits RandomLimits(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double V = 0.3 + 5.0 * u(rng);
  const double A = V * (0.3 + 5.0 * u(rng));
  const double J = A * (0.5 + 40.0 * u(rng));
  return {V, A, J};
}

// A random distance with a log-uniform magnitude in [1e-5, 10] rad and a random sign.
double RandomDistance(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double mag = std::pow(10.0, -5.0 + 6.0 * u(rng));
  return u(rng) < 0.5 ? -mag : mag;
}

// A moving state whose velocity can be kept within V: |a0| <= A and |v0 + a0|a0|/(2J)| <= V.
void RandomFeasibleState(std::mt19937_64& rng, const JointLimits& l, double& v0, double& a0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Some v0 in [-V, V] fits iff a0^2/(2J) <= 2V.
  const double a_max = std::min(l.A, std::sqrt(4.0 * l.J * l.V));
  a0 = (2.0 * u(rng) - 1.0) * a_max;
  const double c = a0 * std::fabs(a0) / (2.0 * l.J);
  const double lo = std::max(-l.V, -l.V - c), hi = std::min(l.V, l.V - c);
  v0 = lo + (hi - lo) * u(rng);
}

// Distance of the time-optimal stop from (v0, a0): the profile family's member with vp = 0.
double StopDistance(const JointLimits& l, double v0, double a0) {
  mtrf::rt::limiter_detail::Joint j;
  j.V = l.V;
  j.A = l.A;
  j.J = l.J;
  j.inv_A = 1.0 / l.A;
  j.inv_J = 1.0 / l.J;
  j.v0 = v0;
  j.a0 = a0;
  return j.member(0.0).distance;
}

double Slop(double x0, double x1) {
  return 8.0 * kEps * (std::fabs(x0) + std::fabs(x1)) / kDt;
}

// Simulates from `in` (feeding back the output) and checks the per-cycle properties.
template <int DoF>
struct Simulation {
  using L = Limiter<DoF>;
  typename L::Input in;
  typename L::Output out;
  std::vector<long> last_moving_cycle;  // per joint: last cycle not at the target at rest
  long cycles = 0;
  LimiterResult result = LimiterResult::Working;
  double first_duration = -1.0;
  int violations = 0;

  void Init(std::size_t n) {
    last_moving_cycle.assign(n, 0);
    cycles = 0;
    violations = 0;
    first_duration = -1.0;
  }

  void Check(bool ok, const char* what, std::size_t joint, double value, double limit) {
    if (ok) return;
    if (violations++ < 5) {
      ADD_FAILURE() << what << " joint " << joint << " cycle " << cycles << ": " << value
                    << " > limit " << limit;
    }
  }

  // One cycle; returns the result.
  LimiterResult Step(L& limiter) {
    const std::size_t n = in.target_position.size();
    result = limiter.update_rt(in, out);
    if (mtrf::rt::is_error(result)) {
      ADD_FAILURE() << "update_rt returned " << static_cast<int>(result);
      return result;
    }
    if (first_duration < 0.0) first_duration = out.duration;
    ++cycles;
    for (std::size_t i = 0; i < n; ++i) {
      const double V = in.max_velocity[i], A = in.max_acceleration[i], J = in.max_jerk[i];
      const double p0 = in.current_position[i], v0 = in.current_velocity[i],
                   a0 = in.current_acceleration[i];
      const double p1 = out.new_position[i], v1 = out.new_velocity[i], a1 = out.new_acceleration[i];
      Check(std::fabs(v1) <= V * (1 + kRel), "|v|", i, std::fabs(v1), V);
      Check(std::fabs(a1) <= A * (1 + kRel), "|a|", i, std::fabs(a1), A);
      const double dp = std::fabs(p1 - p0) / kDt, dv = std::fabs(v1 - v0) / kDt,
                   da = std::fabs(a1 - a0) / kDt;
      Check(dp <= V * (1 + kRel) + Slop(p0, p1), "|dp/dt|", i, dp, V);
      Check(dv <= A * (1 + kRel) + Slop(v0, v1), "|dv/dt|", i, dv, A);
      Check(da <= J * (1 + kRel) + Slop(a0, a1), "|da/dt|", i, da, J);
      const bool at_rest_on_target = p1 == in.target_position[i] && v1 == 0.0 && a1 == 0.0;
      if (!at_rest_on_target) last_moving_cycle[i] = cycles;
    }
    in.current_position = out.new_position;
    in.current_velocity = out.new_velocity;
    in.current_acceleration = out.new_acceleration;
    return result;
  }

  // Runs until Finished (plus `hold` more cycles that must stay Finished on the target).
  void RunToEnd(L& limiter, long max_cycles, long hold = 3) {
    while (cycles < max_cycles && Step(limiter) == LimiterResult::Working) {
    }
    ASSERT_EQ(result, LimiterResult::Finished) << "not finished after " << cycles << " cycles";
    for (long k = 0; k < hold; ++k) {
      const long before = cycles;
      ASSERT_EQ(Step(limiter), LimiterResult::Finished);
      for (std::size_t i = 0; i < in.target_position.size(); ++i) {
        ASSERT_LT(last_moving_cycle[i], before + 1) << "joint " << i << " left its target";
      }
    }
  }

  // Cycles between the first and the last joint to arrive (joints that never moved, and those
  // flagged in `exclude`, not counted).
  long ArrivalSpread(const std::vector<bool>& exclude = {}) const {
    long lo = std::numeric_limits<long>::max(), hi = 0;
    for (std::size_t i = 0; i < last_moving_cycle.size(); ++i) {
      const long c = last_moving_cycle[i];
      if (c == 0 || (i < exclude.size() && exclude[i])) continue;
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
    return hi == 0 ? 0 : hi - lo;
  }
};

template <int DoF>
void SetLimits(typename Limiter<DoF>::Input& in, std::size_t i, const JointLimits& l) {
  in.max_velocity[i] = l.V;
  in.max_acceleration[i] = l.A;
  in.max_jerk[i] = l.J;
}

// ---------------------------------------------------------------------------------------------

TEST(Limiter, RestToRestDurationIsTheClosedFormMinimalTime) {
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int c = 0; c < 20000; ++c) {
    Limiter<1> limiter(kDt);
    Limiter<1>::Input in;
    Limiter<1>::Output out;
    const JointLimits l = RandomLimits(rng);
    SetLimits<1>(in, 0, l);
    in.current_position[0] = 0.7;
    in.target_position[0] = 0.7 + RandomDistance(rng);
    ASSERT_EQ(limiter.update_rt(in, out), LimiterResult::Working);
    const double expected =
        MinimalRestToRestTime(in.target_position[0] - in.current_position[0], l.V, l.A, l.J);
    worst = std::max(worst, std::fabs(out.duration - expected) / expected);
    ASSERT_NEAR(out.duration, expected, 0.01 * expected) << "case " << c;
  }
  RecordProperty("worst_relative_duration_error", std::to_string(worst));
  // Measured ~1e-9 (root-search tolerance): the profile is the S-curve, not an approximation.
  EXPECT_LT(worst, 1e-6);
}

TEST(Limiter, RestToRestNeverExceedsLimitsReachesAndHoldsTarget) {
  std::mt19937_64 rng(12);
  for (int c = 0; c < 2000; ++c) {
    Limiter<1> limiter(kDt);
    Simulation<1> sim;
    sim.Init(1);
    SetLimits<1>(sim.in, 0, RandomLimits(rng));
    sim.in.current_position[0] = -0.4;
    sim.in.target_position[0] = -0.4 + RandomDistance(rng);
    sim.RunToEnd(limiter, 100000);
    ASSERT_EQ(sim.violations, 0) << "case " << c;
    // Arrival within one cycle of the planned duration.
    EXPECT_NEAR(static_cast<double>(sim.last_moving_cycle[0]) * kDt, sim.first_duration,
                kDt * 1.000001);
    EXPECT_EQ(sim.out.new_position[0], sim.in.target_position[0]);
  }
}

TEST(Limiter, MultiJointRestToRestArrivesTogetherInTheSlowestJointsMinimalTime) {
  std::mt19937_64 rng(13);
  constexpr int kN = 6;
  for (int c = 0; c < 600; ++c) {
    Limiter<kN> limiter(kDt);
    Simulation<kN> sim;
    sim.Init(kN);
    double slowest = 0.0;
    for (std::size_t i = 0; i < kN; ++i) {
      const JointLimits l = RandomLimits(rng);
      SetLimits<kN>(sim.in, i, l);
      sim.in.current_position[i] = 0.1 * static_cast<double>(i);
      const double d = RandomDistance(rng);
      sim.in.target_position[i] = sim.in.current_position[i] + d;
      slowest = std::max(slowest, MinimalRestToRestTime(d, l.V, l.A, l.J));
    }
    sim.RunToEnd(limiter, 100000);
    ASSERT_EQ(sim.violations, 0) << "case " << c;
    EXPECT_NEAR(sim.first_duration, slowest, 0.01 * slowest) << "case " << c;
    EXPECT_LE(sim.ArrivalSpread(), 1) << "case " << c;
    EXPECT_EQ(limiter.fallback_count(), 0u);
  }
}

TEST(Limiter, MovingStartStatesStayWithinLimitsAndArriveTogether) {
  std::mt19937_64 rng(14);
  constexpr int kN = 4;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 3000; ++c) {
    Limiter<kN> limiter(kDt);
    Simulation<kN> sim;
    sim.Init(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      const JointLimits l = RandomLimits(rng);
      SetLimits<kN>(sim.in, i, l);
      RandomFeasibleState(rng, l, sim.in.current_velocity[i], sim.in.current_acceleration[i]);
      sim.in.current_position[i] = u(rng);
      // Mix far targets with ones near the stopping point (the hard cases).
      sim.in.target_position[i] =
          sim.in.current_position[i] + (u(rng) < 0.5 ? RandomDistance(rng) : 0.02 * (u(rng) - 0.5));
    }
    sim.RunToEnd(limiter, 100000);
    ASSERT_EQ(sim.violations, 0) << "case " << c;
    EXPECT_LE(sim.ArrivalSpread(), 1) << "case " << c;
    EXPECT_EQ(limiter.fallback_count(), 0u) << "case " << c;
  }
}

TEST(Limiter, MovingStartTowardsAFarTargetIsTimeOptimal) {
  // From (v0, a0 = 0) with a far target ahead, the optimum is: accelerate to V as fast as A and J
  // allow, cruise, S-curve stop. With dv = V - v0 the velocity change lasts 2 sqrt(dv/J) if
  // dv <= A^2/J else dv/A + A/J; its velocity is point-symmetric, so it covers (v0 + V)/2 * t.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 5000; ++c) {
    Limiter<1> limiter(kDt);
    Limiter<1>::Input in;
    Limiter<1>::Output out;
    const JointLimits l = RandomLimits(rng);
    SetLimits<1>(in, 0, l);
    const double v0 = l.V * (2.0 * u(rng) - 1.0);
    in.current_velocity[0] = v0;
    const auto t_change = [&](double dv) {
      return dv <= l.A * l.A / l.J ? 2.0 * std::sqrt(dv / l.J) : dv / l.A + l.A / l.J;
    };
    const double t1 = t_change(l.V - v0), d1 = 0.5 * (v0 + l.V) * t1;
    const double t3 = t_change(l.V), d3 = 0.5 * l.V * t3;
    const double d = (d1 + d3) * (1.0 + 2.0 * u(rng)) + 1e-3;
    in.target_position[0] = d;
    ASSERT_EQ(limiter.update_rt(in, out), LimiterResult::Working);
    const double expected = t1 + t3 + (d - d1 - d3) / l.V;
    EXPECT_NEAR(out.duration, expected, 1e-9 * expected) << "case " << c;
  }
}

// The search over the profile family (limiter/profile.hpp: change velocity to vp, cruise, stop)
// against brute force: no member on a 600-point grid of cruise velocities, in either direction,
// is faster than the plan. Uses the family's own member() kinematics (checked by the simulation
// tests above); what is tested here is that the search finds the fastest member.
TEST(Limiter, MovingStartDurationIsTheFastestMemberOfTheProfileFamily) {
  namespace ld = mtrf::rt::limiter_detail;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 1500; ++c) {
    const JointLimits l = RandomLimits(rng);
    ld::Joint j;
    j.V = l.V;
    j.A = l.A;
    j.J = l.J;
    j.inv_A = 1.0 / l.A;
    j.inv_J = 1.0 / l.J;
    RandomFeasibleState(rng, l, j.v0, j.a0);
    j.dist = j.member(0.0).distance + (u(rng) < 0.5 ? 0.05 : 2.0) * (u(rng) - 0.5);
    Limiter<1> limiter(kDt);
    Limiter<1>::Input in;
    Limiter<1>::Output out;
    SetLimits<1>(in, 0, l);
    in.current_velocity[0] = j.v0;
    in.current_acceleration[0] = j.a0;
    in.target_position[0] = j.dist;
    ASSERT_EQ(limiter.update_rt(in, out), LimiterResult::Working);
    double best = std::numeric_limits<double>::infinity();
    for (double sgn : {-1.0, 1.0}) {
      for (int k = 1; k <= 600; ++k) {
        const double w = l.V * k / 600.0;
        const ld::Member m = j.member(sgn * w);
        const double g = sgn * (j.dist - m.distance);
        if (g >= 0.0) best = std::min(best, m.time() + g / w);
      }
    }
    EXPECT_LE(out.duration, best * (1 + 1e-9)) << "case " << c;
  }
}

// A joint moving towards a target just beyond its stopping point cannot take every duration: it
// either keeps going fast (interval B) or slows right down and brakes twice (interval A), and the
// durations in between are blocked. A second joint whose own time falls in that gap must not set
// the synchronised duration: the plan takes the gap's upper end, and both still arrive together.
TEST(Limiter, SynchronisedDurationSkipsAJointsBlockedDurations) {
  namespace ld = mtrf::rt::limiter_detail;
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int found = 0;
  for (int c = 0; c < 200000 && found < 200; ++c) {
    const JointLimits l = RandomLimits(rng);
    ld::Joint j;
    j.V = l.V;
    j.A = l.A;
    j.J = l.J;
    j.inv_A = 1.0 / l.A;
    j.inv_J = 1.0 / l.J;
    RandomFeasibleState(rng, l, j.v0, j.a0);
    j.dist = j.member(0.0).distance + 0.02 * (u(rng) - 0.5);
    const ld::Fastest f = ld::fastest(j);
    if (!f.has_b) continue;
    const double gap_lo = std::max(f.t_b_lo, f.t_b_hi), gap_hi = f.t_a;
    if (gap_hi - gap_lo < 5e-3) continue;
    ++found;
    // Second joint at rest, same limits, with its minimal time in the middle of the gap.
    const double T2 = 0.5 * (gap_lo + gap_hi);
    double lo = 0.0, hi = 100.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (MinimalRestToRestTime(mid, l.V, l.A, l.J) < T2 ? lo : hi) = mid;
    }
    Limiter<2> limiter(kDt);
    Simulation<2> sim;
    sim.Init(2);
    SetLimits<2>(sim.in, 0, l);
    SetLimits<2>(sim.in, 1, l);
    sim.in.current_velocity[0] = j.v0;
    sim.in.current_acceleration[0] = j.a0;
    sim.in.target_position[0] = j.dist;
    sim.in.target_position[1] = -lo;
    ASSERT_EQ(sim.Step(limiter), LimiterResult::Working);
    EXPECT_GT(sim.out.duration, T2);
    EXPECT_NEAR(sim.out.duration, gap_hi, 1e-9 * gap_hi) << "case " << c;
    sim.RunToEnd(limiter, 100000);
    ASSERT_EQ(sim.violations, 0) << "case " << c;
    EXPECT_LE(sim.ArrivalSpread(), 1) << "case " << c;
    EXPECT_EQ(limiter.fallback_count(), 0u);
  }
  EXPECT_EQ(found, 200) << "too few blocked cases generated";
}

TEST(Limiter, TargetChangesMidMotionStayContinuousAndWithinLimits) {
  std::mt19937_64 rng(16);
  constexpr int kN = 7;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int braking_joints = 0;
  for (int episode = 0; episode < 150; ++episode) {
    Limiter<kN> limiter(kDt);
    Simulation<kN> sim;
    sim.Init(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      SetLimits<kN>(sim.in, i, RandomLimits(rng));
      sim.in.target_position[i] = 2.0 * (u(rng) - 0.5);
    }
    for (int change = 0; change < 12; ++change) {
      const long cycles = 1 + static_cast<long>(u(rng) * (change % 3 == 0 ? 5 : 400));
      for (long k = 0; k < cycles; ++k) {
        if (sim.Step(limiter) != LimiterResult::Working) break;
      }
      for (std::size_t i = 0; i < kN; ++i) {
        if (u(rng) < 0.7) sim.in.target_position[i] = 2.0 * (u(rng) - 0.5);
      }
      ASSERT_EQ(sim.violations, 0) << "episode " << episode;
    }
    // A joint whose time-optimal stop ends exactly on its (unchanged) target, i.e. one already in
    // its final braking phase, cannot be stretched without overshooting: it keeps braking and
    // holds (docs/limiter.md). It must then arrive no later than the others.
    std::vector<bool> braking(kN, false);
    for (std::size_t i = 0; i < kN; ++i) {
      const JointLimits l{sim.in.max_velocity[i], sim.in.max_acceleration[i], sim.in.max_jerk[i]};
      const double stop = sim.in.current_position[i] + StopDistance(l, sim.in.current_velocity[i],
                                                                    sim.in.current_acceleration[i]);
      braking[i] = std::fabs(stop - sim.in.target_position[i]) <=
                   1e-12 * (1.0 + std::fabs(sim.in.target_position[i]));
      braking_joints += braking[i] ? 1 : 0;
    }
    sim.Init(kN);  // arrival spread of the final segment only
    sim.RunToEnd(limiter, 200000);
    EXPECT_EQ(sim.violations, 0) << "episode " << episode;
    EXPECT_LE(sim.ArrivalSpread(braking), 1) << "episode " << episode;
    const long last = *std::max_element(sim.last_moving_cycle.begin(), sim.last_moving_cycle.end());
    for (std::size_t i = 0; i < kN; ++i) {
      if (braking[i]) {
        EXPECT_LE(sim.last_moving_cycle[i], last);
      }
    }
    EXPECT_EQ(limiter.fallback_count(), 0u);
  }
  RecordProperty("braking_joints_of_1050", braking_joints);
}

TEST(Limiter, NewTargetEveryCycleStaysWithinLimits) {
  std::mt19937_64 rng(17);
  constexpr int kN = 5;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int episode = 0; episode < 20; ++episode) {
    Limiter<kN> limiter(kDt);
    Simulation<kN> sim;
    sim.Init(kN);
    for (std::size_t i = 0; i < kN; ++i) SetLimits<kN>(sim.in, i, RandomLimits(rng));
    for (int k = 0; k < 2000; ++k) {
      for (std::size_t i = 0; i < kN; ++i) sim.in.target_position[i] = 3.0 * (u(rng) - 0.5);
      ASSERT_FALSE(mtrf::rt::is_error(sim.Step(limiter)));
    }
    ASSERT_EQ(sim.violations, 0) << "episode " << episode;
    EXPECT_EQ(limiter.fallback_count(), 0u);
  }
}

// The 23 joints of the robot: a 7-joint arm (v 1.3-4.5 rad/s, a = 2 v, j = 10 a) and a 16-joint
// hand (v 3-6 rad/s, a = 2 v, j = 10 a), targets anywhere in +-pi, from rest and from motion.
TEST(Limiter, RobotWith23JointsArrivesTogetherWithinLimits) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kN = 23;
  for (int c = 0; c < 200; ++c) {
    Limiter<kN> limiter(kDt);
    Simulation<kN> sim;
    sim.Init(kN);
    double slowest = 0.0;
    const bool moving = c % 2 == 1;
    for (std::size_t i = 0; i < kN; ++i) {
      const double V = i < 7 ? 1.3 + 3.2 * u(rng) : 3.0 + 3.0 * u(rng);
      const JointLimits l{V, 2.0 * V, 20.0 * V};
      SetLimits<kN>(sim.in, i, l);
      sim.in.current_position[i] = M_PI * (2.0 * u(rng) - 1.0);
      sim.in.target_position[i] = M_PI * (2.0 * u(rng) - 1.0);
      if (moving) {
        RandomFeasibleState(rng, l, sim.in.current_velocity[i], sim.in.current_acceleration[i]);
      }
      slowest = std::max(
          slowest, MinimalRestToRestTime(sim.in.target_position[i] - sim.in.current_position[i],
                                         l.V, l.A, l.J));
    }
    sim.RunToEnd(limiter, 100000);
    ASSERT_EQ(sim.violations, 0) << "case " << c;
    EXPECT_LE(sim.ArrivalSpread(), 1) << "case " << c;
    if (!moving) {
      EXPECT_NEAR(sim.first_duration, slowest, 0.01 * slowest) << "case " << c;
    }
    EXPECT_EQ(limiter.fallback_count(), 0u);
  }
}

// HOLD-style braking: with the stopping positions as targets every joint stops as fast as its own
// limits allow (not stretched to the slowest joint) and then holds, within the limits.
TEST(Limiter, StoppingPositionsAsTargetsBrakeEachJointTimeOptimally) {
  namespace ld = mtrf::rt::limiter_detail;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kN = 5;
  for (int c = 0; c < 1000; ++c) {
    Limiter<kN> limiter(kDt);
    Simulation<kN> sim;
    sim.Init(kN);
    std::array<double, kN> t_stop{};
    for (std::size_t i = 0; i < kN; ++i) {
      const JointLimits l = RandomLimits(rng);
      SetLimits<kN>(sim.in, i, l);
      RandomFeasibleState(rng, l, sim.in.current_velocity[i], sim.in.current_acceleration[i]);
      sim.in.current_position[i] = u(rng);
      ld::Joint j;
      j.V = l.V;
      j.A = l.A;
      j.J = l.J;
      j.inv_A = 1.0 / l.A;
      j.inv_J = 1.0 / l.J;
      j.v0 = sim.in.current_velocity[i];
      j.a0 = sim.in.current_acceleration[i];
      t_stop[i] = j.member(0.0).time();
    }
    ASSERT_EQ(limiter.stopping_positions_rt(sim.in, sim.in.target_position),
              LimiterResult::Working);
    sim.RunToEnd(limiter, 100000);
    ASSERT_EQ(sim.violations, 0) << "case " << c;
    for (std::size_t i = 0; i < kN; ++i) {
      EXPECT_LE(static_cast<double>(sim.last_moving_cycle[i]) * kDt, t_stop[i] + kDt * 1.000001)
          << "case " << c << " joint " << i;
    }
  }
}

// Extreme but valid inputs: limits over four decades (V 0.01-100 rad/s, A/V 0.05-100 /s, J/A
// 0.05-1000 /s), control periods 0.1-10 ms, distances 1e-6-10 rad, target changes at random
// cycles. Same per-cycle checks; arrival together except for a joint braking onto its target.
TEST(Limiter, ExtremeLimitRangesAndPeriodsStayWithinLimitsAndArriveTogether) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto log_uniform = [&](double lo, double hi) {
    return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u(rng));
  };
  constexpr int kN = 4;
  int finished = 0;
  constexpr int kEpisodes = 600;
  for (int episode = 0; episode < kEpisodes; ++episode) {
    const double dt = log_uniform(1e-4, 1e-2);
    Limiter<kN> limiter(dt);
    Limiter<kN>::Input in;
    Limiter<kN>::Output out;
    for (std::size_t i = 0; i < kN; ++i) {
      const double V = log_uniform(1e-2, 1e2), A = V * log_uniform(0.05, 100.0),
                   J = A * log_uniform(0.05, 1000.0);
      SetLimits<kN>(in, i, {V, A, J});
      in.current_position[i] = 10.0 * (u(rng) - 0.5);
      in.target_position[i] = in.current_position[i] + (u(rng) - 0.5) * log_uniform(1e-6, 10.0);
    }
    int changes = static_cast<int>(u(rng) * 6);
    long next_change = 1 + static_cast<long>(u(rng) * 300);
    std::array<long, kN> last_moving{};
    std::array<bool, kN> braking{};
    LimiterResult r = LimiterResult::Working;
    int violations = 0;
    for (long k = 1; k <= 100000; ++k) {
      if (changes > 0 && k == next_change) {
        --changes;
        next_change = k + 1 + static_cast<long>(u(rng) * (u(rng) < 0.3 ? 3 : 300));
        for (std::size_t i = 0; i < kN; ++i) {
          if (u(rng) < 0.7) {
            in.target_position[i] =
                in.current_position[i] + (u(rng) - 0.5) * log_uniform(1e-6, 10.0);
          }
        }
      }
      const Limiter<kN>::Input before = in;
      r = limiter.update_rt(in, out);
      ASSERT_FALSE(mtrf::rt::is_error(r));
      if (out.new_calculation) {
        for (std::size_t i = 0; i < kN; ++i) {
          const JointLimits l{in.max_velocity[i], in.max_acceleration[i], in.max_jerk[i]};
          const double stop = in.current_position[i] +
                              StopDistance(l, in.current_velocity[i], in.current_acceleration[i]);
          braking[i] = std::fabs(stop - in.target_position[i]) <=
                       1e-12 * (std::fabs(in.target_position[i] - in.current_position[i]) +
                                std::fabs(stop - in.current_position[i])) +
                           1e-15;
          last_moving[i] = 0;
        }
      }
      for (std::size_t i = 0; i < kN; ++i) {
        const double V = in.max_velocity[i], A = in.max_acceleration[i], J = in.max_jerk[i];
        const double slop_v =
            8.0 * kEps * (std::fabs(before.current_velocity[i]) + std::fabs(out.new_velocity[i])) /
            dt;
        const double slop_a =
            8.0 * kEps *
            (std::fabs(before.current_acceleration[i]) + std::fabs(out.new_acceleration[i])) / dt;
        const bool ok = std::fabs(out.new_velocity[i]) <= V * (1 + kRel) &&
                        std::fabs(out.new_acceleration[i]) <= A * (1 + kRel) &&
                        std::fabs(out.new_velocity[i] - before.current_velocity[i]) / dt <=
                            A * (1 + kRel) + slop_v &&
                        std::fabs(out.new_acceleration[i] - before.current_acceleration[i]) / dt <=
                            J * (1 + kRel) + slop_a;
        if (!ok && violations++ < 3) {
          ADD_FAILURE() << "episode " << episode << " joint " << i << " cycle " << k;
        }
        if (!(out.new_position[i] == in.target_position[i] && out.new_velocity[i] == 0.0 &&
              out.new_acceleration[i] == 0.0)) {
          last_moving[i] = k;
        }
      }
      in.current_position = out.new_position;
      in.current_velocity = out.new_velocity;
      in.current_acceleration = out.new_acceleration;
      if (r == LimiterResult::Finished && changes == 0) break;
    }
    ASSERT_EQ(violations, 0);
    EXPECT_EQ(limiter.fallback_count(), 0u) << "episode " << episode;
    if (r != LimiterResult::Finished) {
      continue;  // a long, slow motion cut by the cycle cap
    }
    ++finished;
    long lo = std::numeric_limits<long>::max(), hi = 0;
    for (std::size_t i = 0; i < kN; ++i) {
      if (last_moving[i] == 0 || braking[i]) continue;
      lo = std::min(lo, last_moving[i]);
      hi = std::max(hi, last_moving[i]);
    }
    if (hi > 0) {
      EXPECT_LE(hi - lo, 1) << "episode " << episode;
    }
  }
  EXPECT_GE(finished, kEpisodes * 8 / 10);
}

TEST(Limiter, DynamicAndFixedSizeVariantsProduceIdenticalSetpoints) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kN = 9;
  Limiter<kN> fixed(kDt);
  Limiter<Dynamic> dynamic(kN, kDt);
  Limiter<kN>::Input fin;
  Limiter<kN>::Output fout;
  Limiter<Dynamic>::Input din(kN);
  Limiter<Dynamic>::Output dout(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const JointLimits l = RandomLimits(rng);
    SetLimits<kN>(fin, i, l);
    SetLimits<Dynamic>(din, i, l);
  }
  for (int k = 0; k < 3000; ++k) {
    if (k % 250 == 0) {
      for (std::size_t i = 0; i < kN; ++i) fin.target_position[i] = din.target_position[i] = u(rng);
    }
    const LimiterResult rf = fixed.update_rt(fin, fout);
    const LimiterResult rd = dynamic.update_rt(din, dout);
    ASSERT_EQ(rf, rd);
    for (std::size_t i = 0; i < kN; ++i) {
      ASSERT_EQ(fout.new_position[i], dout.new_position[i]);
      ASSERT_EQ(fout.new_velocity[i], dout.new_velocity[i]);
      ASSERT_EQ(fout.new_acceleration[i], dout.new_acceleration[i]);
      fin.current_position[i] = din.current_position[i] = fout.new_position[i];
      fin.current_velocity[i] = din.current_velocity[i] = fout.new_velocity[i];
      fin.current_acceleration[i] = din.current_acceleration[i] = fout.new_acceleration[i];
    }
  }
}

TEST(Limiter, UnchangedInputFollowsTheCachedTrajectoryWithoutReplanning) {
  Limiter<2> limiter(kDt);
  Simulation<2> sim;
  sim.Init(2);
  SetLimits<2>(sim.in, 0, {2.0, 4.0, 40.0});
  SetLimits<2>(sim.in, 1, {3.0, 6.0, 60.0});
  sim.in.target_position = {1.0, -0.5};
  ASSERT_EQ(sim.Step(limiter), LimiterResult::Working);
  EXPECT_TRUE(sim.out.new_calculation);
  const double duration = sim.out.duration;
  long replans = 0;
  while (sim.Step(limiter) == LimiterResult::Working) {
    replans += sim.out.new_calculation ? 1 : 0;
    EXPECT_EQ(sim.out.duration, duration);
    EXPECT_NEAR(sim.out.time_remaining, duration - sim.out.time, 1e-12);
  }
  EXPECT_EQ(replans, 0);
  EXPECT_EQ(sim.result, LimiterResult::Finished);
  EXPECT_EQ(sim.out.time_remaining, 0.0);
  // Feeding back something else than the previous output re-plans from that state.
  sim.in.current_position[0] += 0.1;
  ASSERT_EQ(limiter.update_rt(sim.in, sim.out), LimiterResult::Working);
  EXPECT_TRUE(sim.out.new_calculation);
}

TEST(Limiter, TargetAtRestIsFinishedImmediatelyAndHeldExactly) {
  Limiter<3> limiter(kDt);
  Limiter<3>::Input in;
  Limiter<3>::Output out;
  for (std::size_t i = 0; i < 3; ++i) SetLimits<3>(in, i, {1.0, 2.0, 20.0});
  in.current_position = {0.1, 0.2, 0.3};
  in.target_position = in.current_position;
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(limiter.update_rt(in, out), LimiterResult::Finished);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(out.new_position[i], in.target_position[i]);
      EXPECT_EQ(out.new_velocity[i], 0.0);
      EXPECT_EQ(out.new_acceleration[i], 0.0);
    }
    EXPECT_EQ(out.duration, 0.0);
  }
}

// A state this limiter never produces: v0 = V and a0 = A/2 pushing further. The velocity cannot be
// kept within V; it must peak at exactly v0 + a0^2/(2J) (jerk -J at once) and then obey the limits.
TEST(Limiter, UnavoidableVelocityOvershootIsBrakedAtTheMinimalPeak) {
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 500; ++c) {
    Limiter<1> limiter(kDt);
    Limiter<1>::Input in;
    Limiter<1>::Output out;
    const JointLimits l = RandomLimits(rng);
    SetLimits<1>(in, 0, l);
    const double sign = u(rng) < 0.5 ? -1.0 : 1.0;
    in.current_velocity[0] = sign * l.V * (0.9 + 0.2 * u(rng));
    in.current_acceleration[0] = sign * l.A * u(rng);
    in.target_position[0] = RandomDistance(rng);
    const double v_peak = std::fabs(in.current_velocity[0]) +
                          in.current_acceleration[0] * in.current_acceleration[0] / (2.0 * l.J);
    long k = 0;
    bool back_within = false;
    LimiterResult r = LimiterResult::Working;
    while (k++ < 200000 && (r = limiter.update_rt(in, out)) == LimiterResult::Working) {
      const double v = std::fabs(out.new_velocity[0]);
      ASSERT_LE(v, std::max(v_peak, l.V) * (1 + kRel)) << "case " << c;
      ASSERT_LE(std::fabs(out.new_acceleration[0]), l.A * (1 + kRel));
      ASSERT_LE(std::fabs(out.new_acceleration[0] - in.current_acceleration[0]) / kDt,
                l.J * (1 + kRel) + Slop(out.new_acceleration[0], in.current_acceleration[0]));
      // Past the peak (acceleration no longer pushing) the limits hold again.
      if (v <= l.V && out.new_acceleration[0] * sign <= 0.0) back_within = true;
      if (back_within) {
        ASSERT_LE(v, l.V * (1 + kRel)) << "case " << c << " cycle " << k;
      }
      in.current_position = out.new_position;
      in.current_velocity = out.new_velocity;
      in.current_acceleration = out.new_acceleration;
    }
    ASSERT_EQ(r, LimiterResult::Finished) << "case " << c;
    EXPECT_EQ(out.new_position[0], in.target_position[0]);
  }
}

// ---- Invalid input: an error code, and the output is not written. ----------------------------

class LimiterInvalidInput : public ::testing::Test {
 protected:
  static constexpr int kN = 3;
  void SetUp() override {
    for (std::size_t i = 0; i < kN; ++i) SetLimits<kN>(in, i, {1.0, 2.0, 20.0});
    in.target_position = {0.5, -0.5, 1.0};
    in.current_velocity = {0.1, 0.0, -0.2};
    // A cached trajectory exists, then the bad input arrives mid-motion.
    ASSERT_EQ(limiter.update_rt(in, out), LimiterResult::Working);
    in.current_position = out.new_position;
    in.current_velocity = out.new_velocity;
    in.current_acceleration = out.new_acceleration;
    // Byte patterns (not assignment) so that padding compares equal too.
    std::memset(static_cast<void*>(&sentinel), 0x5A, sizeof(sentinel));
    std::memset(static_cast<void*>(&out), 0x5A, sizeof(out));
  }
  void ExpectRejected(LimiterResult expected) {
    EXPECT_EQ(limiter.update_rt(in, out), expected);
    EXPECT_EQ(std::memcmp(static_cast<const void*>(&out), static_cast<const void*>(&sentinel),
                          sizeof(out)),
              0)
        << "output was written";
  }
  Limiter<kN> limiter{kDt};
  Limiter<kN>::Input in;
  Limiter<kN>::Output out, sentinel;
};

TEST_F(LimiterInvalidInput, NanOrInfInAnyStateOrTargetIsRejected) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (auto field :
         {&Limiter<kN>::Input::current_position, &Limiter<kN>::Input::current_velocity,
          &Limiter<kN>::Input::current_acceleration, &Limiter<kN>::Input::target_position}) {
      for (std::size_t i = 0; i < kN; ++i) {
        const double keep = (in.*field)[i];
        (in.*field)[i] = b;
        ExpectRejected(LimiterResult::ErrorInvalidInput);
        (in.*field)[i] = keep;
      }
    }
  }
}

TEST_F(LimiterInvalidInput, NonPositiveOrNonFiniteLimitsAreRejected) {
  const double bad[] = {0.0, -1.0, -0.0, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (auto field : {&Limiter<kN>::Input::max_velocity, &Limiter<kN>::Input::max_acceleration,
                       &Limiter<kN>::Input::max_jerk}) {
      for (std::size_t i = 0; i < kN; ++i) {
        const double keep = (in.*field)[i];
        (in.*field)[i] = b;
        ExpectRejected(LimiterResult::ErrorInvalidLimits);
        (in.*field)[i] = keep;
      }
    }
  }
}

TEST_F(LimiterInvalidInput, AccelerationAboveTheLimitIsRejected) {
  in.current_acceleration[1] = 2.0 * (1.0 + 1e-6);
  ExpectRejected(LimiterResult::ErrorStateOutsideLimits);
  in.current_acceleration[1] = -2.0 * (1.0 + 1e-6);
  ExpectRejected(LimiterResult::ErrorStateOutsideLimits);
}

TEST_F(LimiterInvalidInput, AccelerationAtTheLimitWithinRoundingIsAccepted) {
  in.current_acceleration[1] = 2.0 * (1.0 + 1e-12);
  Simulation<kN> sim;
  sim.Init(kN);
  sim.in = in;
  sim.RunToEnd(limiter, 100000);
  EXPECT_EQ(sim.violations, 0);
}

TEST_F(LimiterInvalidInput, NonPositiveDeltaTimeIsRejected) {
  for (double dt : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    Limiter<kN> bad(dt);
    EXPECT_EQ(bad.update_rt(in, out), LimiterResult::ErrorInvalidDeltaTime);
    EXPECT_EQ(std::memcmp(static_cast<const void*>(&out), static_cast<const void*>(&sentinel),
                          sizeof(out)),
              0);
  }
}

TEST_F(LimiterInvalidInput, ValidInputAfterARejectionContinuesSmoothly) {
  in.target_position[0] = std::numeric_limits<double>::quiet_NaN();
  ExpectRejected(LimiterResult::ErrorInvalidInput);
  in.target_position[0] = 0.5;
  Simulation<kN> sim;
  sim.Init(kN);
  sim.in = in;
  sim.RunToEnd(limiter, 100000);
  EXPECT_EQ(sim.violations, 0);
}

TEST(LimiterDynamic, WrongVectorSizesAreRejectedWithoutOutput) {
  Limiter<Dynamic> limiter(4, kDt);
  Limiter<Dynamic>::Input in(4);
  Limiter<Dynamic>::Output out(4);
  for (std::size_t i = 0; i < 4; ++i) SetLimits<Dynamic>(in, i, {1.0, 2.0, 20.0});
  in.target_position = {0.1, 0.2, 0.3, 0.4};
  out.new_position = {7.0, 7.0, 7.0, 7.0};
  in.max_jerk.resize(3);
  EXPECT_EQ(limiter.update_rt(in, out), LimiterResult::ErrorInvalidInput);
  EXPECT_EQ(out.new_position, (std::vector<double>{7.0, 7.0, 7.0, 7.0}));
  in.max_jerk.resize(4, 20.0);
  Limiter<Dynamic>::Output small(3);
  EXPECT_EQ(limiter.update_rt(in, small), LimiterResult::ErrorInvalidInput);
  EXPECT_EQ(limiter.update_rt(in, out), LimiterResult::Working);
}

TEST(LimiterDynamic, ResizeChangesTheJointCountAndReplans) {
  Limiter<Dynamic> limiter(2, kDt);
  limiter.resize(5);
  ASSERT_EQ(limiter.dofs(), 5u);
  Simulation<Dynamic> sim;
  sim.in = Limiter<Dynamic>::Input(5);
  sim.out = Limiter<Dynamic>::Output(5);
  sim.Init(5);
  for (std::size_t i = 0; i < 5; ++i) {
    SetLimits<Dynamic>(sim.in, i, {1.0 + static_cast<double>(i), 3.0, 30.0});
    sim.in.target_position[i] = 0.2 * static_cast<double>(i) - 0.3;
  }
  sim.RunToEnd(limiter, 100000);
  EXPECT_EQ(sim.violations, 0);
  EXPECT_LE(sim.ArrivalSpread(), 1);
}

}  // namespace
