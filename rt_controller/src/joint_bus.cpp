#include "mtrf/rt_controller/joint_bus.hpp"

#include <stdexcept>
#include <string>

namespace mtrf::rt {

JointBus::JointBus(const hw::Layout& layout, std::vector<hw::Bus*> buses)
    : layout_(&layout), buses_(std::move(buses)), counters_(layout.buses.size()) {
  if (buses_.size() != layout.buses.size()) {
    throw std::invalid_argument("JointBus: " + std::to_string(buses_.size()) +
                                " buses for a layout of " + std::to_string(layout.buses.size()));
  }
  joint_of_node_.assign(layout.buses.size() * 128, -1);
  for (std::size_t b = 0; b < layout.buses.size(); ++b) {
    if (buses_[b] == nullptr)
      throw std::invalid_argument("JointBus: bus " + layout.buses[b].spec.name + " is null");
    decoders_.emplace_back(layout, b);
    for (uint16_t j : layout.buses[b].joints) {
      joint_of_node_[b * 128 + layout.joints[j].node_id] = static_cast<int16_t>(j);
    }
  }
}

void JointBus::read_rt(std::span<hw::JointReply> replies, std::span<bool> replied,
                       std::span<bool> enabled_ack) {
  hw::Frame f;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    BusCounters& c = counters_[b];
    while (buses_[b]->receive_rt(f) == hw::RxResult::kFrame) {
      const uint32_t id = f.id();
      if (id >= hw::protocol::kManagementAckBase && id < hw::protocol::kManagementAckBase + 128) {
        uint8_t node = 0;
        hw::protocol::Verb verb{};
        hw::protocol::AckStatus status{};
        uint8_t faults = 0;
        if (!hw::decode_management_ack_rt(f, node, verb, status, faults).ok()) {
          ++c.decode_errors;
          continue;
        }
        ++c.acks;
        const int16_t j = joint_of_node_[b * 128 + (node & 0x7F)];
        if (j >= 0 && verb == hw::protocol::Verb::kEnable &&
            status == hw::protocol::AckStatus::kOk) {
          enabled_ack[static_cast<std::size_t>(j)] = true;
        }
        continue;
      }
      const hw::DecodeResult r = decoders_[b].decode_rt(f, replies);
      if (!r.ok()) {
        ++c.decode_errors;
        continue;
      }
      ++c.replies;
      for (uint16_t j : layout_->buses[b].groups[static_cast<std::size_t>(r.group)].joints) {
        replied[j] = true;
      }
    }
  }
}

void JointBus::write_rt(std::span<const hw::JointCommand> commands) {
  hw::Frame f;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    BusCounters& c = counters_[b];
    for (std::size_t g = 0; g < layout_->buses[b].groups.size(); ++g) {
      const hw::EncodeStatus s = hw::encode_command_rt(*layout_, b, g, commands, f);
      if (s == hw::EncodeStatus::kSaturated) ++c.saturated;
      if (s != hw::EncodeStatus::kOk && s != hw::EncodeStatus::kSaturated) {
        ++c.tx_errors;  // non-finite input never reaches the wire
        continue;
      }
      if (buses_[b]->send_rt(f) != hw::TxResult::kOk) ++c.tx_errors;
    }
    buses_[b]->flush_rt();
  }
}

void JointBus::broadcast_rt(hw::protocol::Verb verb) {
  hw::Frame f;
  hw::encode_management_rt(hw::protocol::kBroadcastNode, verb, f);
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    if (buses_[b]->send_rt(f) != hw::TxResult::kOk) ++counters_[b].tx_errors;
  }
}

}  // namespace mtrf::rt
