#pragma once
// Nearest-rank percentile of a sample, shared by the benchmarks that report p50/p99/max.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace mtrf::bench {

// The smallest value with at least a fraction p (0 < p <= 1) of the sample at or below it.
// Needs a non-empty sample.
inline double percentile(std::vector<double> sample, double p) {
  std::sort(sample.begin(), sample.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sample.size())));
  return sample[std::min(rank == 0 ? 0 : rank - 1, sample.size() - 1)];
}

}  // namespace mtrf::bench
