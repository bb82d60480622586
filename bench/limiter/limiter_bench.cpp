// µs per 23-joint mtrf::rt::Limiter::update_rt() call, printed as JSON lines:
//   {"config": "...", "samples": N, "mean_us": ..., "p50_us": ..., "p99_us": ..., "max_us": ...}
// Configs:
//   steady               unchanged target, output fed back (evaluates the cached trajectory)
//   new_target_rest      a new random target every call, from rest
//   new_target_moving    a new random target every call, from the moving state of the last call
//   new_target_near_stop a new target every call, 0-5 cm beyond/behind each joint's stopping point
//                        (the blocked-interval search: the expensive case)
// Per-call times include one steady_clock read (~20-30 ns); "steady" also reports a batched mean.
// The new_target configs time each input three times (identical re-plans: the state is not fed
// back in between) and record the fastest, so that a preemption on a loaded machine does not
// masquerade as compute time; "raw_max_us" is the slowest single call for comparison.
// Limits are the robot's: arm v 1.3-4.5 rad/s, hand v 3-6 rad/s, a = 2 v, j = 10 a.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "mtrf/rt_controller/limiter.hpp"

namespace {

constexpr int kN = 23;
using L = mtrf::rt::Limiter<kN>;

double Now() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void Report(const char* config, std::vector<double>& us, double batched_mean = -1.0,
            double raw_max = -1.0) {
  std::sort(us.begin(), us.end());
  double sum = 0.0;
  for (double x : us) sum += x;
  const auto at = [&](double q) {
    return us[std::min(us.size() - 1,
                       static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  };
  std::printf(
      "{\"config\": \"%s\", \"samples\": %zu, \"mean_us\": %.3f, \"p50_us\": %.3f, "
      "\"p99_us\": %.3f, \"max_us\": %.3f",
      config, us.size(), sum / static_cast<double>(us.size()), at(0.5), at(0.99), us.back());
  if (batched_mean >= 0.0) std::printf(", \"batched_mean_us\": %.4f", batched_mean);
  if (raw_max >= 0.0) std::printf(", \"raw_max_us\": %.3f", raw_max);
  std::printf("}\n");
}

void SetLimits(L::Input& in) {
  for (std::size_t i = 0; i < kN; ++i) {
    const double v = i < 7 ? 1.3 + 3.2 * static_cast<double>(i) / 6.0
                           : 3.0 + 3.0 * static_cast<double>(i - 7) / 15.0;
    in.max_velocity[i] = v;
    in.max_acceleration[i] = 2.0 * v;
    in.max_jerk[i] = 20.0 * v;
  }
}

// Fastest of three identical re-plans of `in` (see the header comment); raw_max tracks the slowest.
double TimeReplan(L& limiter, const L::Input& in, L::Output& out, double& raw_max) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    limiter.reset();
    const double t0 = Now();
    limiter.update_rt(in, out);
    const double dt = Now() - t0;
    best = std::min(best, dt);
    raw_max = std::max(raw_max, dt);
  }
  return best;
}

void FeedBack(L::Input& in, const L::Output& out) {
  in.current_position = out.new_position;
  in.current_velocity = out.new_velocity;
  in.current_acceleration = out.new_acceleration;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t samples = 20000;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--samples") == 0) samples = std::strtoul(argv[i + 1], nullptr, 10);
  }
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<double> us;
  us.reserve(samples);
  double raw_max = 0.0;

  {  // steady: long motions, only calls that did not re-plan are recorded
    L limiter(1e-3);
    L::Input in;
    L::Output out;
    SetLimits(in);
    for (double& t : in.target_position) t = u(rng);
    while (us.size() < samples) {
      const double t0 = Now();
      const auto r = limiter.update_rt(in, out);
      const double t1 = Now();
      if (!out.new_calculation && r == mtrf::rt::LimiterResult::Working) us.push_back(t1 - t0);
      FeedBack(in, out);
      if (r == mtrf::rt::LimiterResult::Finished) {
        for (double& t : in.target_position) t = u(rng);
      }
    }
    // Batched mean over 1000 cached calls (no clock read per call).
    for (double& t : in.target_position) t = u(rng);
    limiter.update_rt(in, out);
    FeedBack(in, out);
    const double b0 = Now();
    for (int k = 0; k < 1000; ++k) {
      limiter.update_rt(in, out);
      FeedBack(in, out);
    }
    const double b1 = Now();
    Report("steady", us, (b1 - b0) / 1000.0);
  }
  {  // new target every call, from rest
    us.clear();
    raw_max = 0.0;
    L limiter(1e-3);
    L::Input in;
    L::Output out;
    SetLimits(in);
    while (us.size() < samples) {
      for (std::size_t i = 0; i < kN; ++i) {
        in.current_position[i] = u(rng);
        in.current_velocity[i] = in.current_acceleration[i] = 0.0;
        in.target_position[i] = u(rng);
      }
      us.push_back(TimeReplan(limiter, in, out, raw_max));
    }
    Report("new_target_rest", us, -1.0, raw_max);
  }
  {  // new target every call, from the moving state of the previous call
    us.clear();
    raw_max = 0.0;
    L limiter(1e-3);
    L::Input in;
    L::Output out;
    SetLimits(in);
    for (double& t : in.target_position) t = u(rng);
    for (int k = 0; k < 300; ++k) {  // get moving
      limiter.update_rt(in, out);
      FeedBack(in, out);
    }
    long k = 0;
    while (us.size() < samples) {
      if (++k % 40 == 0) {
        for (double& t : in.target_position) t = u(rng);
      } else {
        for (double& t : in.target_position) t += 1e-3 * u(rng);  // a drifting target
      }
      us.push_back(TimeReplan(limiter, in, out, raw_max));
      FeedBack(in, out);
    }
    Report("new_target_moving", us, -1.0, raw_max);
  }
  {  // new target every call near each joint's stopping point (blocked-interval search)
    us.clear();
    raw_max = 0.0;
    L limiter(1e-3);
    L::Input in;
    L::Output out;
    SetLimits(in);
    std::uniform_real_distribution<double> near(-0.05, 0.05);
    for (double& t : in.target_position) t = u(rng);
    for (int k = 0; k < 300; ++k) {
      limiter.update_rt(in, out);
      FeedBack(in, out);
    }
    while (us.size() < samples) {
      for (std::size_t i = 0; i < kN; ++i) {
        // Stopping distance estimate v|v|/(2A) plus the jerk term is not needed: near() spreads
        // the targets over both sides of the stopping point.
        const double v = in.current_velocity[i];
        in.target_position[i] =
            in.current_position[i] + v * std::fabs(v) / (2.0 * in.max_acceleration[i]) + near(rng);
      }
      us.push_back(TimeReplan(limiter, in, out, raw_max));
      FeedBack(in, out);
      if (us.size() % 200 == 0) {  // keep the joints moving
        for (double& t : in.target_position) t = u(rng);
        for (int k = 0; k < 100; ++k) {
          limiter.update_rt(in, out);
          FeedBack(in, out);
        }
      }
    }
    Report("new_target_near_stop", us, -1.0, raw_max);
  }
  return 0;
}
