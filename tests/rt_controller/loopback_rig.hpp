#pragma once
// Test rig: the real Controller on LoopbackBus pairs, against the real VirtualFirmware driving a
// simple plant (one rigid inertia with viscous damping per joint, no gravity, semi-implicit
// Euler, 4 substeps per 1 ms cycle). Time is virtual: one cycle() = one control period.

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mtrf/hw/loopback_bus.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/rt_controller/controller.hpp"
#include "mtrf/rt_controller/controller_config.hpp"
#include "mtrf/sim_bridge/virtual_firmware.hpp"

namespace mtrf::rt::testing {

inline std::string robot_path() {
  return std::string(MTRF_SOURCE_DIR) + "/config/robots/dhand_sawyer.yaml";
}

class LoopbackRig {
 public:
  explicit LoopbackRig(const std::string& robot = robot_path())
      : description(robot::load_description(robot)),
        layout(robot::to_hw_layout(description)),
        n(description.joints.size()),
        gravity(static_cast<int>(n)),
        q(n, 0.0),
        qd(n, 0.0),
        tau(n, 0.0),
        inertia(n, 0.0),
        damping(n, 0.0) {
    std::vector<hw::Bus*> ctrl_ends;
    std::vector<hw::Bus*> sim_ends;
    for (const auto& b : layout.buses) {
      auto [c, s] = hw::LoopbackBus::make_pair(256, b.spec.name);
      ctrl_ends.push_back(c.get());
      sim_ends.push_back(s.get());
      owned.push_back(std::move(c));
      owned.push_back(std::move(s));
    }
    joint_bus = std::make_unique<JointBus>(layout, ctrl_ends);
    config = make_controller_config(description);
    controller = std::make_unique<Controller>(config, *joint_bus, gravity, channels);
    sim::FirmwareConfig fw;
    for (const auto& j : description.joints) {
      fw.motors.push_back(
          sim::MotorModel::for_joint(j.limits.torque_Nm, j.limits.temperature_max_C));
    }
    firmware = std::make_unique<sim::VirtualFirmware>(layout, sim_ends, fw);
    // Inertia matched to the joint's gains (closed-loop natural frequency 30 rad/s), light
    // viscous friction: a plant the description's gains are tuned for.
    for (std::size_t j = 0; j < n; ++j) {
      inertia[j] = description.joints[j].gains.kp_Nm_per_rad / (30.0 * 30.0);  // kg·m²
      damping[j] = 0.05 * description.joints[j].gains.kd_Nm_s_per_rad;         // N·m·s/rad
    }
  }

  // One control period: the controller's cycle, then the plant's response to its commands.
  void cycle(int64_t lateness_ns = 0) {
    const auto t0 = std::chrono::steady_clock::now();
    controller->step_rt(now_ns, lateness_ns);
    last_step_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count();
    plant_period(static_cast<double>(now_ns) * 1e-9);
    now_ns += static_cast<int64_t>(std::llround(config.period_s * 1e9));
  }
  // The plant's half of a period starting at t_s: the firmware takes the commands, the joints
  // move one period under its torques (4 substeps), the firmware answers (unless silenced).
  void plant_period(double t_s) {
    if (frames_lost) {
      hw::Frame lost;
      for (std::size_t k = 1; k < owned.size(); k += 2)
        while (owned[k]->receive_rt(lost) == hw::RxResult::kFrame) {
        }
    } else {
      firmware->receive_rt(t_s);
    }
    constexpr int kSubsteps = 4;
    const double h = config.period_s / kSubsteps;
    for (int k = 0; k < kSubsteps; ++k) {
      firmware->torques_rt(q.data(), qd.data(), t_s + k * h, tau.data());
      if (plant_gravity != nullptr) plant_gravity->gravity_rt(q.data(), gravity_Nm.data());
      for (std::size_t j = 0; j < n; ++j) {
        if (j < blocked.size() && blocked[j] != 0) {
          qd[j] = 0.0;
          continue;
        }
        const double g =
            plant_gravity != nullptr && description.joints[j].kind == robot::JointKind::arm
                ? gravity_Nm[j]
                : 0.0;
        qd[j] += h * (tau[j] - g + external_Nm_per_joint(j) - damping[j] * qd[j]) / inertia[j];
        q[j] += h * qd[j];
      }
    }
    firmware->heat_rt(tau.data(), config.period_s);
    if (replying && !frames_lost) firmware->reply_rt(q.data(), qd.data(), tau.data(), false);
    if (silent_bus >= 0) {  // its replies never reach the controller
      hw::Frame lost;
      while (owned[2 * static_cast<std::size_t>(silent_bus)]->receive_rt(lost) ==
             hw::RxResult::kFrame) {
      }
    }
  }
  void run_for(double seconds) {
    const auto cycles = static_cast<int64_t>(std::llround(seconds / config.period_s));
    for (int64_t i = 0; i < cycles; ++i) cycle();
  }
  // Runs until `done()` or `seconds` elapse; returns the seconds it took, or -1 on timeout.
  template <class Pred>
  double run_until(Pred done, double seconds) {
    const auto cycles = static_cast<int64_t>(std::llround(seconds / config.period_s));
    for (int64_t i = 0; i < cycles; ++i) {
      cycle();
      if (done()) return static_cast<double>(i + 1) * config.period_s;
    }
    return -1.0;
  }

