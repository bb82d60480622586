#include "mtrf/safety/watchdogs.hpp"

#include <stdexcept>
#include <string>

namespace mtrf::safety {

ActionWatchdog::ActionWatchdog(int64_t hold_after_ns, int64_t safe_idle_after_ns)
    : hold_after_ns_(hold_after_ns), safe_idle_after_ns_(safe_idle_after_ns) {
  if (hold_after_ns <= 0 || safe_idle_after_ns <= hold_after_ns) {
    throw std::invalid_argument("ActionWatchdog: need 0 < hold_after_ns (" +
                                std::to_string(hold_after_ns) + ") < safe_idle_after_ns (" +
                                std::to_string(safe_idle_after_ns) + ")");
  }
}

ActionAge ActionWatchdog::check_rt(int64_t now_ns) const {
  if (!armed_) return ActionAge::Fresh;  // nothing to watch before the first session
  const int64_t age = now_ns - last_ns_;
  if (age >= safe_idle_after_ns_) return ActionAge::Lost;
  if (age >= hold_after_ns_) return ActionAge::Stale;
  return ActionAge::Fresh;
}

ReplyWatchdog::ReplyWatchdog(int n_joints, int max_missing_cycles)
    : max_missing_(max_missing_cycles), missing_(static_cast<std::size_t>(n_joints), 0) {
  if (n_joints <= 0 || max_missing_cycles <= 0) {
    throw std::invalid_argument("ReplyWatchdog: n_joints (" + std::to_string(n_joints) +
                                ") and max_missing_cycles (" + std::to_string(max_missing_cycles) +
                                ") must be > 0");
  }
}

int ReplyWatchdog::on_cycle_rt(const bool* replied, Event& fault) {
  int first = -1;
  for (std::size_t j = 0; j < missing_.size(); ++j) {
    if (replied[j]) {
      missing_[j] = 0;
      continue;
    }
    if (++missing_[j] == max_missing_ && first < 0) first = static_cast<int>(j);
  }
  if (first >= 0) {
    fault = Event{};
    fault.code = FaultCode::ReplyTimeout;
    fault.joint = first;
    fault.measured = missing_[static_cast<std::size_t>(first)];
    fault.limit = max_missing_;
  }
  return first;
}

int ReplyWatchdog::worst_joint() const {
  int worst = -1;
  int most = 0;
  for (std::size_t j = 0; j < missing_.size(); ++j) {
    if (missing_[j] > most) {
      most = missing_[j];
      worst = static_cast<int>(j);
    }
  }
  return worst;
}

DeadlineMonitor::DeadlineMonitor(int64_t period_ns, int max_consecutive, int max_single_periods)
    : period_ns_(period_ns),
      max_consecutive_(max_consecutive),
      max_single_periods_(max_single_periods) {
  if (period_ns <= 0 || max_consecutive <= 0 || max_single_periods <= 0) {
    throw std::invalid_argument(
        "DeadlineMonitor: period, max_consecutive and max_single_periods must be > 0");
  }
}

bool DeadlineMonitor::on_cycle_rt(int64_t lateness_ns, Event& fault) {
  if (lateness_ns <= 0) {
    consecutive_ = 0;
    return false;
  }
  ++overruns_;
  ++consecutive_;
  const bool too_late = lateness_ns > period_ns_ * max_single_periods_;
  if (!too_late && consecutive_ < max_consecutive_) return false;
  fault = Event{};
  fault.code = FaultCode::DeadlineMiss;
  if (too_late) {
    fault.measured = static_cast<double>(lateness_ns) / 1e6;  // ms late
    fault.limit = static_cast<double>(period_ns_ * max_single_periods_) / 1e6;
  } else {
    fault.measured = consecutive_;  // consecutive overruns
    fault.limit = max_consecutive_;
  }
  return true;
}

}  // namespace mtrf::safety
