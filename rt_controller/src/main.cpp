// rt_controller: the hard real-time joint controller process (docs/design.md §4, §6).
//
//   rt_controller --robot config/robots/dhand_sawyer.yaml --check-config
//   rt_controller --robot FILE --bus socketcan --auth-key /etc/mtrf/key --require-rt   (robot)
//   rt_controller --robot FILE --bus shm --lockstep --no-auth                         (sim)

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "mtrf/hw/open_bus.hpp"
#include "mtrf/hw/shm_bus.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/rt_controller/comms.hpp"
#include "mtrf/rt_controller/config_check.hpp"
#include "mtrf/rt_controller/controller_config.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"
#include "mtrf/rt_controller/run_loop.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int /*signal*/) {
  g_stop.store(true);
}

int run(int argc, char** argv) {
  CLI::App app{"rt_controller: hard real-time joint controller (1 kHz PD, limiter, safety)"};
  std::string robot_path, robot_id, bus_kind = "shm", lcm_url, key_path;
  bool check_only = false, lockstep = false, no_auth = false, require_rt = false;
  int rt_priority = 80, rt_cpu = -1;
  int64_t max_cycles = -1;
  app.add_option("--robot", robot_path, "robot description YAML (config/robots/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option(
      "--robot-id", robot_id,
      "serve this robot id instead of the description's (several sim robots of one kind)");
  app.add_flag("--check-config", check_only,
               "validate the robot description, print the bus-load budget and exit (0: ok)");
  app.add_option("--bus", bus_kind, "motor bus backend: shm (sim_bridge) or socketcan (robot)")
      ->check(CLI::IsMember({"shm", "socketcan"}));
  app.add_flag("--lockstep", lockstep, "sim only: the virtual bus is the clock (deterministic)");
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--auth-key", key_path, "HMAC key file (mode 0600) for ACTION and COMMAND");
  app.add_flag("--no-auth", no_auth, "accept unauthenticated ACTION/COMMAND (sim and tests only)");
  app.add_flag("--require-rt", require_rt, "exit if SCHED_FIFO/mlockall/affinity cannot be set");
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of the RT thread")
      ->check(CLI::Range(1, 99));
  app.add_option("--rt-cpu", rt_cpu, "CPU to pin the RT thread to (-1: any)");
  app.add_option("--max-cycles", max_cycles, "stop after this many control cycles (tests)");
  CLI11_PARSE(app, argc, argv);

  const mtrf::rt::ConfigCheck check = mtrf::rt::check_config(robot_path);
  std::fputs(check.report.c_str(), check_only ? stdout : stderr);
  if (!check.ok) {
    std::fprintf(stderr, "rt_controller: configuration refused: %s\n", robot_path.c_str());
    return 1;
  }
  if (check_only) return 0;
  if (no_auth == !key_path.empty()) {
    std::fprintf(stderr,
                 "rt_controller: choose --auth-key FILE or, for sim and tests, --no-auth\n");
    return 2;
  }
  // Before any bus is opened: an unreadable, short or group/other-readable key refuses the start.
  const mtrf::msg::AuthKey key =
      no_auth ? mtrf::msg::AuthKey::disabled() : mtrf::msg::AuthKey::load(key_path);
  if (lockstep && bus_kind != "shm") {
    std::fprintf(stderr, "rt_controller: --lockstep needs --bus shm (the sim's virtual bus)\n");
    return 2;
  }

  const mtrf::robot::Description d =
      robot_id.empty() ? mtrf::robot::load_description(robot_path)
                       : mtrf::robot::with_id(mtrf::robot::load_description(robot_path), robot_id);
  const mtrf::hw::Layout layout = mtrf::robot::to_hw_layout(d);
  std::vector<std::unique_ptr<mtrf::hw::Bus>> buses;
  std::vector<mtrf::hw::Bus*> bus_ptrs;
  const auto backend = bus_kind == "shm" ? mtrf::hw::Backend::kShm : mtrf::hw::Backend::kSocketCan;
  for (const auto& b : layout.buses) {
    buses.push_back(mtrf::hw::open_bus(b.spec, backend, d.id, mtrf::hw::ShmRole::kController));
    bus_ptrs.push_back(buses.back().get());
  }
  if (lockstep) {
    for (auto& b : buses) {
      auto* shm = dynamic_cast<mtrf::hw::ShmBus*>(b.get());
      if (shm != nullptr && !shm->wait_for_peer(std::chrono::seconds(30))) {
        std::fprintf(stderr, "rt_controller: no sim_bridge on %s within 30 s\n", shm->name());
        return 4;
      }
    }
  }

  mtrf::rt::MjcfModel model(d.resolve_path(d.models.kinematics_mjcf), d);
  mtrf::rt::Kinematics kinematics(model, d);
  mtrf::rt::MujocoGravity gravity(model);
  mtrf::rt::JointBus joint_bus(layout, bus_ptrs);
  auto channels = std::make_unique<mtrf::rt::ControllerChannels>();
  mtrf::rt::Controller controller(mtrf::rt::make_controller_config(d), joint_bus, gravity,
                                  *channels);
  mtrf::rt::CommsConfig comms_config;
  comms_config.lcm_url = lcm_url;
  comms_config.key = key;
  mtrf::rt::Comms comms(d, *channels, kinematics, comms_config);
  // Said at every start and in every CTRL_STATUS (auth_enabled): never off silently.
  if (no_auth) {
    std::fprintf(stderr, "rt_controller: authentication is OFF (--no-auth)\n");
  } else {
    std::fprintf(stderr, "rt_controller: authentication is ON (key %s)\n", key_path.c_str());
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  mtrf::rt::LoopOptions options;
  options.rt.enabled = !lockstep;
  options.rt.priority = rt_priority;
  options.rt.cpu = rt_cpu;
  options.require_rt = require_rt;
  options.max_cycles = max_cycles;
  std::fprintf(stderr, "rt_controller: robot %s, %zu joints, %s bus, %s\n", d.id.c_str(),
               d.joints.size(), bus_kind.c_str(), lockstep ? "lockstep" : "realtime");
  const mtrf::rt::LoopResult r =
      lockstep ? mtrf::rt::run_lockstep(d, controller, comms, *channels, joint_bus, options, g_stop)
               : mtrf::rt::run_realtime(d, controller, comms, *channels, options, g_stop);
  // The loops end with a controlled stop (docs/safety.md "Stopping the controller"); then
  // (protocol §8) every motor to DISABLED (zero torque) before the process exits.
  const bool at_rest = controller.stopped_rt();
  joint_bus.broadcast_rt(mtrf::hw::protocol::Verb::kDisable);
  for (std::size_t b = 0; b < joint_bus.bus_count(); ++b) joint_bus.bus(b).flush_rt();
  std::string faults;
  for (int code = 1; code < mtrf::safety::kFaultCodeCount; ++code) {
    if (((controller.last_state().fault_bits >> code) & 1U) != 0) {
      faults += std::string(faults.empty() ? "" : ", ") +
                mtrf::safety::to_string(static_cast<mtrf::safety::FaultCode>(code));
    }
  }
  std::fprintf(stderr, "rt_controller: %s; stopped after %lld cycles in mode %s%s%s, %s\n",
               r.message.c_str(), static_cast<long long>(r.cycles),
               mtrf::safety::to_string(controller.mode()),
               faults.empty() ? "" : ", faults: ", faults.c_str(),
               at_rest ? "the robot at rest" : "the robot not at rest (the stop's time limit)");
  // A shutdown command is not a clean exit: the unit's Restart=on-failure brings the controller
  // back (docs/safety.md "Modes").
  if (r.exit_code == 0 && controller.last_state().shutdown_requested) return 5;
  return r.exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt_controller: %s\n", e.what());
    return 1;
  }
}
