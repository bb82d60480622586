#include "sim_time.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mtrf::soak {
namespace {

constexpr std::size_t kMedianOf = 51;

// Piecewise-linear map from one clock to another through sorted (from, to) pairs; clamped to the
// first and last pair's offset outside them.
class Interpolation {
 public:
  void add(int64_t from, int64_t to) { points_.push_back({from, to}); }
  int64_t operator()(int64_t from) const {
    const auto hi = std::lower_bound(points_.begin(), points_.end(), from,
                                     [](const Point& p, int64_t x) { return p.from < x; });
    if (hi == points_.begin()) return from + (hi->to - hi->from);
    if (hi == points_.end()) return from + (points_.back().to - points_.back().from);
    const Point& lo = *(hi - 1);
    if (hi->from == lo.from) return hi->to;
    const double f = static_cast<double>(from - lo.from) / static_cast<double>(hi->from - lo.from);
    return lo.to + static_cast<int64_t>(std::llround(f * static_cast<double>(hi->to - lo.to)));
  }

 private:
  struct Point {
    int64_t from, to;
  };
  std::vector<Point> points_;
};

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void lockstep_to_sim_time(Timeline& t, double control_period_s) {
  if (t.sim_clock.empty() || t.status.empty())
    throw std::runtime_error("lockstep timeline: no SIM_STATE or no CTRL_STATUS in the log");
  for (std::size_t k = 1; k < t.sim_clock.size(); ++k) {
    if (t.sim_clock[k].sim_s < t.sim_clock[k - 1].sim_s)
      throw std::runtime_error("lockstep timeline: the sim clock went back from " +
                               std::to_string(t.sim_clock[k - 1].sim_s) + " s to " +
                               std::to_string(t.sim_clock[k].sim_s) +
                               " s (sim_bridge restarted); one sim run per lockstep soak");
  }
  const int64_t origin = t.sim_clock.front().utime -
                         static_cast<int64_t>(std::llround(t.sim_clock.front().sim_s * 1e6));
  const auto on_sim_clock = [&](double sim_s) {
    return origin + static_cast<int64_t>(std::llround(sim_s * 1e6));
  };

  Interpolation wall_to_sim;
  std::vector<int64_t> status_sim(t.status.size());
  for (std::size_t first = 0; first < t.status.size();) {
    // One controller run: cycles rise until a restart counts from 0 again.
    std::size_t end = first + 1;
    while (end < t.status.size() && t.status[end].cycles > t.status[end - 1].cycles) ++end;
    // Sim time minus control time [periods] at each SIM_STATE inside the run, the control time
    // interpolated in wall time between the two statuses around the record.
    std::vector<int64_t> at_utime;
    std::vector<double> offset;
    for (const SimClockSample& c : t.sim_clock) {
      if (c.utime <= t.status[first].utime || c.utime >= t.status[end - 1].utime) continue;
      const auto hi =
          std::lower_bound(t.status.begin() + static_cast<std::ptrdiff_t>(first),
                           t.status.begin() + static_cast<std::ptrdiff_t>(end), c.utime,
                           [](const StatusSample& s, int64_t u) { return s.utime < u; });
      const StatusSample& lo = *(hi - 1);
      const double f = hi->utime == lo.utime ? 0.0
                                             : static_cast<double>(c.utime - lo.utime) /
                                                   static_cast<double>(hi->utime - lo.utime);
      const double cycles =
          static_cast<double>(lo.cycles) + f * static_cast<double>(hi->cycles - lo.cycles);
      at_utime.push_back(c.utime);
      offset.push_back(c.sim_s / control_period_s - cycles);
    }
    if (offset.empty()) {
      throw std::runtime_error("lockstep timeline: no SIM_STATE during the controller run of " +
                               std::to_string(end - first) +
                               " statuses: it cannot be placed on the sim clock");
    }
    // The median of the nearest records, rounded to whole periods: the sim and the controller
    // step together, so the offset is a whole number of periods that changes only when the sim
    // stepped without the controller (sim_bridge --command-timeout-ms).
    std::vector<double> smoothed(offset.size());
    for (std::size_t k = 0; k < offset.size(); ++k) {
      const std::size_t lo = k >= kMedianOf / 2 ? k - kMedianOf / 2 : 0;
      const std::size_t hi = std::min(offset.size(), lo + kMedianOf);
      smoothed[k] = std::round(median({offset.begin() + static_cast<std::ptrdiff_t>(lo),
                                       offset.begin() + static_cast<std::ptrdiff_t>(hi)}));
    }
    int64_t previous = INT64_MIN;
    for (std::size_t i = first; i < end; ++i) {
      const auto near = std::lower_bound(at_utime.begin(), at_utime.end(), t.status[i].utime);
      const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(near - at_utime.begin()),
                                                  at_utime.size() - 1);
      const double sim_s =
          (static_cast<double>(t.status[i].cycles) + smoothed[k]) * control_period_s;
      // Never backwards within a run, where the offset changes by a period or two.
      status_sim[i] = std::max(previous, on_sim_clock(sim_s));
      previous = status_sim[i];
    }
    first = end;
  }
  for (std::size_t i = 0; i < t.status.size(); ++i) {
    wall_to_sim.add(t.status[i].utime, status_sim[i]);
    t.status[i].utime = status_sim[i];
  }
  for (ObsSample& o : t.obs) o.utime = wall_to_sim(o.utime);
  for (LimitExcess& x : t.excesses) x.utime = wall_to_sim(x.utime);
  for (SimClockSample& c : t.sim_clock) {
    c.utime = on_sim_clock(c.sim_s);
    c.late_s = 0;
  }
}

}  // namespace mtrf::soak
