// sim_bridge: MuJoCo plays the robot for the unchanged rt_controller (docs/design.md §8).
//
//   sim_bridge --robot config/robots/dhand_sawyer.yaml --scene models/scenes/valve.xml --lockstep
//
// Per control period (plant.hpp): take the controller's command frames from the shared-memory
// buses, let the virtual motor firmware turn them into joint torques, step MuJoCo, answer with
// reply frames. Publishes the poses of the object (body id 0) and, in scenes that have one, the
// drawer (body id 1) on <robot>/MOCAP at the mocap rate (noise, latency, dropouts;
// mocap_bodies.hpp), and its whole MuJoCo state on <robot>/SIM_STATE at the policy rate
// (evaluation's start states). Lockstep: waits for each cycle's commands (deterministic; the
// controller sets the pace). Realtime: paced by the wall clock; missing commands are simply
// missing.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sched.h>
#include <string>
#include <time.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "mtrf/hw/open_bus.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sim_bridge/plant.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int /*signal*/) {
  g_stop.store(true);
}

int run(int argc, char** argv) {
  CLI::App app{"sim_bridge: MuJoCo 2.2 sim-in-the-loop for rt_controller"};
  std::string robot_path, robot_id, scene_path, lcm_url;
  bool lockstep = false;
  uint32_t seed = 1;
  mtrf::sim::MocapConfig mocap_config;
  int64_t max_cycles = -1;
  int command_timeout_ms = 1000;
  int rt_priority = 70;
  std::string faults_path;
  app.add_option("--robot", robot_path, "robot description YAML")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--robot-id", robot_id,
                 "simulate this robot id instead of the description's (several sim robots)");
  app.add_option("--scene", scene_path, "MJCF scene (models/scenes/*.xml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_flag("--lockstep", lockstep, "wait for each cycle's commands (deterministic)");
  app.add_option("--seed", seed, "seed of the mocap noise");
  app.add_option("--mocap-noise-m", mocap_config.noise_m,
                 "std of Gaussian noise on the mocap position [m]");
  app.add_option("--mocap-latency-s", mocap_config.latency_s,
                 "capture-to-publish delay of mocap [s]");
  app.add_option("--mocap-dropout", mocap_config.dropout_probability,
                 "probability that a mocap sample loses the object (valid = false)");
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--max-cycles", max_cycles, "stop after this many control periods");
  app.add_option("--command-timeout-ms", command_timeout_ms,
                 "lockstep: how long to wait for the controller's commands each cycle");
  app.add_option("--faults", faults_path, "fault schedule YAML (docs/sim_bridge.md)")
      ->check(CLI::ExistingFile);
  app.add_option("--rt-priority", rt_priority, "realtime mode: SCHED_FIFO priority (0: normal)");
  CLI11_PARSE(app, argc, argv);

  const mtrf::robot::Description d =
      robot_id.empty() ? mtrf::robot::load_description(robot_path)
                       : mtrf::robot::with_id(mtrf::robot::load_description(robot_path), robot_id);
  const mtrf::hw::Layout layout = mtrf::robot::to_hw_layout(d);
  std::vector<std::unique_ptr<mtrf::hw::Bus>> buses;
  std::vector<mtrf::hw::Bus*> bus_ptrs;
  for (const auto& b : layout.buses) {
    buses.push_back(
        mtrf::hw::open_bus(b.spec, mtrf::hw::Backend::kShm, d.id, mtrf::hw::ShmRole::kSim));
    bus_ptrs.push_back(buses.back().get());
  }
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM on '" + lcm_url + "'");
  mtrf::sim::PlantConfig plant_config;
  plant_config.seed = seed;
  plant_config.mocap = mocap_config;
  plant_config.faults_path = faults_path;
  mtrf::sim::Plant plant(d, layout, scene_path, bus_ptrs, plant_config, lcm);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const double period_s = 1.0 / d.rates.control_hz;
  std::fprintf(stderr, "sim_bridge: %s on %s, %zu joints, %s\n", d.id.c_str(), scene_path.c_str(),
               d.joints.size(), lockstep ? "lockstep" : "realtime");

  if (!lockstep) {
    // Realtime: the sim stands in for motors, which never miss a cycle; without a real-time
    // priority a busy machine preempts it for milliseconds and the controller faults on missing
    // replies. SCHED_FIFO below the controller's RT thread where permitted.
    sched_param param{};
    param.sched_priority = rt_priority;
    if (rt_priority > 0 && sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "sim_bridge: SCHED_FIFO %d refused (%s): running at normal priority\n",
                   rt_priority, std::strerror(errno));
    }
  }
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  int64_t missed = 0;
  // Realtime: the latest any period started since the last SIM_STATE record [s], sent in the
  // record's duration_s. A period started late is a stall of this process (its motors stop
  // replying meanwhile): scripts/soak tells a reply_timeout it caused from one a fault caused.
  double worst_late_s = 0;
  while (!g_stop.load() && (max_cycles < 0 || plant.cycles() < max_cycles)) {
    if (lockstep) {
      // The controller flushes its buses in order: waiting on the last one first, the others are
      // ready when it is, so a cycle costs one wake-up, not one per bus.
      const auto& waits = plant.buses();
      for (auto b = waits.rbegin(); b != waits.rend(); ++b) {
        if ((*b)->wait_rt(std::chrono::milliseconds(command_timeout_ms)) !=
            mtrf::hw::WaitResult::kReady)
          ++missed;
      }
    } else {
      next.tv_nsec += static_cast<long>(period_s * 1e9);
      if (next.tv_nsec >= 1'000'000'000) {
        next.tv_nsec -= 1'000'000'000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec woke{};
      clock_gettime(CLOCK_MONOTONIC, &woke);
      worst_late_s = std::max(worst_late_s, static_cast<double>(woke.tv_sec - next.tv_sec) +
                                                (woke.tv_nsec - next.tv_nsec) * 1e-9);
    }
    while (lcm.handleTimeout(0) > 0) {
    }
    if (plant.step(worst_late_s)) worst_late_s = 0;
  }
  std::fprintf(stderr, "sim_bridge: stopped after %s, %lld cycles without commands\n",
               plant.summary().c_str(), static_cast<long long>(missed));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_bridge: %s\n", e.what());
    return 1;
  }
}