  void command(safety::Verb verb, int64_t session) { channels.commands.push({verb, session}); }
  // Sends targets for every joint from `q_target`; follow all joints unless told otherwise.
  void target(const std::vector<double>& q_target, int64_t session, int64_t seq,
              const std::vector<uint8_t>* follow = nullptr) {
    TargetSet t;
    t.session_id = session;
    t.action_seq = seq;
    t.received_ns = now_ns;
    for (std::size_t j = 0; j < n; ++j) {
      t.q_target_rad[j] = q_target[j];
      t.follow[j] = follow != nullptr ? (*follow)[j] : 1;
    }
    channels.targets.write(t);
  }
  std::vector<double> home() const {
    std::vector<double> h;
    for (const auto& j : description.joints) h.push_back(j.home_rad);
    return h;
  }
  // Pops every event the controller produced since the last call.
  std::vector<safety::Event> events() {
    std::vector<safety::Event> out;
    safety::Event e;
    while (channels.events.pop(e)) out.push_back(e);
    return out;
  }
  StateSnapshot state() const { return controller->last_state(); }
  safety::Mode mode() const { return controller->mode(); }
  // Starts up, homes and reaches IDLE (asserting nothing: tests check mode()).
  bool bring_up() {
    return run_until([&] { return mode() == safety::Mode::Idle; }, 30.0) > 0;
  }

  double external_Nm_per_joint(std::size_t j) const {
    return j < external_Nm.size() ? external_Nm[j] : 0.0;
  }

  robot::Description description;
  hw::Layout layout;
  std::size_t n;
  std::vector<std::unique_ptr<hw::LoopbackBus>> owned;
  std::unique_ptr<JointBus> joint_bus;
  NoGravity gravity;
  ControllerConfig config;
  ControllerChannels channels;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<sim::VirtualFirmware> firmware;
  std::vector<double> q, qd, tau, inertia, damping;
  std::vector<double> external_Nm;        // disturbance torques on the plant, per joint
  std::vector<uint8_t> blocked;           // joints a contact holds where they are, per joint
  GravityModel* plant_gravity = nullptr;  // gravity the plant feels (arm joints), none by default
  std::vector<double> gravity_Nm = std::vector<double>(64, 0.0);
  int64_t last_step_ns = 0;  // duration of the last controller step_rt()
  bool replying = true;      // false: the motors go silent
  bool frames_lost = false;  // true: every frame on the buses is lost, both ways
  int silent_bus = -1;       // >= 0: the motors on this bus never answer
  int64_t now_ns = 1'000'000'000;
};

}  // namespace mtrf::rt::testing
