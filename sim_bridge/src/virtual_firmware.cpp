#include "mtrf/sim_bridge/virtual_firmware.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace mtrf::sim {

namespace fault = hw::protocol::fault;
using hw::protocol::AckStatus;
using hw::protocol::Verb;

VirtualFirmware::VirtualFirmware(const hw::Layout& layout, std::vector<hw::Bus*> buses,
                                 FirmwareConfig config)
    : layout_(&layout), buses_(std::move(buses)), config_(std::move(config)) {
  const std::size_t n = layout.joint_count();
  if (buses_.size() != layout.buses.size() || config_.motors.size() != n) {
    throw std::invalid_argument("VirtualFirmware: " + std::to_string(buses_.size()) +
                                " buses and " + std::to_string(config_.motors.size()) +
                                " motors for a layout of " + std::to_string(layout.buses.size()) +
                                " buses and " + std::to_string(n) + " joints");
  }
  commands_.resize(n);
  replies_.resize(n);
  last_command_s_.assign(n, 0.0);
  timeout_latched_s_.assign(n, std::numeric_limits<double>::quiet_NaN());
  have_command_.assign(n, 0);
  enabled_.assign(n, 0);
  faults_.assign(n, fault::kDisabled);
  saturated_.assign(n, 0);
  zero_offset_rad_.assign(n, 0.0);
  spike_.assign(n, 0.0);
  temperature_.resize(n);
  counter_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    temperature_[j] = config_.motors[j].ambient_C;
    counter_[j] = static_cast<uint8_t>(17 * j + 3);  // any start value is legal (§6.3)
  }
  for (const hw::BusLayout& b : layout.buses) answer_.emplace_back(b.groups.size(), 0);
}

bool VirtualFirmware::timed_out(std::size_t j, double now_s) const {
  return have_command_[j] == 0 || now_s - last_command_s_[j] > config_.command_timeout_s;
}

void VirtualFirmware::manage_rt(std::size_t bus, const hw::Frame& f) {
  uint8_t node = 0;
  Verb verb{};
  if (!hw::decode_management_rt(f, node, verb).ok()) {
    ++frames_refused_;
    return;
  }
  for (uint16_t j : layout_->buses[bus].joints) {
    if (node != hw::protocol::kBroadcastNode && layout_->joints[j].node_id != node) continue;
    AckStatus status = AckStatus::kOk;
    const bool cause_present = temperature_[j] > config_.motors[j].temperature_limit_C;
    switch (verb) {
      case Verb::kEnable:
      case Verb::kClearFaults:
        if (cause_present) {
          status = AckStatus::kFaultPersists;
          break;
        }
        faults_[j] &= static_cast<uint8_t>(~fault::kLatchedMask);
        timeout_latched_s_[j] = std::numeric_limits<double>::quiet_NaN();
        if (verb == Verb::kEnable) {
          enabled_[j] = 1;
          faults_[j] &= static_cast<uint8_t>(~fault::kDisabled);
          have_command_[j] = 0;  // zero torque until the next valid command
        }
        break;
      case Verb::kDisable:
        enabled_[j] = 0;
        faults_[j] |= fault::kDisabled;
        break;
      case Verb::kSetZero:
        if (enabled_[j] != 0) {
          status = AckStatus::kRejectedWhileEnabled;
        } else {
          zero_offset_rad_[j] += replies_[j].position_rad;  // the last reported position becomes 0
        }
        break;
    }
    hw::Frame ack;
    hw::encode_management_ack_rt(layout_->joints[j].node_id, verb, status, faults_[j], ack);
    buses_[bus]->send_rt(ack);
  }
}

