#include "mtrf/sim_bridge/plant.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_bindings/bindings.hpp"

namespace mtrf::sim {
namespace {

FirmwareConfig firmware_config(const robot::Description& d) {
  FirmwareConfig c;
  c.command_timeout_s = d.watchdogs.motor_timeout_ms / 1000.0;
  for (const auto& j : d.joints)
    c.motors.push_back(
        MotorModel::for_joint(j.limits.torque_Nm, j.limits.temperature_max_C, j.holding_brake_Nm));
  return c;
}

std::vector<std::unique_ptr<FaultyBus>> wrap(const std::vector<hw::Bus*>& buses, uint32_t seed) {
  std::vector<std::unique_ptr<FaultyBus>> out;
  for (hw::Bus* b : buses)
    out.push_back(std::make_unique<FaultyBus>(*b, seed + static_cast<uint32_t>(out.size())));
  return out;
}

template <class T>
std::vector<T*> pointers(const std::vector<std::unique_ptr<T>>& owned) {
  std::vector<T*> out;
  for (const auto& p : owned) out.push_back(p.get());
  return out;
}

}  // namespace

Plant::Plant(const robot::Description& d, const hw::Layout& layout, const std::string& scene_path,
             const std::vector<hw::Bus*>& buses, const PlantConfig& config, lcm::LCM& lcm)
    : d_(&d),
      lcm_(&lcm),
      faulty_(wrap(buses, config.seed)),
      faulty_ptrs_(pointers(faulty_)),
      firmware_buses_(faulty_ptrs_.begin(), faulty_ptrs_.end()),
      sim_(scene_path, d),
      firmware_(layout, firmware_buses_, firmware_config(d)),
      commands_(layout, faulty_ptrs_, firmware_, sim_),
      schedule_(config.faults_path.empty() ? FaultSchedule::from_string("faults: []", "(none)")
                                           : FaultSchedule::load(config.faults_path)),
      mocap_(sim_, config.mocap, config.seed),
      message_layout_(robot::to_message_layout(d)),
      mocap_channel_(msg::channel(d.id, msg::kChannelMocap)),
      sim_state_channel_(msg::channel(d.id, msg::kChannelSimState)),
      period_s_(1.0 / d.rates.control_hz),
      mocap_every_(d.rates.control_hz / d.rates.mocap_hz),
      // The whole MuJoCo state every policy period (1/policy_hz of simulated time; while paused
      // at the same cadence of control periods with the time standing still): evaluation
      // archives these as start states and restores one by sending it back as a set_state.
      sim_state_every_(d.rates.control_hz / d.rates.policy_hz),
      timeout_reported_(d.joints.size(), 0) {
  message_layout_.sim_nq = sim_.model()->nq;
  message_layout_.sim_nv = sim_.model()->nv;
  sim_command_subscription_ =
      lcm_->subscribe(msg::channel(d.id, msg::kChannelSimCommand), &Plant::on_sim_command, this);
  sim_command_subscription_->setQueueCapacity(64);
}

Plant::~Plant() {
  lcm_->unsubscribe(sim_command_subscription_);
}

// Validated, then applied; refusals are counted and said once each.
void Plant::on_sim_command(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  sim_command_t c;
  const msg::Verdict v = msg::decode_and_validate(
      rbuf->data, static_cast<std::size_t>(rbuf->data_size), message_layout_, c);
  const std::string why = v ? commands_.apply(c, sim_.time_s()) : v.reason();
  if (!why.empty()) {
    ++refused_commands_;
    std::fprintf(stderr, "sim_bridge: SIM_COMMAND refused: %s\n", why.c_str());
  }
}

bool Plant::step(double worst_late_s) {
  while (const sim_command_t* c = schedule_.due(sim_.time_s())) {
    if (const std::string why = commands_.apply(*c, sim_.time_s()); !why.empty()) {
      std::fprintf(stderr, "sim_bridge: scheduled fault at %.3f s refused: %s\n", sim_.time_s(),
                   why.c_str());
    }
  }
  commands_.tick(sim_.time_s());
  for (FaultyBus* f : faulty_ptrs_) f->set_time(sim_.time_s());
  firmware_.receive_rt(sim_.time_s());
  if (commands_.paused()) {
    sim_.hold(firmware_, period_s_);
  } else {
    sim_.step(firmware_, period_s_);
  }
  if (sim_.has_nan())
    throw std::runtime_error("physics diverged (NaN) at t = " + std::to_string(sim_.time_s()) +
                             " s");
  firmware_.reply_rt(sim_.q(), sim_.qd(), sim_.tau(), false);
  report_motor_timeouts();
  ++cycle_;
  if (cycle_ % mocap_every_ == 0 && !commands_.mocap_dropout())
    mocap_.capture(sim_, sim_.time_s(), msg::utime_now());
  while (auto m = mocap_.due(sim_.time_s())) {
    m->utime = msg::utime_now();
    lcm_->publish(mocap_channel_, &*m);
  }
  if (cycle_ % sim_state_every_ == 0) {
    sim_command_t record = state_record(sim_);
    record.utime = msg::utime_now();
    record.seq = sim_state_seq_++;
    record.duration_s = worst_late_s;
    lcm_->publish(sim_state_channel_, &record);
    return true;
  }
  return false;
}

// The motor watchdog reported as it trips (docs/safety.md "Motor side"): one line per joint that
// latches COMMAND_TIMEOUT, with the sim times of its last command and of the latch (the motors'
// clock; resolution one physics step) and the wall clock at the report.
void Plant::report_motor_timeouts() {
  for (std::size_t j = 0; j < d_->joints.size(); ++j) {
    const double latched_s = firmware_.command_timeout_latched_s(static_cast<int>(j));
    if (std::isnan(latched_s)) {
      timeout_reported_[j] = 0;
    } else if (timeout_reported_[j] == 0) {
      timeout_reported_[j] = 1;
      const double last_s = firmware_.last_command_s(static_cast<int>(j));
      std::fprintf(stderr,
                   "sim_bridge: motor '%s' latched COMMAND_TIMEOUT at t = %.6f s, %.3f ms after "
                   "its last command at t = %.6f s (utime %lld); zero torque until ENABLE\n",
                   d_->joints[j].name.c_str(), latched_s, (latched_s - last_s) * 1000.0, last_s,
                   static_cast<long long>(msg::utime_now()));
    }
  }
}

std::string Plant::summary() const {
  char text[320];
  std::snprintf(text, sizeof text,
                "%lld periods (%.3f s simulated), %lld MuJoCo warnings, %lld faults injected, "
                "%lld set_state used (evaluation only), %lld sim commands refused",
                static_cast<long long>(cycle_), sim_.time_s(),
                static_cast<long long>(mujoco_warning_count()),
                static_cast<long long>(commands_.faults_injected()),
                static_cast<long long>(commands_.set_state_count()),
                static_cast<long long>(refused_commands_));
  return text;
}

}  // namespace mtrf::sim
