// POSIX shared-memory virtual bus (see shm_bus.hpp for the contract).
#include "mtrf/hw/shm_bus.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sstream>
#include <stdexcept>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <thread>
#include <unistd.h>

#include "frame_ring.hpp"

namespace mtrf::hw {

namespace {
constexpr std::uint64_t kMagic = 0x4d5452465348'4255ULL;  // "MTRFSHBU"
constexpr std::uint32_t kVersion = 1;
}  // namespace

struct alignas(64) ShmBus::Header {
  std::atomic<std::uint64_t> magic;  // written last by the creator (release)
  std::uint32_t version;
  std::uint32_t capacity;
  std::uint64_t total_bytes;
  pthread_mutex_t setup_lock;  // robust, process-shared; held only inside open/close
  std::atomic<std::int32_t> unlinked;
  struct Owner {
    std::atomic<std::int32_t> pid;           // 0 = free
    std::atomic<std::uint64_t> start_ticks;  // /proc/<pid>/stat starttime, guards pid reuse
    std::atomic<std::uint32_t> generation;   // +1 per claim
  } owner[2];
  detail::RingControl ring[2];  // ring[r] is produced by role r
};

namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::runtime_error("ShmBus '" + name + "': " + what);
}

std::string errno_text() {
  return std::strerror(errno);
}

std::size_t segment_bytes(std::uint32_t capacity) {
  return sizeof(ShmBus::Header) + 2 * std::size_t{capacity} * sizeof(detail::RingSlot);
}

detail::RingSlot* slots_of(ShmBus::Header* h, int ring) {
  auto* base = reinterpret_cast<unsigned char*>(h) + sizeof(ShmBus::Header);
  return reinterpret_cast<detail::RingSlot*>(base) + std::size_t{h->capacity} * ring;
}

// Start time of a process in clock ticks since boot (field 22 of /proc/<pid>/stat) and whether it
// is a zombie; false if the process does not exist.
bool process_info(pid_t pid, std::uint64_t& start_ticks, bool& zombie) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s;
  if (!in || !std::getline(in, s)) return false;
  const auto close_paren = s.rfind(')');
  if (close_paren == std::string::npos) return false;
  std::istringstream rest(s.substr(close_paren + 2));
  std::string field;
  rest >> field;  // field 3: state
  zombie = field == "Z" || field == "X";
  for (int i = 4; i <= 22 && rest >> field; ++i) {
    if (i == 22) start_ticks = std::stoull(field);
  }
  return true;
}

std::uint64_t own_start_ticks() {
  std::uint64_t t = 0;
  bool z = false;
  process_info(getpid(), t, z);
  return t;
}

// Set-up liveness check of a recorded owner.
bool owner_alive(const ShmBus::Header::Owner& o) {
  const pid_t pid = o.pid.load();
  if (pid == 0) return false;
  if (pid == getpid()) return true;
  if (kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::uint64_t start = 0;
  bool zombie = false;
  // Unreadable /proc entry (e.g. another pid namespace): trust kill().
  if (!process_info(pid, start, zombie)) return kill(pid, 0) == 0 || errno == EPERM;
  return !zombie && start == o.start_ticks.load();
}

void lock_setup(ShmBus::Header* h) {
  const int rc = pthread_mutex_lock(&h->setup_lock);
  // A process died inside open/close: the state it guarded is re-validated by the caller anyway.
  if (rc == EOWNERDEAD) pthread_mutex_consistent(&h->setup_lock);
}

void validate_name(const std::string& name) {
  if (name.size() < 2 || name.size() > 250 || name[0] != '/' ||
      name.find('/', 1) != std::string::npos) {
    throw std::runtime_error("ShmBus name '" + name +
                             "' is invalid: it must start with '/', contain no other '/', and be "
                             "2..250 characters (e.g. /mtrf.dhand0.arm)");
  }
}

int pidfd_open_compat(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
#else
  errno = ENOSYS;
  return -1;
#endif
}

}  // namespace

ShmBus::ShmBus(ShmBusOptions options) : options_(std::move(options)) {
  validate_name(options_.name);
  const std::uint32_t cap = options_.capacity;
  if (cap < 2 || (cap & (cap - 1)) != 0) {
    fail(options_.name, "capacity " + std::to_string(cap) + " must be a power of two >= 2");
  }
  open_segment();
}

