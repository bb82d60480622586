#include "mtrf/sim_robot/in_process_robot.hpp"

#include <cstdio>
#include <stdexcept>

#include "mtrf/hw/loopback_bus.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/rt_controller/comms.hpp"
#include "mtrf/rt_controller/config_check.hpp"
#include "mtrf/rt_controller/controller.hpp"
#include "mtrf/rt_controller/controller_config.hpp"
#include "mtrf/rt_controller/joint_bus.hpp"
#include "mtrf/rt_controller/kinematic_model.hpp"
#include "mtrf/rt_controller/run_loop.hpp"
#include "mtrf/sim_bridge/plant.hpp"

namespace mtrf::sim_robot {
namespace {

// The controller's side has the queue a controller's bus driver has; the firmware answers every
// cycle, so a few cycles' frames are the most that ever wait.
constexpr std::size_t kLoopbackFrames = 256;

std::string channel(const robot::Description& d, std::string_view name) {
  return msg::channel(d.id, name);
}

}  // namespace

// What rt_controller's and sim_bridge's main() build, on loopback buses and the in-memory LCM.
struct InProcessRobot::Stack {
  Stack(const robot::Description& d, const InProcessConfig& config, lcm::LCM& lcm)
      : layout(robot::to_hw_layout(d)),
        buses(make_buses(layout)),
        plant(d, layout, config.scene_path, ends(1), plant_config(config), lcm),
        model(d.resolve_path(d.models.kinematics_mjcf), d),
        kinematics(model, d),
        gravity(model),
        joint_bus(layout, ends(0)),
        channels(std::make_unique<rt::ControllerChannels>()),
        controller(rt::make_controller_config(d), joint_bus, gravity, *channels),
        comms(d, *channels, kinematics, comms_config(lcm)) {}

  static std::vector<std::unique_ptr<hw::LoopbackBus>> make_buses(const hw::Layout& layout) {
    std::vector<std::unique_ptr<hw::LoopbackBus>> out;
    for (const auto& b : layout.buses) {
      auto [controller_end, sim_end] = hw::LoopbackBus::make_pair(kLoopbackFrames, b.spec.name);
      out.push_back(std::move(controller_end));
      out.push_back(std::move(sim_end));
    }
    return out;
  }
  // side 0: the controller's ends, 1: the firmware's, in the description's bus order.
  std::vector<hw::Bus*> ends(std::size_t side) const {
    std::vector<hw::Bus*> out;
    for (std::size_t i = side; i < buses.size(); i += 2) out.push_back(buses[i].get());
    return out;
  }
  static sim::PlantConfig plant_config(const InProcessConfig& c) {
    sim::PlantConfig p;
    p.seed = c.seed;
    p.mocap = c.mocap;
    p.faults_path = c.faults_path;
    return p;
  }
  static rt::CommsConfig comms_config(lcm::LCM& lcm) {
    rt::CommsConfig c;
    c.lcm = &lcm;  // unauthenticated: host and controller share this process's memory
    return c;
  }

  hw::Layout layout;
  std::vector<std::unique_ptr<hw::LoopbackBus>> buses;
  sim::Plant plant;
  rt::MjcfModel model;
  rt::Kinematics kinematics;
  rt::MujocoGravity gravity;
  rt::JointBus joint_bus;
  std::unique_ptr<rt::ControllerChannels> channels;
  rt::Controller controller;
  rt::Comms comms;
};

InProcessRobot::InProcessRobot(robot::Description d, lcm::LCM& host_lcm, InProcessConfig config)
    : d_(std::move(d)), config_(std::move(config)), host_lcm_(&host_lcm) {
  const rt::ConfigCheck check = rt::check_config(d_.source_path);
  if (!check.ok)
    throw std::runtime_error("in-process robot: configuration refused: " + check.report);
  if (!stack_lcm_.good()) throw std::runtime_error("in-process robot: cannot open LCM memq://");
  if (config_.mirror) {
    mirror_lcm_ = std::make_unique<lcm::LCM>(config_.mirror_url);
    if (!mirror_lcm_->good())
      throw std::runtime_error("in-process robot: cannot open LCM on '" + config_.mirror_url +
                               "' (multicast route missing? see scripts/netns-run)");
  }
  stack_ = std::make_unique<Stack>(d_, config_, stack_lcm_);
  for (std::string_view name :
       {msg::kChannelObservation, msg::kChannelControllerStatus, msg::kChannelSafetyEvent,
        msg::kChannelMocap, msg::kChannelSimState})
    stack_lcm_.subscribe(channel(d_, name), &InProcessRobot::to_host, this);
  for (std::string_view name : {msg::kChannelAction, msg::kChannelCommand, msg::kChannelSimCommand})
    host_side_subscriptions_.push_back(
        host_lcm_->subscribe(channel(d_, name), &InProcessRobot::to_stack, this));
  if (mirror_lcm_) {
    for (std::string_view name :
         {msg::kChannelObservation, msg::kChannelState, msg::kChannelControllerStatus,
          msg::kChannelSafetyEvent, msg::kChannelMocap, msg::kChannelSimState})
      stack_lcm_.subscribe(channel(d_, name), &InProcessRobot::to_mirror, this);
    host_side_subscriptions_.push_back(
        host_lcm_->subscribe(channel(d_, msg::kChannelTraining), &InProcessRobot::to_mirror, this));
  }
  std::fprintf(stderr, "sim_robot: %s in process on %s, %zu joints, lockstep%s\n", d_.id.c_str(),
               config_.scene_path.c_str(), d_.joints.size(),
               mirror_lcm_ ? ", telemetry mirrored to LCM" : "");
  thread_ = std::thread([this] { run_stack(); });
}

InProcessRobot::~InProcessRobot() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  for (lcm::Subscription* s : host_side_subscriptions_) host_lcm_->unsubscribe(s);
}

void InProcessRobot::run_stack() {
  Stack& s = *stack_;
  rt::LoopOptions options;
  options.action_timeout_ms = config_.action_timeout_ms;
  options.step_plant = [&s] { s.plant.step(); };
  std::string how;
  try {
    const rt::LoopResult r =
        rt::run_lockstep(d_, s.controller, s.comms, *s.channels, s.joint_bus, options, stop_);
    how = r.message;
  } catch (const std::exception& e) {
    how = std::string("stopped: ") + e.what();
  }
  // Soft stop, as rt_controller's: every motor to DISABLED before the stack goes away.
  s.joint_bus.broadcast_rt(hw::protocol::Verb::kDisable);
  for (std::size_t b = 0; b < s.joint_bus.bus_count(); ++b) s.joint_bus.bus(b).flush_rt();
  std::fprintf(stderr, "sim_robot: %s; sim_bridge: stopped after %s; controller in mode %s\n",
               how.c_str(), s.plant.summary().c_str(), safety::to_string(s.controller.mode()));
  finished_.store(true);
}

void InProcessRobot::to_host(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  host_lcm_->publish(channel, rbuf->data, rbuf->data_size);
}

void InProcessRobot::to_stack(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  stack_lcm_.publish(channel, rbuf->data, rbuf->data_size);
}

void InProcessRobot::to_mirror(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  mirror_lcm_->publish(channel, rbuf->data, rbuf->data_size);
}

}  // namespace mtrf::sim_robot
