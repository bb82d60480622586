// systemd's notification protocol over a real AF_UNIX datagram socket (service_notify.hpp):
// READY=1 and STOPPING=1 arrive as sent; the watchdog is pinged at half its interval only while
// the RT loop's cycle count advances, so a wedged loop stops the pings and systemd restarts it.
#include "mtrf/rt_controller/service_notify.hpp"

#include <cstdlib>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "support/notify_socket.hpp"

namespace mtrf::rt {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// systemd's socket, named in NOTIFY_SOCKET with a 200 ms watchdog for the notifier under test.
class FakeSystemd : public test::NotifySocket {
 public:
  FakeSystemd() : NotifySocket("mtrf-notify-test-" + std::to_string(::getpid())) {
    ::setenv("NOTIFY_SOCKET", address().c_str(), 1);
    ::setenv("WATCHDOG_USEC", "200000", 1);  // 200 ms
    ::unsetenv("WATCHDOG_PID");
  }
  ~FakeSystemd() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
  }
};

TEST(ServiceNotifier, SaysReadyAndStoppingAndPingsOnlyWhileTheLoopAdvances) {
  FakeSystemd systemd;
  ASSERT_TRUE(systemd.bound());
  ServiceNotifier n;
  ASSERT_TRUE(n.enabled());
  EXPECT_EQ(n.watchdog_interval().count(), 200000);
  n.ready();
  EXPECT_EQ(systemd.next(), "READY=1");

  const Clock::time_point t0 = Clock::now();
  EXPECT_TRUE(n.alive(10, t0));
  EXPECT_EQ(systemd.next(), "WATCHDOG=1");
  EXPECT_FALSE(n.alive(50, t0 + milliseconds(99))) << "before half the interval";
  EXPECT_TRUE(n.alive(100, t0 + milliseconds(100)));
  EXPECT_EQ(systemd.next(), "WATCHDOG=1");
  // The RT loop wedges at cycle 100: no ping however long, so systemd's watchdog fires.
  for (int ms = 200; ms <= 1000; ms += 100) EXPECT_FALSE(n.alive(100, t0 + milliseconds(ms)));
  EXPECT_EQ(systemd.next(), "");
  EXPECT_TRUE(n.alive(101, t0 + milliseconds(1100))) << "pings again once it runs";
  EXPECT_EQ(systemd.next(), "WATCHDOG=1");
  n.stopping();
  EXPECT_EQ(systemd.next(), "STOPPING=1");
}

TEST(ServiceNotifier, WithoutNotifySocketEveryCallDoesNothing) {
  ::unsetenv("NOTIFY_SOCKET");
  ServiceNotifier n;
  EXPECT_FALSE(n.enabled());
  EXPECT_FALSE(n.alive(1, Clock::now()));
  n.ready();  // no crash, nothing sent
}

}  // namespace
}  // namespace mtrf::rt
