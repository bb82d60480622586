#pragma once
// The controller's view of its buses: one hw::Bus per bus of the layout, commands encoded per
// group, replies decoded per joint with rolling-counter checks (docs/can_protocol.md). All *_rt
// calls are allocation-free; construction allocates.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mtrf/hw/bus.hpp"
#include "mtrf/hw/codec.hpp"
#include "mtrf/hw/layout.hpp"

namespace mtrf::rt {

struct BusCounters {
  uint64_t replies = 0;        // reply frames accepted
  uint64_t decode_errors = 0;  // reply frames refused (unknown id, length, counter jump, ...)
  uint64_t acks = 0;           // management acknowledgements received
  uint64_t tx_errors = 0;      // frames the bus refused to queue
  uint64_t saturated = 0;      // command frames with a field clamped to its wire range
};

class JointBus {
 public:
  // `buses[i]` carries `layout.buses[i]`. The JointBus does not own the layout; it must outlive it.
  JointBus(const hw::Layout& layout, std::vector<hw::Bus*> buses);

  std::size_t joint_count() const { return layout_->joint_count(); }
  std::size_t bus_count() const { return buses_.size(); }
  const hw::Layout& layout() const { return *layout_; }
  hw::Bus& bus(std::size_t i) { return *buses_[i]; }

  // Drains every bus. Accepted replies overwrite replies[j] and set replied[j] = true (replied is
  // not cleared here). ENABLE acks with status OK set enabled_ack[j].
  void read_rt(std::span<hw::JointReply> replies, std::span<bool> replied,
               std::span<bool> enabled_ack);
  // Encodes and sends one command frame per group, then flushes every bus (ends the batch).
  void write_rt(std::span<const hw::JointCommand> commands);
  // Broadcasts a management verb on every bus (not flushed: write_rt flushes the batch).
  void broadcast_rt(hw::protocol::Verb verb);

  const BusCounters& counters(std::size_t bus) const { return counters_[bus]; }

 private:
  const hw::Layout* layout_;
  std::vector<hw::Bus*> buses_;
  std::vector<hw::ReplyDecoder> decoders_;
  std::vector<BusCounters> counters_;
  std::vector<int16_t> joint_of_node_;  // per bus: node id -> global joint (bus-major, 128 each)
};

}  // namespace mtrf::rt
