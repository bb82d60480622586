#pragma once
// Shared-memory virtual CAN bus between two processes (rt_controller <-> sim_bridge), carrying the
// same frames as the real bus (docs/design.md §7, §4 lockstep).
//
// Both sides open the segment by name, each in its role; the first creates it. One SPSC ring per
// direction plus a process-shared futex word per direction. Lockstep: a side sends its frames,
// calls flush_rt() and the peer's wait_rt() returns; free-running: receive_rt() polls.
//
// Peer death: each side records its pid in the segment; the other watches it through a pidfd, so a
// crashed peer (even an unreaped zombie) is reported as WaitResult/RxResult/TxResult::kPeerLost
// within kPeerCheckPeriod of the crash while waiting, never a hang.
//
// Stale segments: a segment left by a crashed run is reused safely: a role slot whose pid is dead
// (or was reused by an unrelated process: start time differs) is reclaimed, rings are reset when no
// live peer is attached, and a half-initialised segment (creator crashed) is unlinked and
// recreated. Opening a role held by a live process throws. The last side to close unlinks.
// On open, this side's receive ring is emptied: frames queued before are from an earlier run.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <sys/types.h>

#include "mtrf/hw/bus.hpp"

namespace mtrf::hw {

namespace detail {
class FrameRing;
}

enum class ShmRole : std::uint8_t { kController = 0, kSim = 1 };

enum class PeerState : std::uint8_t {
  kAbsent = 0,  // no peer has attached since we opened
  kAlive = 1,
  kLost = 2,  // the peer we saw died or closed; a new peer may attach later (-> kAlive)
};

struct ShmBusOptions {
  std::string name;  // POSIX shm name: leading '/', no other '/', e.g. "/mtrf.dhand0.arm"
  ShmRole role = ShmRole::kController;
  std::uint32_t capacity = 1024;  // frames per direction; power of two; both sides must agree
  // How long to wait for a concurrent creator to finish initialising before treating the segment
  // as stale.
  std::chrono::milliseconds open_timeout{1000};
};

class ShmBus final : public Bus {
 public:
  // Peer-death detection latency bound while blocked in wait_rt (and the throttle period of the
  // liveness check in send_rt/receive_rt).
  static constexpr std::chrono::milliseconds kPeerCheckPeriod{2};

  // Set-up: opens or creates the segment. Throws std::runtime_error naming the segment and the
  // cause (bad name, role held by a live pid, capacity mismatch with a live peer, OS error).
  explicit ShmBus(ShmBusOptions options);
  ~ShmBus() override;

  TxResult send_rt(const Frame& f) noexcept override;
  RxResult receive_rt(Frame& out) noexcept override;
  void flush_rt() noexcept override;
  WaitResult wait_rt(std::chrono::nanoseconds timeout) noexcept override;
  BusStats stats_rt() const noexcept override;
  const char* name() const noexcept override;

  // Liveness of the peer; performs the (syscall) check now. RT-safe: no allocation, no blocking.
  PeerState peer_state_rt() noexcept;
  // Set-up: blocks (1 ms polls) until a live peer is attached; true if one is within `timeout`.
  bool wait_for_peer(std::chrono::milliseconds timeout);
  // How many times the peer role has been claimed in this segment's life (a restarted peer
  // increments it).
  std::uint32_t peer_generation() const noexcept;
  // True if this open reclaimed stale state (a dead owner's slot or a half-initialised segment).
  bool reclaimed_stale() const noexcept { return reclaimed_stale_; }
  ShmRole role() const noexcept { return options_.role; }

  // Set-up/tooling: unlinks segment `name` if no live process owns either role. Returns true if
  // it was unlinked. Throws std::runtime_error on a malformed name.
  static bool remove_if_unused(const std::string& name);
  // The conventional segment name both sides derive from the robot id and the bus name:
  // "/mtrf.<robot>.<bus>", characters outside [A-Za-z0-9_-] replaced by '_'.
  static std::string segment_name(std::string_view robot_id, std::string_view bus);

  struct Header;

 private:
  void open_segment();
  void close_segment() noexcept;
  PeerState check_peer_now() noexcept;
  PeerState peer_state_throttled() noexcept;

  ShmBusOptions options_;
  int fd_ = -1;
  void* map_ = nullptr;
  std::size_t map_bytes_ = 0;
  Header* header_ = nullptr;
  std::unique_ptr<detail::FrameRing> tx_ring_;  // produced by this role
  std::unique_ptr<detail::FrameRing> rx_ring_;  // produced by the peer
  std::uint32_t seen_batch_ = 0;
  bool reclaimed_stale_ = false;
  // Peer tracking.
  int pidfd_ = -1;
  pid_t tracked_pid_ = 0;
  std::uint32_t tracked_generation_ = 0;
  bool had_peer_ = false;
  PeerState cached_peer_ = PeerState::kAbsent;
  std::int64_t next_peer_check_ns_ = 0;
  std::atomic<std::uint64_t> tx_ = 0, rx_ = 0, tx_full_ = 0, tx_dropped_ = 0;
};

}  // namespace mtrf::hw
