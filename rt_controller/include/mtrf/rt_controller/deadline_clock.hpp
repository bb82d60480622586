#pragma once
// Absolute-deadline pacing for the realtime loop (docs/design.md §4): sleeps with clock_nanosleep on
// CLOCK_MONOTONIC and TIMER_ABSTIME to each deadline, so the period never accumulates the
// loop's own compute time. A cycle that wakes late runs at once and is reported (its lateness
// is the caller's to judge); the deadlines it woke past are dropped, not run back to back: the
// next deadline is the first period boundary after the wake-up. Why: cycles run back to back
// find no motor replies (the motors answer once per bus period), so a stall of 3-5 periods,
// which the deadline monitor tolerates, turned into a reply_timeout FAULT (the soak's finding,
// docs/operations.md §7).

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
    int64_t deadline_ns;      // when this cycle should have started
    int64_t wake_ns;          // when it did
    int64_t skipped_periods;  // deadlines after this one that had passed too, dropped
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
    Tick t{deadline_ns_, monotonic_now_ns(), 0};
    deadline_ns_ += period_ns_;
    if (t.wake_ns >= deadline_ns_) {
      t.skipped_periods = (t.wake_ns - deadline_ns_) / period_ns_ + 1;
      deadline_ns_ += t.skipped_periods * period_ns_;
    }
    return t;
  }
  // > 0: a cycle that ended at end_ns finished after the deadline that followed its own
  // (dropped deadlines included): an overrun, by this much.
  int64_t overrun_ns(const Tick& t, int64_t end_ns) const {
    return end_ns - (t.deadline_ns + period_ns_);
  }
  int64_t period_ns() const { return period_ns_; }
  int64_t next_deadline_ns() const { return deadline_ns_; }

 private:
  int64_t period_ns_;
  int64_t deadline_ns_;
};

}  // namespace mtrf::rt