ShmBus::~ShmBus() {
  close_segment();
}

void ShmBus::open_segment() {
  const std::string& name = options_.name;
  const int me = static_cast<int>(options_.role);
  const int peer = 1 - me;
  const std::size_t bytes = segment_bytes(options_.capacity);
  for (int attempt = 0; attempt < 5; ++attempt) {
    bool creator = false;
    int fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    if (fd >= 0) {
      creator = true;
      if (ftruncate(fd, static_cast<off_t>(bytes)) != 0) {
        const std::string e = errno_text();
        close(fd);
        shm_unlink(name.c_str());
        fail(name, "ftruncate to " + std::to_string(bytes) + " bytes failed: " + e);
      }
    } else if (errno == EEXIST) {
      fd = shm_open(name.c_str(), O_RDWR, 0600);
      if (fd < 0) {
        if (errno == ENOENT) continue;  // unlinked meanwhile: retry
        fail(name, "shm_open failed: " + errno_text());
      }
    } else {
      fail(name, "shm_open failed: " + errno_text() + " (is /dev/shm mounted and writable?)");
    }
    // Wait for the creator to size and initialise the segment.
    struct stat st {};
    const auto deadline = std::chrono::steady_clock::now() + options_.open_timeout;
    bool sized = false;
    while (!(sized = (fstat(fd, &st) == 0 && st.st_size >= static_cast<off_t>(sizeof(Header)))) &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!sized) {
      close(fd);
      shm_unlink(name.c_str());  // creator died before ftruncate: stale
      reclaimed_stale_ = true;
      continue;
    }
    const std::size_t map_bytes = static_cast<std::size_t>(st.st_size);
    void* map = mmap(nullptr, map_bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_POPULATE, fd, 0);
    if (map == MAP_FAILED) {
      const std::string e = errno_text();
      close(fd);
      fail(name, "mmap of " + std::to_string(map_bytes) + " bytes failed: " + e);
    }
    auto* h = static_cast<Header*>(map);
    if (creator) {
      std::memset(map, 0, map_bytes);
      h->version = kVersion;
      h->capacity = options_.capacity;
      h->total_bytes = bytes;
      pthread_mutexattr_t a;
      pthread_mutexattr_init(&a);
      pthread_mutexattr_setpshared(&a, PTHREAD_PROCESS_SHARED);
      pthread_mutexattr_setrobust(&a, PTHREAD_MUTEX_ROBUST);
      pthread_mutex_init(&h->setup_lock, &a);
      pthread_mutexattr_destroy(&a);
      for (auto& r : h->ring) detail::init_ring_control(r);
      h->magic.store(kMagic, std::memory_order_release);
    } else {
      while (h->magic.load(std::memory_order_acquire) != kMagic &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (h->magic.load(std::memory_order_acquire) != kMagic) {
        munmap(map, map_bytes);
        close(fd);
        shm_unlink(name.c_str());  // creator died mid-initialisation: stale
        reclaimed_stale_ = true;
        continue;
      }
    }
    lock_setup(h);
    if (h->unlinked.load() != 0) {  // the last owner closed it while we were opening
      pthread_mutex_unlock(&h->setup_lock);
      munmap(map, map_bytes);
      close(fd);
      continue;
    }
    const bool peer_alive = owner_alive(h->owner[peer]);
    if (h->version != kVersion || h->capacity != options_.capacity || h->total_bytes != map_bytes) {
      const bool me_alive = owner_alive(h->owner[me]);
      if (!peer_alive && !me_alive) {  // stale segment of another build or size: recreate
        h->unlinked.store(1);
        shm_unlink(name.c_str());
        pthread_mutex_unlock(&h->setup_lock);
        munmap(map, map_bytes);
        close(fd);
        reclaimed_stale_ = true;
        continue;
      }
      const std::string msg = "segment has version " + std::to_string(h->version) + " capacity " +
                              std::to_string(h->capacity) + ", this side wants " +
                              std::to_string(kVersion) + "/" + std::to_string(options_.capacity) +
                              ": both sides must use the same build and capacity";
      pthread_mutex_unlock(&h->setup_lock);
      munmap(map, map_bytes);
      close(fd);
      fail(name, msg);
    }
    Header::Owner& mine = h->owner[me];
    if (mine.pid.load() != 0) {
      if (owner_alive(mine)) {
        const std::string msg = std::string("role ") + (me == 0 ? "controller" : "sim") +
                                " is held by live pid " + std::to_string(mine.pid.load()) +
                                ": stop that process or use another bus name";
        pthread_mutex_unlock(&h->setup_lock);
        munmap(map, map_bytes);
        close(fd);
        fail(name, msg);
      }
      reclaimed_stale_ = true;  // our predecessor crashed
    }
    Header::Owner& theirs = h->owner[peer];
    if (theirs.pid.load() != 0 && !peer_alive) {
      theirs.pid.store(0);
      reclaimed_stale_ = true;
    }
    if (!peer_alive) {
      // Nobody else is attached (attaching takes the setup lock): both rings can be reset.
      detail::init_ring_control(h->ring[0]);
      detail::init_ring_control(h->ring[1]);
    }
    fd_ = fd;
    map_ = map;
    map_bytes_ = map_bytes;
    header_ = h;
    tx_ring_ = std::make_unique<detail::FrameRing>(&h->ring[me], slots_of(h, me), h->capacity);
    rx_ring_ = std::make_unique<detail::FrameRing>(&h->ring[peer], slots_of(h, peer), h->capacity);
    // Before the peer can see us (pid store below): anything queued now predates this open, and
    // the batch count is our starting point, so the peer's first batch for us is never missed.
    rx_ring_->discard_all();
    seen_batch_ = rx_ring_->batch();
    mine.start_ticks.store(own_start_ticks());
    mine.generation.fetch_add(1);
    mine.pid.store(getpid(), std::memory_order_release);
    tracked_generation_ = theirs.generation.load();  // peers seen from now on are "ours"
    pthread_mutex_unlock(&h->setup_lock);
    check_peer_now();
    return;
  }
  fail(name, "could not open or create the segment after 5 attempts (concurrent crash loop?)");
}

void ShmBus::close_segment() noexcept {
  if (header_ == nullptr) return;
  const int me = static_cast<int>(options_.role);
  Header* h = header_;
  lock_setup(h);
  h->owner[me].pid.store(0, std::memory_order_release);
  bool peer_alive = false;
  try {
    peer_alive = owner_alive(h->owner[1 - me]);
  } catch (...) {
    peer_alive = true;  // unknown: keep the segment
  }
  if (!peer_alive) {
    h->unlinked.store(1);
    shm_unlink(options_.name.c_str());
  }
  pthread_mutex_unlock(&h->setup_lock);
  tx_ring_->publish_batch();  // wake a peer blocked in wait_rt: it will see us gone
  if (pidfd_ >= 0) close(pidfd_);
  munmap(map_, map_bytes_);
  close(fd_);
  header_ = nullptr;
}

bool ShmBus::remove_if_unused(const std::string& name) {
  validate_name(name);
  const int fd = shm_open(name.c_str(), O_RDWR, 0600);
  if (fd < 0) return false;
  struct stat st {};
  if (fstat(fd, &st) != 0 || st.st_size < static_cast<off_t>(sizeof(Header))) {
    close(fd);
    return shm_unlink(name.c_str()) == 0;
  }
  void* map = mmap(nullptr, sizeof(Header), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (map == MAP_FAILED) return false;
  auto* h = static_cast<Header*>(map);
  bool removed = false;
  if (h->magic.load(std::memory_order_acquire) != kMagic) {
    removed = shm_unlink(name.c_str()) == 0;
  } else {
    lock_setup(h);
    if (!owner_alive(h->owner[0]) && !owner_alive(h->owner[1])) {
      h->unlinked.store(1);
      removed = shm_unlink(name.c_str()) == 0;
    }
    pthread_mutex_unlock(&h->setup_lock);
  }
  munmap(map, sizeof(Header));
  return removed;
}

std::string ShmBus::segment_name(std::string_view robot_id, std::string_view bus) {
  std::string n = "/mtrf.";
  auto append = [&n](std::string_view part) {
    for (char c : part) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '-';
      n += ok ? c : '_';
    }
  };
  append(robot_id);
  n += '.';
  append(bus);
  return n;
}

PeerState ShmBus::check_peer_now() noexcept {
  const int peer = 1 - static_cast<int>(options_.role);
  const Header::Owner& o = header_->owner[peer];
  const pid_t pid = o.pid.load(std::memory_order_acquire);
  const std::uint32_t gen = o.generation.load(std::memory_order_acquire);
  PeerState s;
  if (pid == 0) {
    // A generation change means a peer attached and left between two checks.
    if (gen != tracked_generation_) had_peer_ = true;
    s = had_peer_ ? PeerState::kLost : PeerState::kAbsent;
  } else {
    if (pid != tracked_pid_ || gen != tracked_generation_) {  // a (new) peer attached
      if (pidfd_ >= 0) close(pidfd_);
      pidfd_ = pid == getpid() ? -1 : pidfd_open_compat(pid);
      tracked_pid_ = pid;
      tracked_generation_ = gen;
      had_peer_ = true;
      if (pidfd_ < 0 && pid != getpid() && errno == ESRCH) {
        cached_peer_ = PeerState::kLost;
        return cached_peer_;
      }
    }
    if (pid == getpid()) {
      s = PeerState::kAlive;
    } else if (pidfd_ >= 0) {
      pollfd p{pidfd_, POLLIN, 0};
      s = (poll(&p, 1, 0) > 0 && (p.revents & POLLIN) != 0) ? PeerState::kLost : PeerState::kAlive;
    } else {
      s = (kill(pid, 0) != 0 && errno == ESRCH) ? PeerState::kLost : PeerState::kAlive;
    }
  }
  cached_peer_ = s;
  next_peer_check_ns_ =
      monotonic_now_ns() +
      std::chrono::duration_cast<std::chrono::nanoseconds>(kPeerCheckPeriod).count();
  return s;
}

PeerState ShmBus::peer_state_throttled() noexcept {
  if (monotonic_now_ns() >= next_peer_check_ns_) return check_peer_now();
  return cached_peer_;
}

PeerState ShmBus::peer_state_rt() noexcept {
  return check_peer_now();
}

bool ShmBus::wait_for_peer(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (check_peer_now() != PeerState::kAlive) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

std::uint32_t ShmBus::peer_generation() const noexcept {
  return header_->owner[1 - static_cast<int>(options_.role)].generation.load();
}

TxResult ShmBus::send_rt(const Frame& f) noexcept {
  if (!is_valid_frame(f)) return TxResult::kInvalidFrame;
  if (peer_state_throttled() == PeerState::kLost) {
    tx_dropped_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kPeerLost;
  }
  Frame stamped = f;
  stamped.timestamp_ns = realtime_now_ns();
  if (!tx_ring_->push(stamped)) {
    tx_full_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kQueueFull;
  }
  tx_.fetch_add(1, std::memory_order_relaxed);
  return TxResult::kOk;
}

RxResult ShmBus::receive_rt(Frame& out) noexcept {
  if (rx_ring_->pop(out)) {
    rx_.fetch_add(1, std::memory_order_relaxed);
    return RxResult::kFrame;
  }
  return peer_state_throttled() == PeerState::kLost ? RxResult::kPeerLost : RxResult::kEmpty;
}

void ShmBus::flush_rt() noexcept {
  tx_ring_->publish_batch();
}

WaitResult ShmBus::wait_rt(std::chrono::nanoseconds timeout) noexcept {
  const std::int64_t slice =
      std::chrono::duration_cast<std::chrono::nanoseconds>(kPeerCheckPeriod).count();
  const std::int64_t deadline = monotonic_now_ns() + timeout.count();
  for (;;) {
    const std::uint32_t b = rx_ring_->batch();
    if (b != seen_batch_) {
      seen_batch_ = b;
      if (!rx_ring_->empty() || check_peer_now() != PeerState::kLost) return WaitResult::kReady;
      return WaitResult::kPeerLost;
    }
    if (check_peer_now() == PeerState::kLost) return WaitResult::kPeerLost;
    const std::int64_t left = deadline - monotonic_now_ns();
    if (left <= 0) return WaitResult::kTimeout;
    rx_ring_->wait_batch(b, left < slice ? left : slice);
  }
}

BusStats ShmBus::stats_rt() const noexcept {
  BusStats s;
  s.tx_frames = tx_.load(std::memory_order_relaxed);
  s.rx_frames = rx_.load(std::memory_order_relaxed);
  s.tx_queue_full = tx_full_.load(std::memory_order_relaxed);
  s.tx_dropped = tx_dropped_.load(std::memory_order_relaxed);
  return s;
}

const char* ShmBus::name() const noexcept {
  return options_.name.c_str();
}

}  // namespace mtrf::hw
