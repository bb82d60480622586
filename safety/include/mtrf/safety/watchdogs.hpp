#pragma once
// Watchdogs of docs/design.md §6. Times are the controller's monotonic clock in ns, passed in by the
// caller (no clock reads here). Every *_rt function is allocation-free.

#include <cstdint>
#include <vector>

#include "mtrf/safety/event_list.hpp"
#include "mtrf/safety/mode_machine.hpp"

namespace mtrf::safety {

// Host action age: Stale after hold_after_ns without a valid action (-> HOLD), Lost after
// safe_idle_after_ns (-> SAFE_IDLE). The age counts from the last valid action or from arm_rt()
// (a session start), whichever is newer.
class ActionWatchdog {
 public:
  ActionWatchdog(int64_t hold_after_ns, int64_t safe_idle_after_ns);

  void arm_rt(int64_t now_ns) {
    last_ns_ = now_ns;
    armed_ = true;
  }
  void on_valid_action_rt(int64_t now_ns) {
    last_ns_ = now_ns;
    armed_ = true;
  }
  ActionAge check_rt(int64_t now_ns) const;
  int64_t age_ns(int64_t now_ns) const { return armed_ ? now_ns - last_ns_ : -1; }

 private:
  int64_t hold_after_ns_;
  int64_t safe_idle_after_ns_;
  int64_t last_ns_ = 0;
  bool armed_ = false;
};

// Per-joint motor replies: a joint whose reply is missing for `max_missing_cycles` consecutive
// cycles faults with ReplyTimeout.
class ReplyWatchdog {
 public:
  ReplyWatchdog(int n_joints, int max_missing_cycles);

  // replied[j]: a valid reply from joint j arrived this cycle. Returns the first joint that
  // reached the limit this cycle (its event in `fault`), or -1.
  int on_cycle_rt(const bool* replied, Event& fault);
  int missing_cycles(int joint) const { return missing_[static_cast<std::size_t>(joint)]; }
  // The joint with the most consecutive missing cycles, and how many (-1, 0 when all replied).
  int worst_joint() const;

 private:
  int max_missing_;
  std::vector<int> missing_;
};

// Cycle deadlines: FAULT after `max_consecutive` consecutive overruns, or one overrun later than
// `max_single_periods` periods.
class DeadlineMonitor {
 public:
  DeadlineMonitor(int64_t period_ns, int max_consecutive, int max_single_periods);

  // lateness_ns: how far past its deadline this cycle finished (<= 0: on time). Returns true and
  // fills `fault` when the rule is broken.
  bool on_cycle_rt(int64_t lateness_ns, Event& fault);
  int64_t overruns() const { return overruns_; }
  int consecutive() const { return consecutive_; }

 private:
  int64_t period_ns_;
  int max_consecutive_;
  int max_single_periods_;
  int consecutive_ = 0;
  int64_t overruns_ = 0;
};

// Mocap freshness: the object pose is valid while its newest sample is younger than stale_ns.
class MocapWatchdog {
 public:
  explicit MocapWatchdog(int64_t stale_ns) : stale_ns_(stale_ns) {}
  void on_sample_rt(int64_t now_ns) {
    last_ns_ = now_ns;
    seen_ = true;
  }
  bool fresh_rt(int64_t now_ns) const { return seen_ && now_ns - last_ns_ < stale_ns_; }
  int64_t age_ns(int64_t now_ns) const { return seen_ ? now_ns - last_ns_ : -1; }

 private:
  int64_t stale_ns_;
  int64_t last_ns_ = 0;
  bool seen_ = false;
};

}  // namespace mtrf::safety