int VirtualFirmware::receive_rt(double now_s) {
  int accepted = 0;
  hw::Frame f;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    while (buses_[b]->receive_rt(f) == hw::RxResult::kFrame) {
      if (f.id() < hw::protocol::kGroupCommandBase) {
        manage_rt(b, f);
        continue;
      }
      const hw::DecodeResult r = hw::decode_command_rt(*layout_, b, f, commands_);
      if (r.status != hw::DecodeStatus::kOk && r.status != hw::DecodeStatus::kOutOfRange) {
        ++frames_refused_;
        continue;
      }
      ++accepted;
      ++commands_received_;
      const auto& group = layout_->buses[b].groups[static_cast<std::size_t>(r.group)];
      uint8_t& owed = answer_[b][static_cast<std::size_t>(r.group)];
      if (owed < UINT8_MAX) ++owed;
      for (uint16_t j : group.joints) {
        last_command_s_[j] = now_s;
        have_command_[j] = 1;
        if (r.status == hw::DecodeStatus::kOutOfRange) saturated_[j] = fault::kCommandSaturated;
      }
    }
  }
  return accepted;
}

void VirtualFirmware::torques_rt(const double* q_rad, const double* qd_rad_s, double now_s,
                                 double* tau_Nm) {
  for (std::size_t j = 0; j < commands_.size(); ++j) {
    tau_Nm[j] = 0.0;
    if (enabled_[j] == 0) continue;
    if (temperature_[j] > config_.motors[j].temperature_limit_C)
      faults_[j] |= fault::kOverTemperature;
    if (have_command_[j] != 0 && timed_out(j, now_s) &&
        (faults_[j] & fault::kCommandTimeout) == 0) {
      faults_[j] |= fault::kCommandTimeout;
      timeout_latched_s_[j] = now_s;
    }
    if ((faults_[j] & fault::kLatchedMask) != 0 || have_command_[j] == 0) continue;
    const hw::JointCommand& c = commands_[j];
    const double q = q_rad[j] - zero_offset_rad_[j];
    const double tau = c.kp_Nm_per_rad * (c.position_rad - q) +
                       c.kd_Nm_s_per_rad * (c.velocity_rad_s - qd_rad_s[j]) + c.torque_ff_Nm;
    const double limit =
        std::min(config_.motors[j].torque_limit_Nm, layout_->scale[j].torque_max_Nm);
    tau_Nm[j] = std::clamp(tau, -limit, limit);
    if (tau_Nm[j] != tau) saturated_[j] = fault::kCommandSaturated;
  }
}

void VirtualFirmware::heat_rt(const double* tau_Nm, double dt_s) {
  for (std::size_t j = 0; j < temperature_.size(); ++j) {
    const MotorModel& m = config_.motors[j];
    const double steady = m.ambient_C + m.heating_C_per_Nm2 * tau_Nm[j] * tau_Nm[j];
    temperature_[j] += (steady - temperature_[j]) * dt_s / m.thermal_time_constant_s;
  }
}

void VirtualFirmware::reply_rt(const double* q_rad, const double* qd_rad_s, const double* tau_Nm,
                               bool reply_all) {
  for (std::size_t j = 0; j < replies_.size(); ++j) {
    hw::JointReply& r = replies_[j];
    r.position_rad = q_rad[j] - zero_offset_rad_[j] + spike_[j];
    r.velocity_rad_s = qd_rad_s[j];
    r.torque_Nm = tau_Nm[j];
    r.temperature_C = temperature_[j];
  }
  hw::Frame f;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const auto& groups = layout_->buses[b].groups;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const int owed = reply_all ? std::max<int>(1, answer_[b][g]) : answer_[b][g];
      answer_[b][g] = 0;
      for (int k = 0; k < owed; ++k) {  // one reply per command, each with its own counter
        for (uint16_t j : groups[g].joints) {
          replies_[j].faults = static_cast<uint8_t>(faults_[j] | saturated_[j]);
          replies_[j].counter = ++counter_[j];
        }
        if (hw::encode_reply_rt(*layout_, b, g, replies_, f) == hw::EncodeStatus::kNonFinite) {
          ++frames_refused_;
          continue;
        }
        buses_[b]->send_rt(f);
      }
      for (uint16_t j : groups[g].joints) saturated_[j] = 0;
    }
    buses_[b]->flush_rt();
  }
}

}  // namespace mtrf::sim
