// A lockstep timeline moved onto the sim clock (sim_time.hpp): wall time runs at a varying speed
// (fast cycles, HOLD waits of 50 ms), the controller starts 2 s of sim time after the sim and is
// restarted once while the sim steps on without it; every status lands on its own sim time, an
// observation between its statuses, and a FAULT's reaction is measured in sim time, whatever the
// wall clock did.
#include "sim_time.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <mtrf/controller_status_t.hpp>

#include "mtrf/robot_description/loader.hpp"

namespace mtrf::soak {
namespace {

using C = controller_status_t;
constexpr int64_t kWall0 = 1'700'000'000'000'000;  // an arbitrary wall clock origin [us]
constexpr double kPeriod_s = 0.001;

// Sim cycles run 0..end; the controller runs [run1_from, run1_to) counting from 0 and again from
// run2_from counting from 0. The wall time of each sim cycle advances 20-300 us, and 50 ms at
// every 100th cycle of a controller run (the controller waiting for the host).
struct LockstepRun {
  int64_t run1_from = 2000, run1_to = 30000, run2_from = 31500, end = 60000;
  int64_t fault_at_cycle;  // sim cycle of the first status in FAULT (bus_off), reset at 23000
  Timeline t;
  std::vector<int64_t> status_sim_cycle, obs_sim_cycle;

  explicit LockstepRun(int64_t fault_at = 22010) : fault_at_cycle(fault_at) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int64_t> step_us(20, 300);
    int64_t wall = kWall0, session = 5;
    for (int64_t n = 0; n < end; ++n) {
      const bool run1 = n >= run1_from && n < run1_to, run2 = n >= run2_from;
      const int64_t cycles = run1 ? n - run1_from : n - run2_from;
      if (n % 100 == 0) t.sim_clock.push_back({wall + 7, static_cast<double>(n) * kPeriod_s, 0});
      if ((run1 || run2) && cycles % 10 == 0) {
        const bool faulted = run1 && n >= fault_at_cycle && n < 23000;
        const bool idle = run1 && n >= 23000 && n < 23200;
        if (run1 && n == 23200) ++session;
        t.status.push_back({wall + 3,
                            faulted ? C::MODE_FAULT : (idle ? C::MODE_IDLE : C::MODE_RUNNING),
                            faulted ? int64_t{1} << 10 : 0, session, cycles, 0, 0});
        status_sim_cycle.push_back(n);
        if (cycles % 100 == 0) {
          t.obs.push_back({wall + 5, true});
          obs_sim_cycle.push_back(n);
          wall += 50'000;
        }
      }
      wall += step_us(rng);
    }
  }
};

TEST(LockstepSimTime, EveryStatusAndObservationLandsOnItsSimTimeAcrossARestart) {
  LockstepRun r;
  const int64_t origin = r.t.sim_clock.front().utime;  // the first SIM_STATE, at sim time 0
  lockstep_to_sim_time(r.t, kPeriod_s);
  for (std::size_t i = 0; i < r.t.status.size(); ++i)
    ASSERT_EQ(r.t.status[i].utime, origin + r.status_sim_cycle[i] * 1000) << "status " << i;
  for (std::size_t i = 0; i < r.t.obs.size(); ++i) {
    // Published right after its status of the same cycle, before the 50 ms wait: within the
    // cycle's period of sim time.
    EXPECT_NEAR(static_cast<double>(r.t.obs[i].utime - origin), r.obs_sim_cycle[i] * 1000.0, 1000)
        << "observation " << i;
  }
  EXPECT_EQ(r.t.sim_clock.back().utime, origin + (r.end - 100) * 1000);
}

TEST(LockstepSimTime, AFaultIsJudgedInSimTimeNotWallTime) {
  const robot::Description d =
      robot::load_description(std::string(MTRF_SOURCE_DIR) + "/config/robots/pincer_arm.yaml");
  const std::vector<PlannedFault> plan{{"bus_off", 22.0, 0.1, 0, "pincer"}};
  // Injected at sim 22.000 s, the FAULT shows 10 ms of sim time later: in time.
  LockstepRun in_time;
  lockstep_to_sim_time(in_time.t, kPeriod_s);
  Judgement j = judge(plan, d, in_time.t);
  ASSERT_EQ(j.faults.size(), 1U);
  EXPECT_TRUE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_NEAR(j.faults[0].reaction_ms, 10.0, 0.01);
  // 100 ms of sim time later: late, though only ~16 ms of wall time passed (cycles of 20-300 us).
  LockstepRun late(22100);
  lockstep_to_sim_time(late.t, kPeriod_s);
  j = judge(plan, d, late.t);
  EXPECT_FALSE(j.faults[0].ok) << j.faults[0].observed;
  EXPECT_NEAR(j.faults[0].reaction_ms, 100.0, 0.01);
}

TEST(LockstepSimTime, ASimClockThatWentBackIsRefused) {
  LockstepRun r;
  r.t.sim_clock[300].sim_s = 0.5;
  EXPECT_THROW(lockstep_to_sim_time(r.t, kPeriod_s), std::runtime_error);
}

}  // namespace
}  // namespace mtrf::soak
