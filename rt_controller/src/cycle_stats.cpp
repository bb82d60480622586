#include "mtrf/rt_controller/cycle_stats.hpp"

#include <algorithm>
#include <cmath>

namespace mtrf::rt {

void Histogram::add(float us) {
  const float v = std::isfinite(us) ? std::max(us, 0.0F) : 0.0F;
  const int bin = v >= static_cast<float>(kBins) ? kBins : static_cast<int>(v);
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
  sum_us_ += v;
  max_us_ = std::max(max_us_, v);
}

void Histogram::clear() {
  bins_.fill(0);
  count_ = 0;
  sum_us_ = 0;
  max_us_ = 0;
}

Summary Histogram::summary() const {
  Summary s;
  if (count_ == 0) return s;
  s.mean_us = static_cast<float>(sum_us_ / static_cast<double>(count_));
  s.max_us = max_us_;
  // Smallest bin edge below which at least 99 % of the samples lie.
  const auto rank = static_cast<int64_t>(std::ceil(0.99 * static_cast<double>(count_)));
  int64_t seen = 0;
  for (int b = 0; b <= kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) {
      s.p99_us = b == kBins ? max_us_ : std::min(static_cast<float>(b + 1), max_us_);
      break;
    }
  }
  return s;
}

void CycleStats::add(const CycleSample& s) {
  period_.add(s.period_us);
  latency_.add(s.wakeup_latency_us);
  compute_.add(s.compute_us);
  ++cycles_;
  if (s.overrun) ++overruns_;
  skipped_periods_ += s.skipped_periods;
}

void CycleStats::start_interval() {
  period_.clear();
  latency_.clear();
  compute_.clear();
}

}  // namespace mtrf::rt
