// What the stack costs over raw physics (issue 5): per hand-arm scene, in one run,
//   raw:        mj_step alone, the robot held by gravity compensation;
//   full stack: the real Controller (1 kHz, limiter, PD + MuJoCo gravity, safety) on loopback
//               buses, the virtual motor firmware and MuJoCo, in lockstep, one thread, with a
//               trivial host (a new joint target every policy step of 100 cycles).
// Prints one JSON line per scene: {"scene", "raw_steps_per_s", "policy_steps_per_s",
// "cost_ratio"} with cost_ratio = full-stack time per simulated second / raw time per simulated
// second. Usage: mtrf_bench_sim_throughput [simulated seconds per measurement, default 5]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "mtrf/hw/loopback_bus.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/rt_controller/controller.hpp"
#include "mtrf/rt_controller/controller_config.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"
#include "mtrf/sim_bridge/simulation.hpp"
#include "mtrf/sim_bridge/virtual_firmware.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mtrf;
  const double sim_seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const std::string root = MTRF_SOURCE_DIR;
  const robot::Description d = robot::load_description(root + "/config/robots/dhand_sawyer.yaml");
  const hw::Layout layout = robot::to_hw_layout(d);
  const auto cycles = static_cast<int64_t>(sim_seconds * d.rates.control_hz);
  const int policy_every = d.rates.control_hz / d.rates.policy_hz;

  for (const char* scene : {"valve", "pipe", "lightbulb", "basketball"}) {
    const std::string path = root + "/models/scenes/" + scene + ".xml";
    // Raw physics.
    double raw_s = 0;
    int64_t raw_steps = 0;
    {
      // The robot held by gravity compensation (ctrl = qfrc_bias), so both measurements simulate a
      // robot standing in its workspace, not one collapsing onto the table.
      sim::Simulation sim(path, d);
      const mjModel* m = sim.model();
      mjData* data = sim.data();
      const auto t0 = Clock::now();
      for (; data->time < sim_seconds; ++raw_steps) {
        for (int a = 0; a < m->nu; ++a)
          data->ctrl[a] = data->qfrc_bias[m->jnt_dofadr[m->actuator_trnid[2 * a]]];
        mj_step(m, data);
      }
      raw_s = seconds_since(t0);
    }
    // Full stack.
    sim::Simulation sim(path, d);
    std::vector<std::unique_ptr<hw::LoopbackBus>> owned;
    std::vector<hw::Bus*> ctrl_ends, sim_ends;
    for (const auto& b : layout.buses) {
      auto [c, s] = hw::LoopbackBus::make_pair(256, b.spec.name);
      ctrl_ends.push_back(c.get());
      sim_ends.push_back(s.get());
      owned.push_back(std::move(c));
      owned.push_back(std::move(s));
    }
    sim::FirmwareConfig fw_config;
    for (const auto& j : d.joints)
      fw_config.motors.push_back(
          sim::MotorModel::for_joint(j.limits.torque_Nm, j.limits.temperature_max_C));
    sim::VirtualFirmware firmware(layout, sim_ends, fw_config);
    rt::MjcfModel model(d.resolve_path(d.models.kinematics_mjcf), d);
    rt::MujocoGravity gravity(model);
    rt::JointBus joint_bus(layout, ctrl_ends);
    auto channels = std::make_unique<rt::ControllerChannels>();
    rt::Controller controller(rt::make_controller_config(d), joint_bus, gravity, *channels);
    const double period_s = 1.0 / d.rates.control_hz;
    int64_t now_ns = 0;
    auto cycle = [&] {
      controller.step_rt(now_ns, 0);
      firmware.receive_rt(sim.time_s());
      sim.step(firmware, period_s);
      firmware.reply_rt(sim.q(), sim.qd(), sim.tau(), false);
      now_ns += static_cast<int64_t>(std::llround(period_s * 1e9));
      safety::Event e;
      while (channels->events.pop(e)) {
      }
      rt::CycleSample s;
      while (channels->samples.pop(s)) {
      }
    };
    // Home and start a session first (not timed), then the timed run.
    for (int i = 0; i < 20000 && controller.mode() != safety::Mode::Idle; ++i) cycle();
    channels->commands.push({safety::Verb::StartSession, 1});
    cycle();
    rt::TargetSet t;
    t.session_id = 1;
    for (std::size_t j = 0; j < d.joints.size(); ++j) t.follow[j] = 1;
    const auto t0 = Clock::now();
    for (int64_t k = 0; k < cycles; ++k) {
      if (k % policy_every == 0) {  // the trivial host: a small sinusoid on every joint
        for (std::size_t j = 0; j < d.joints.size(); ++j) {
          t.q_target_rad[j] =
              d.joints[j].home_rad +
              0.05 * std::sin(0.1 * static_cast<double>(k / policy_every) + static_cast<double>(j));
        }
        t.action_seq = k;
        t.received_ns = now_ns;
        channels->targets.write(t);
      }
      cycle();
    }
    const double full_s = seconds_since(t0);
    const double raw_per_sim_s = raw_s / sim_seconds;
    const double full_per_sim_s = full_s / (static_cast<double>(cycles) * period_s);
    std::printf(
        "{\"scene\": \"%s\", \"raw_steps_per_s\": %.0f, \"policy_steps_per_s\": %.1f, "
        "\"cost_ratio\": %.2f, \"mode\": \"%s\"}\n",
        scene, static_cast<double>(raw_steps) / raw_s,
        static_cast<double>(cycles / policy_every) / full_s, full_per_sim_s / raw_per_sim_s,
        safety::to_string(controller.mode()));
  }
  return 0;
}
