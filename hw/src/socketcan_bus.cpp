// Raw SocketCAN backend (see socketcan_bus.hpp).
#include "mtrf/hw/socketcan_bus.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

// Older kernel headers lack the "back to error-active" controller status (Linux 5.x+).
#ifndef CAN_ERR_CRTL_ACTIVE
#define CAN_ERR_CRTL_ACTIVE 0x40
#endif

namespace mtrf::hw {
namespace {

std::string err() {
  return std::strerror(errno);
}

// Control-message buffer for SO_TIMESTAMPNS + SO_RXQ_OVFL, sized at compile time.
constexpr std::size_t kCmsgBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));

}  // namespace

bool SocketCanBus::kernel_supports_can(std::string* why) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    if (why != nullptr) {
      *why = "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + err() +
             " (this kernel has no SocketCAN; load can, can_raw and vcan modules)";
    }
    return false;
  }
  close(s);
  return true;
}

SocketCanBus::SocketCanBus(SocketCanOptions options) : options_(std::move(options)) {
  const std::string& ifname = options_.interface;
  if (ifname.empty() || ifname.size() >= IFNAMSIZ) {
    throw std::runtime_error("SocketCanBus: interface name '" + ifname +
                             "' is empty or longer than " + std::to_string(IFNAMSIZ - 1) +
                             " characters");
  }
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    throw SocketCanUnavailable("SocketCanBus '" + ifname +
                               "': socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + err() +
                               " (kernel without SocketCAN?)");
  }
  auto setopt = [&](int level, int opt, const void* v, socklen_t n, const char* what) {
    if (setsockopt(fd_, level, opt, v, n) != 0) {
      const std::string e = err();
      close(fd_);
      fd_ = -1;
      throw std::runtime_error("SocketCanBus '" + ifname + "': setsockopt(" + what +
                               ") failed: " + e);
    }
  };
  const int one = 1;
  if (options_.fd) {
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) != 0) {
      const std::string e = err();
      close(fd_);
      fd_ = -1;
      throw SocketCanUnavailable("SocketCanBus '" + ifname +
                                 "': CAN_RAW_FD_FRAMES not supported: " + e);
    }
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                                  CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                  CAN_ERR_RESTARTED;
  setopt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask, "CAN_RAW_ERR_FILTER");
  const int own = options_.receive_own ? 1 : 0;
  setopt(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own, "CAN_RAW_RECV_OWN_MSGS");
  setopt(SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one, "SO_TIMESTAMPNS");
  setopt(SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one, "SO_RXQ_OVFL");

  const unsigned index = if_nametoindex(ifname.c_str());
  if (index == 0) {
    const std::string e = err();
    close(fd_);
    fd_ = -1;
    throw SocketCanUnavailable("SocketCanBus: no CAN interface '" + ifname + "' (" + e +
                               "); for a virtual one: ip link add dev " + ifname +
                               " type vcan && ip link set up " + ifname);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string e = err();
    close(fd_);
    fd_ = -1;
    throw std::runtime_error("SocketCanBus '" + ifname + "': bind failed: " + e);
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) close(fd_);
}

TxResult SocketCanBus::send_rt(const Frame& f) noexcept {
  if (!is_valid_frame(f) || (f.is_fd() && !options_.fd)) return TxResult::kInvalidFrame;
  if (state_rt() == BusState::kBusOff) {
    tx_dropped_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kBusOff;
  }
  canfd_frame out = f.can;
  const bool fd = f.is_fd();
  out.flags = static_cast<std::uint8_t>(out.flags & ~CANFD_FDF);  // the MTU says FD on write
  const std::size_t n = fd ? CANFD_MTU : CAN_MTU;
  const ssize_t w = write(fd_, &out, n);
  if (w == static_cast<ssize_t>(n)) {
    tx_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kOk;
  }
  if (w < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
    tx_full_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kQueueFull;
  }
  if (w < 0 && errno == ENETDOWN) {
    tx_dropped_.fetch_add(1, std::memory_order_relaxed);
    return TxResult::kBusOff;
  }
  io_errors_.fetch_add(1, std::memory_order_relaxed);
  return TxResult::kIoError;
}

