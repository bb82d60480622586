#include "mtrf/rt_controller/service_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace mtrf::rt {

ServiceNotifier::ServiceNotifier() {
  const char* socket_path = std::getenv("NOTIFY_SOCKET");
  if (socket_path == nullptr || socket_path[0] == '\0') return;
  address_ = socket_path;
  if (address_[0] == '@') address_[0] = '\0';
  if (address_.size() >= sizeof(sockaddr_un::sun_path)) return;
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (const char* usec = std::getenv("WATCHDOG_USEC"); usec != nullptr && fd_ >= 0) {
    const char* pid = std::getenv("WATCHDOG_PID");
    if (pid == nullptr || std::strtol(pid, nullptr, 10) == static_cast<long>(::getpid()))
      interval_ = std::chrono::microseconds(std::strtoll(usec, nullptr, 10));
  }
}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

bool ServiceNotifier::send(const std::string& state) {
  if (fd_ < 0) return false;
  sockaddr_un to{};
  to.sun_family = AF_UNIX;
  std::memcpy(to.sun_path, address_.data(), address_.size());
  const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size());
  return ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL,
                  reinterpret_cast<const sockaddr*>(&to), length) ==
         static_cast<ssize_t>(state.size());
}

void ServiceNotifier::ready() {
  send("READY=1");
}

void ServiceNotifier::stopping() {
  send("STOPPING=1");
}

bool ServiceNotifier::alive(int64_t rt_cycles, std::chrono::steady_clock::time_point now) {
  if (fd_ < 0 || interval_.count() <= 0 || now < next_ping_ || rt_cycles == pinged_cycles_)
    return false;
  next_ping_ = now + interval_ / 2;
  pinged_cycles_ = rt_cycles;
  return send("WATCHDOG=1");
}

}  // namespace mtrf::rt
