#pragma once
// In-process virtual bus for unit tests: two connected ends; what one end sends, the other
// receives (a CAN node does not receive its own frames). Same lockstep semantics as ShmBus:
// flush_rt() ends a batch, wait_rt() waits for the peer's next batch. Both ends may be used from
// different threads (one thread per end).

#include <atomic>
#include <memory>
#include <string>
#include <utility>

#include "mtrf/hw/bus.hpp"

namespace mtrf::hw {

class LoopbackBus final : public Bus {
 public:
  // capacity: frames per direction, a power of two >= 2 (std::invalid_argument otherwise).
  static std::pair<std::unique_ptr<LoopbackBus>, std::unique_ptr<LoopbackBus>> make_pair(
      std::uint32_t capacity = 256, std::string name = "loopback");
  ~LoopbackBus() override;

  TxResult send_rt(const Frame& f) noexcept override;
  RxResult receive_rt(Frame& out) noexcept override;
  void flush_rt() noexcept override;
  WaitResult wait_rt(std::chrono::nanoseconds timeout) noexcept override;
  BusStats stats_rt() const noexcept override;
  const char* name() const noexcept override;

  struct Shared;

 private:
  LoopbackBus(std::shared_ptr<Shared> shared, int side);
  bool peer_alive() const noexcept;

  std::shared_ptr<Shared> shared_;
  int side_;
  std::uint32_t seen_batch_ = 0;
  std::atomic<std::uint64_t> tx_ = 0, rx_ = 0, tx_full_ = 0, tx_dropped_ = 0;
};

}  // namespace mtrf::hw