BusState next_bus_state(BusState before, const Frame& e) noexcept {
  const canid_t cls = e.can.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_BUSOFF) != 0) return BusState::kBusOff;
  if ((cls & CAN_ERR_RESTARTED) != 0) return BusState::kErrorActive;
  if ((cls & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = e.can.data[1];
    if ((c & CAN_ERR_CRTL_ACTIVE) != 0) return BusState::kErrorActive;
    if (before == BusState::kBusOff) return before;  // only a restart leaves bus-off
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      return BusState::kErrorPassive;
    }
    if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      return BusState::kErrorWarning;
    }
  }
  return before;
}

void SocketCanBus::apply_error_frame_rt(const Frame& e) noexcept {
  error_frames_.fetch_add(1, std::memory_order_relaxed);
  const BusState before = state_rt();
  const BusState s = next_bus_state(before, e);
  if (s == BusState::kBusOff && before != BusState::kBusOff) {
    bus_off_.fetch_add(1, std::memory_order_relaxed);
  }
  if (before == BusState::kBusOff && s != BusState::kBusOff) {
    restarts_.fetch_add(1, std::memory_order_relaxed);
  }
  state_.store(s, std::memory_order_relaxed);
}

RxResult SocketCanBus::receive_rt(Frame& out) noexcept {
  // Bounded: at most this many error frames are consumed per call.
  for (int i = 0; i < 16; ++i) {
    canfd_frame raw;
    iovec iov{&raw, sizeof raw};
    alignas(cmsghdr) unsigned char control[kCmsgBytes];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return RxResult::kEmpty;
      io_errors_.fetch_add(1, std::memory_order_relaxed);
      return RxResult::kIoError;
    }
    if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
      io_errors_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    std::memcpy(&out.can, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(CANFD_MTU)) {
      out.can.flags = static_cast<std::uint8_t>(out.can.flags | CANFD_FDF);
    } else {
      out.can.flags = 0;
    }
    out.timestamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        out.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped;
        std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
        if (dropped != last_overflow_count_) {
          rx_dropped_.fetch_add(dropped - last_overflow_count_, std::memory_order_relaxed);
          last_overflow_count_ = dropped;
        }
      }
    }
    if (out.timestamp_ns == 0) out.timestamp_ns = realtime_now_ns();
    if (out.is_error()) {
      apply_error_frame_rt(out);
      continue;
    }
    if (state_rt() == BusState::kBusOff) {  // traffic again: the controller has recovered
      restarts_.fetch_add(1, std::memory_order_relaxed);
      state_.store(BusState::kErrorActive, std::memory_order_relaxed);
    }
    rx_.fetch_add(1, std::memory_order_relaxed);
    return RxResult::kFrame;
  }
  return RxResult::kEmpty;
}

