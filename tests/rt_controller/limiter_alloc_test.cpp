// mtrf::rt::Limiter::update_rt() and stopping_positions_rt() allocate nothing (STYLE.md §3): the
// global operator new is replaced in this executable and counts every heap allocation while the
// limiter runs.
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mtrf/rt_controller/limiter.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

using mtrf::rt::Dynamic;
using mtrf::rt::Limiter;
using mtrf::rt::LimiterResult;

constexpr int kN = 23;
constexpr int kCycles = 10000;

// Targets for every cycle, drawn before counting starts (a new target every 1-50 cycles, a
// new target every cycle for the last 1000 so re-plans from moving states dominate).
std::vector<std::array<double, kN>> MakeTargets() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_int_distribution<int> hold(1, 50);
  std::vector<std::array<double, kN>> targets(kCycles);
  std::array<double, kN> t{};
  int next_change = 0;
  for (int k = 0; k < kCycles; ++k) {
    if (k >= next_change || k >= kCycles - 1000) {
      for (double& x : t) x = u(rng);
      next_change = k + hold(rng);
    }
    targets[static_cast<std::size_t>(k)] = t;
  }
  return targets;
}

template <int DoF, class In, class Out>
long CountAllocations(Limiter<DoF>& limiter, In& in, Out& out,
                      const std::vector<std::array<double, kN>>& targets, long& replans) {
  for (std::size_t i = 0; i < kN; ++i) {
    const double v =
        i < 7 ? 1.3 + 0.4 * static_cast<double>(i) : 3.0 + 0.2 * static_cast<double>(i - 7);
    in.max_velocity[i] = v;
    in.max_acceleration[i] = 2.0 * v;
    in.max_jerk[i] = 20.0 * v;
  }
  auto stops = in.target_position;  // preallocated output of stopping_positions_rt()
  replans = 0;
  const long before = g_allocations.load();
  for (int k = 0; k < kCycles; ++k) {
    const auto& t = targets[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < kN; ++i) in.target_position[i] = t[i];
    const LimiterResult r = limiter.update_rt(in, out);
    if (mtrf::rt::is_error(r)) return -1;
    replans += out.new_calculation ? 1 : 0;
    if (k % 100 == 0 && limiter.stopping_positions_rt(in, stops) != LimiterResult::Working) {
      return -1;
    }
    for (std::size_t i = 0; i < kN; ++i) {
      in.current_position[i] = out.new_position[i];
      in.current_velocity[i] = out.new_velocity[i];
      in.current_acceleration[i] = out.new_acceleration[i];
    }
  }
  return g_allocations.load() - before;
}

TEST(LimiterAllocations, FixedSizeUpdateRtAllocatesNothingOver10000CyclesWithTargetChanges) {
  const auto targets = MakeTargets();
  Limiter<kN> limiter(1e-3);
  Limiter<kN>::Input in;
  Limiter<kN>::Output out;
  long replans = 0;
  EXPECT_EQ(CountAllocations(limiter, in, out, targets, replans), 0);
  EXPECT_GT(replans, 1000);  // the count covers re-plans, not only cached cycles
}

TEST(LimiterAllocations, DynamicUpdateRtAllocatesNothingOver10000CyclesWithTargetChanges) {
  const auto targets = MakeTargets();
  Limiter<Dynamic> limiter(kN, 1e-3);
  Limiter<Dynamic>::Input in(kN);
  Limiter<Dynamic>::Output out(kN);
  long replans = 0;
  EXPECT_EQ(CountAllocations(limiter, in, out, targets, replans), 0);
  EXPECT_GT(replans, 1000);
}

TEST(LimiterAllocations, TheCounterSeesAllocations) {
  // Guards the test itself: a vector allocation must be counted.
  const long before = g_allocations.load();
  std::vector<double>* v = new std::vector<double>(100);
  const long after = g_allocations.load();
  delete v;
  EXPECT_GE(after - before, 2);
}

}  // namespace
