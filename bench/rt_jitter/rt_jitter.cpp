// Wake-up latency of the controller's RT loop: the real Controller paced by DeadlineClock at the
// robot's control rate (SCHED_FIFO, mlockall, pinned when allowed) against the loopback bus, with
// the virtual motor firmware and a simple plant answering from a second thread. Prints one JSON
// line: {"source": "rt_controller", "seconds": S, "cycles": N, "p50_us", "p99_us", "max_us",
// "overruns", "rt_setup": "..."}. scripts/rt-jitter runs it next to cyclictest.
//
// Usage: mtrf_rt_jitter [--seconds S] [--priority P] [--cpu C]

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "loopback_rig.hpp"
#include "mtrf/rt_controller/deadline_clock.hpp"
#include "mtrf/rt_controller/rt_setup.hpp"

int main(int argc, char** argv) {
  using namespace mtrf;
  double seconds = 10;
  rt::RtSetup setup;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--seconds") == 0)
      seconds = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--priority") == 0)
      setup.priority = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--cpu") == 0)
      setup.cpu = std::atoi(argv[i + 1]);
  }
  rt::testing::LoopbackRig rig;
  rig.q = rig.home();
  if (!rig.bring_up()) {
    std::fprintf(stderr, "controller did not home\n");
    return 1;
  }
  // From here the plant answers from its own thread, as sim_bridge would from its process.
  std::atomic<bool> stop{false};
  std::thread plant([&] {
    std::vector<hw::Bus*> sim_ends;
    for (std::size_t b = 1; b < rig.owned.size(); b += 2) sim_ends.push_back(rig.owned[b].get());
    double t = 0;
    while (!stop.load()) {
      bool got = false;
      for (hw::Bus* b : sim_ends)
        got = b->wait_rt(std::chrono::milliseconds(5)) == hw::WaitResult::kReady || got;
      if (!got) continue;
      rig.plant_period(t);
      t += rig.config.period_s;
    }
  });

  const auto cycles = static_cast<std::size_t>(seconds * rig.description.rates.control_hz);
  std::vector<double> latency_us(cycles);
  int64_t overruns = 0;
  std::string rt_report;
  std::thread rt_thread([&] {
    rt_report = rt::apply_rt_setup(setup).summary();
    rt::DeadlineClock clock(1'000'000'000LL / rig.description.rates.control_hz);
    for (std::size_t i = 0; i < cycles; ++i) {
      const rt::DeadlineClock::Tick tick = clock.wait_rt();
      rig.controller->step_rt(tick.wake_ns, 0);
      if (clock.overrun_ns(tick, rt::monotonic_now_ns()) > 0) ++overruns;
      latency_us[i] = static_cast<double>(tick.latency_ns()) / 1000.0;
    }
  });
  rt_thread.join();
  stop = true;
  plant.join();

  std::vector<double> sorted = latency_us;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) {
    return sorted[std::min(
        sorted.size() - 1,
        static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size()))) - 1)];
  };
  std::printf(
      "{\"source\": \"rt_controller\", \"seconds\": %.1f, \"cycles\": %zu, \"p50_us\": %.1f, "
      "\"p99_us\": %.1f, \"max_us\": %.1f, \"overruns\": %lld, \"mode\": \"%s\", \"rt_setup\": "
      "\"%s\"}\n",
      seconds, cycles, pct(0.50), pct(0.99), sorted.back(), static_cast<long long>(overruns),
      safety::to_string(rig.mode()), rt_report.c_str());
  return 0;
}
