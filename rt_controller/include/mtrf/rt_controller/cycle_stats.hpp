#pragma once
// Control-cycle statistics (period, wake-up latency, compute time): mean, p99 and max over a
// reporting interval, as controller_status_t publishes them. The RT thread only pushes one
// CycleSample per cycle into a ring; the comms thread feeds them to CycleStats, which keeps
// fixed-size histograms (1 µs bins up to 10 ms, one overflow bin) and allocates only at
// construction.

#include <array>
#include <cstdint>

namespace mtrf::rt {

struct CycleSample {
  int64_t cycle = 0;
  float period_us = 0;          // time since the previous cycle's wake-up
  float wakeup_latency_us = 0;  // wake-up time minus the deadline (realtime clock), 0 in lockstep
  float compute_us = 0;         // wake-up to commands written
  bool overrun = false;         // commands written after the next deadline
  int64_t skipped_periods = 0;  // deadlines dropped after this cycle's late wake-up
};

struct Summary {
  float mean_us = 0;
  float p99_us = 0;  // upper edge of the bin holding the 99th percentile (<= 1 µs resolution)
  float max_us = 0;
};

class Histogram {
 public:
  static constexpr int kBins = 10'000;  // [0, 1) µs ... [9999, 10000) µs; above: overflow

  void add(float us);
  void clear();
  Summary summary() const;
  int64_t count() const { return count_; }

 private:
  std::array<uint32_t, kBins + 1> bins_{};
  int64_t count_ = 0;
  double sum_us_ = 0;
  float max_us_ = 0;
};

class CycleStats {
 public:
  void add(const CycleSample& s);
  // Clears the interval's histograms (counters since start are kept).
  void start_interval();

  Summary period() const { return period_.summary(); }
  Summary wakeup_latency() const { return latency_.summary(); }
  Summary compute() const { return compute_.summary(); }
  int64_t interval_cycles() const { return period_.count(); }
  int64_t cycles() const { return cycles_; }
  int64_t overruns() const { return overruns_; }
  int64_t skipped_periods() const { return skipped_periods_; }

 private:
  Histogram period_;
  Histogram latency_;
  Histogram compute_;
  int64_t cycles_ = 0;
  int64_t overruns_ = 0;
  int64_t skipped_periods_ = 0;
};

}  // namespace mtrf::rt
