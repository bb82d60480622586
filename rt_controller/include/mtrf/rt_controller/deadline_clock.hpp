#pragma once
// Absolute-deadline pacing for the realtime loop (DESIGN.md §4): sleeps with clock_nanosleep on
// CLOCK_MONOTONIC and TIMER_ABSTIME to each deadline, so the period never accumulates the
// loop's own compute time; a late cycle is reported (never skipped): the next deadline stays
// one period after the previous one.

#include <cstdint>
#include <time.h>

namespace mtrf::rt {

inline int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class DeadlineClock {
 public:
  struct Tick {
    int64_t deadline_ns;  // when this cycle should have started
    int64_t wake_ns;      // when it did
    int64_t latency_ns() const { return wake_ns - deadline_ns; }
  };

  explicit DeadlineClock(int64_t period_ns)
      : period_ns_(period_ns), deadline_ns_(monotonic_now_ns() + period_ns) {}

  // RT: sleeps until the next deadline (returns at once if it has passed). One syscall.
  Tick wait_rt() noexcept {
    timespec ts{};
    ts.tv_sec = deadline_ns_ / 1'000'000'000;
    ts.tv_nsec = deadline_ns_ % 1'000'000'000;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const Tick t{deadline_ns_, monotonic_now_ns()};
    deadline_ns_ += period_ns_;
    return t;
  }
  int64_t period_ns() const { return period_ns_; }
  int64_t next_deadline_ns() const { return deadline_ns_; }

 private:
  int64_t period_ns_;
  int64_t deadline_ns_;
};

}  // namespace mtrf::rt