WaitResult SocketCanBus::wait_rt(std::chrono::nanoseconds timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const timespec ts{static_cast<time_t>(timeout.count() / 1'000'000'000),
                    static_cast<long>(timeout.count() % 1'000'000'000)};
  const int r = ppoll(&p, 1, &ts, nullptr);
  if (r > 0) return WaitResult::kReady;
  if (r == 0 || errno == EINTR) return WaitResult::kTimeout;
  io_errors_.fetch_add(1, std::memory_order_relaxed);
  return WaitResult::kIoError;
}

namespace {

// Appends a netlink attribute; returns a pointer to it (for nesting) or nullptr if out of room.
rtattr* add_attr(nlmsghdr* n, std::size_t capacity, unsigned short type, const void* data,
                 std::size_t len) {
  const std::size_t total = NLMSG_ALIGN(n->nlmsg_len) + RTA_ALIGN(RTA_LENGTH(len));
  if (total > capacity) return nullptr;
  auto* a = reinterpret_cast<rtattr*>(reinterpret_cast<char*>(n) + NLMSG_ALIGN(n->nlmsg_len));
  a->rta_type = type;
  a->rta_len = static_cast<unsigned short>(RTA_LENGTH(len));
  if (len != 0) std::memcpy(reinterpret_cast<char*>(a) + RTA_ALIGN(sizeof(rtattr)), data, len);
  n->nlmsg_len = static_cast<std::uint32_t>(total);
  return a;
}

void end_nest(nlmsghdr* n, rtattr* nest) {
  nest->rta_len = static_cast<unsigned short>(reinterpret_cast<char*>(n) + n->nlmsg_len -
                                              reinterpret_cast<char*>(nest));
}

}  // namespace

bool SocketCanBus::request_restart(std::string* why) {
  auto failed = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  const unsigned index = if_nametoindex(options_.interface.c_str());
  if (index == 0) return failed("no interface '" + options_.interface + "': " + err());
  alignas(nlmsghdr) char buf[512] = {};
  auto* n = reinterpret_cast<nlmsghdr*>(buf);
  n->nlmsg_len = NLMSG_LENGTH(sizeof(ifinfomsg));
  n->nlmsg_type = RTM_NEWLINK;
  n->nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK;
  n->nlmsg_seq = 1;
  auto* ifi = reinterpret_cast<ifinfomsg*>(buf + NLMSG_ALIGN(sizeof(nlmsghdr)));
  ifi->ifi_family = AF_UNSPEC;
  ifi->ifi_index = static_cast<int>(index);
  rtattr* linkinfo = add_attr(n, sizeof buf, IFLA_LINKINFO, nullptr, 0);
  add_attr(n, sizeof buf, IFLA_INFO_KIND, "can", 3);
  rtattr* data = add_attr(n, sizeof buf, IFLA_INFO_DATA, nullptr, 0);
  const std::uint32_t one = 1;
  add_attr(n, sizeof buf, IFLA_CAN_RESTART, &one, sizeof one);
  end_nest(n, data);
  end_nest(n, linkinfo);

  const int s = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (s < 0) return failed(std::string("netlink socket: ") + err());
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  const ssize_t sent =
      sendto(s, buf, n->nlmsg_len, 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel);
  if (sent < 0) {
    const std::string e = err();
    close(s);
    return failed("netlink send: " + e);
  }
  alignas(nlmsghdr) char reply[1024];
  const ssize_t got = recv(s, reply, sizeof reply, 0);
  close(s);
  if (got < static_cast<ssize_t>(NLMSG_LENGTH(sizeof(nlmsgerr)))) {
    return failed("netlink: no acknowledgement");
  }
  const auto* rh = reinterpret_cast<const nlmsghdr*>(reply);
  if (rh->nlmsg_type == NLMSG_ERROR) {
    const auto* e = reinterpret_cast<const nlmsgerr*>(reply + NLMSG_ALIGN(sizeof(nlmsghdr)));
    if (e->error != 0) {
      return failed("restart of '" + options_.interface + "' refused: " + std::strerror(-e->error) +
                    " (needs CAP_NET_ADMIN and a bus-off controller)");
    }
  }
  return true;
}

BusStats SocketCanBus::stats_rt() const noexcept {
  BusStats s;
  s.tx_frames = tx_.load(std::memory_order_relaxed);
  s.rx_frames = rx_.load(std::memory_order_relaxed);
  s.tx_queue_full = tx_full_.load(std::memory_order_relaxed);
  s.tx_dropped = tx_dropped_.load(std::memory_order_relaxed);
  s.rx_dropped = rx_dropped_.load(std::memory_order_relaxed);
  s.error_frames = error_frames_.load(std::memory_order_relaxed);
  s.bus_off_events = bus_off_.load(std::memory_order_relaxed);
  s.restarts = restarts_.load(std::memory_order_relaxed);
  s.io_errors = io_errors_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace mtrf::hw
