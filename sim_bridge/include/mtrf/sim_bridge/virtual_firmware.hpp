#pragma once
// The motor side of docs/can_protocol.md, in software: what sim_bridge runs for every joint so
// the unchanged rt_controller drives simulated motors over a virtual bus. Physics-agnostic: the
// caller gives the measured state each physics step and applies the torques it gets back.
//
// Per axis (protocol §6, §8): DISABLED after power-up; ENABLE/DISABLE/SET_ZERO/CLEAR_FAULTS with
// acknowledgements; on each valid command tau = kp (q* - q) + kd (qd* - qd) + tau_ff, clamped to
// the wire class and the motor's own limit; the 25 ms command watchdog (zero torque, latched
// COMMAND_TIMEOUT); replies quantized by the codec with a rolling counter; a first-order
// temperature model; injectable fault bits. The *_rt calls allocate nothing.

#include <cstdint>
#include <vector>

#include "mtrf/hw/bus.hpp"
#include "mtrf/hw/codec.hpp"
#include "mtrf/hw/layout.hpp"

namespace mtrf::sim {

struct MotorModel {
  double torque_limit_Nm = 1.0;       // the motor's own limit (robot description torque_Nm)
  double temperature_limit_C = 80.0;  // OVER_TEMPERATURE above this (latched)
  double ambient_C = 25.0;
  // First-order thermal model: dT/dt = (heating_C_per_s_per_Nm2 * tau^2 - (T - ambient)) /
  // time_constant.
  double heating_C_per_Nm2 = 2.0;  // steady-state rise per N·m² of held torque
  double thermal_time_constant_s = 60.0;
  // Spring-applied holding brake (robot description holding_brake_Nm; 0 = none): engaged while
  // the drive has shut its output stage down for a fault of its own (kBrakingFaults: power lost,
  // a driver, encoder or over-temperature fault), released once the drive is cleared. A drive
  // that is merely disabled or timed out on a command gap leaves the joint free.
  double holding_brake_Nm = 0.0;

  // A motor sized for its joint: holding the full torque settles 40 °C above ambient, so a joint
  // that holds its limit for minutes reaches the limit, and normal loads stay well below it.
  static MotorModel for_joint(double torque_limit_Nm, double temperature_limit_C,
                              double holding_brake_Nm = 0.0) {
    MotorModel m;
    m.torque_limit_Nm = torque_limit_Nm;
    m.holding_brake_Nm = holding_brake_Nm;
    m.temperature_limit_C = temperature_limit_C;
    m.heating_C_per_Nm2 = 40.0 / (torque_limit_Nm * torque_limit_Nm);
    return m;
  }
};

struct FirmwareConfig {
  double command_timeout_s = 0.025;  // protocol §6.4
  std::vector<MotorModel> motors;    // one per joint, layout order
};

class VirtualFirmware {
 public:
  // `buses[i]` is the sim end of layout.buses[i]. Throws std::invalid_argument on size mismatch.
  VirtualFirmware(const hw::Layout& layout, std::vector<hw::Bus*> buses, FirmwareConfig config);

  // Handles every frame received since the last call: commands and management, at sim time now_s.
  // Returns the number of command frames accepted.
  int receive_rt(double now_s);
  // The torque each motor applies now (protocol §6.1): zero when disabled, faulted or timed out.
  // q_rad/qd_rad_s are the true joint states (before the node's zero offset).
  void torques_rt(const double* q_rad, const double* qd_rad_s, double now_s, double* tau_Nm);
  // Advances the thermal model by dt_s with the torques applied.
  void heat_rt(const double* tau_Nm, double dt_s);
  // Sends one reply per group answered this cycle (a group whose command arrived since the last
  // call), with the measured state quantized on the wire; then flushes every bus. With
  // reply_all = true every group answers (start-up: disabled axes still reply, §6.2).
  void reply_rt(const double* q_rad, const double* qd_rad_s, const double* tau_Nm, bool reply_all);

  // Fault injection: bits OR-ed into the joint's fault byte (latched bits stay until cleared).
  void inject_fault_bits(int joint, uint8_t bits) {
    faults_[static_cast<std::size_t>(joint)] |= bits;
  }
  // Adds an offset to the position the joint reports (encoder spike), 0 to clear.
  void set_encoder_offset(int joint, double offset_rad) {
    spike_[static_cast<std::size_t>(joint)] = offset_rad;
  }

  bool enabled(int joint) const { return enabled_[static_cast<std::size_t>(joint)] != 0; }
  uint8_t fault_bits(int joint) const { return faults_[static_cast<std::size_t>(joint)]; }
  double temperature_C(int joint) const { return temperature_[static_cast<std::size_t>(joint)]; }
  // The drive faults that engage the brake: every latched fault but a command gap's.
  static constexpr uint8_t kBrakingFaults = static_cast<uint8_t>(
      hw::protocol::fault::kLatchedMask & ~hw::protocol::fault::kCommandTimeout);
  // The static torque the joint's holding brake applies now [N·m]: its rating while the drive is
  // shut down by a fault (kBrakingFaults), else 0 (the brake is released).
  double brake_Nm(int joint) const {
    const auto j = static_cast<std::size_t>(joint);
    return (faults_[j] & kBrakingFaults) != 0 ? config_.motors[j].holding_brake_Nm : 0.0;
  }
  // The motor watchdog's time stamps (sim time, s), for sim_bridge's log: when the joint's last
  // valid command arrived (receive_rt's now_s), and when it latched COMMAND_TIMEOUT (torques_rt's
  // now_s, so resolution one physics step; NaN while not latched: cleared by ENABLE/CLEAR_FAULTS).
  double last_command_s(int joint) const {
    return last_command_s_[static_cast<std::size_t>(joint)];
  }
  double command_timeout_latched_s(int joint) const {
    return timeout_latched_s_[static_cast<std::size_t>(joint)];
  }
  uint64_t commands_received() const { return commands_received_; }
  uint64_t frames_refused() const { return frames_refused_; }

 private:
  void manage_rt(std::size_t bus, const hw::Frame& f);
  bool timed_out(std::size_t j, double now_s) const;

  const hw::Layout* layout_;
  std::vector<hw::Bus*> buses_;
  FirmwareConfig config_;
  std::vector<hw::JointCommand> commands_;
  std::vector<hw::JointReply> replies_;
  std::vector<double> last_command_s_;
  std::vector<double> timeout_latched_s_;
  std::vector<uint8_t> have_command_;
  std::vector<uint8_t> enabled_;
  std::vector<uint8_t> faults_;          // latched + state bits
  std::vector<uint8_t> saturated_;       // COMMAND_SATURATED for the next reply
  std::vector<double> zero_offset_rad_;  // SET_ZERO
  std::vector<double> spike_;
  std::vector<double> temperature_;
  std::vector<uint8_t> counter_;
  // Per bus, per group: commands received since the last reply_rt, each owed its own reply
  // (docs/can_protocol.md §6: a reply to every command).
  std::vector<std::vector<uint8_t>> answer_;
  uint64_t commands_received_ = 0;
  uint64_t frames_refused_ = 0;
};

}  // namespace mtrf::sim
