#pragma once
// systemd's service notification (sd_notify(3) protocol, without libsystemd): READY=1 once the
// control loop runs, WATCHDOG=1 while it is alive, STOPPING=1 at the controlled stop. With
// `Type=notify` and `WatchdogSec=` in the unit (config/systemd/mtrf-rt-controller.service),
// systemd restarts a controller whose RT loop has wedged: the comms thread pings only when the
// RT loop's cycle count advanced since its previous ping, at half the watchdog interval.
//
// Runs in the comms thread (a datagram send per ping), never in the RT thread. Without
// NOTIFY_SOCKET in the environment every call does nothing.

#include <chrono>
#include <cstdint>
#include <string>

namespace mtrf::rt {

class ServiceNotifier {
 public:
  // Reads NOTIFY_SOCKET (a path, or "@name" for the abstract namespace) and WATCHDOG_USEC
  // (honoured only when WATCHDOG_PID is unset or this process).
  ServiceNotifier();
  ~ServiceNotifier();
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;

  bool enabled() const { return fd_ >= 0; }
  // The watchdog interval systemd asked for (0: no watchdog).
  std::chrono::microseconds watchdog_interval() const { return interval_; }

  void ready();
  void stopping();
  // The RT loop has run `rt_cycles` cycles by `now` (monotonic): pings the watchdog when half
  // the interval has passed since the previous ping and the count has advanced since then.
  // Returns true when it pinged.
  bool alive(int64_t rt_cycles, std::chrono::steady_clock::time_point now);

 private:
  bool send(const std::string& state);

  int fd_ = -1;
  std::string address_;  // sun_path bytes (a leading '\0' for the abstract namespace)
  std::chrono::microseconds interval_{0};
  std::chrono::steady_clock::time_point next_ping_{};
  int64_t pinged_cycles_ = -1;
};

}  // namespace mtrf::rt
