// timing.hpp — the clock of the two benchmarks (bench, plate_bench): seconds since a moment, and
// the median of repeated timings (a shared machine's absolute times drift; a median less).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace timing {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size();
  return m % 2 ? v[m / 2] : (v[m / 2 - 1] + v[m / 2]) / 2;
}

}  // namespace timing
