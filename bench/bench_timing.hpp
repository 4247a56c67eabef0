#pragma once
// The timing helpers of the benchmarks with their own main: medians of repeated runs, and a
// call's wall time.
#include <algorithm>
#include <chrono>
#include <vector>

namespace hbvp::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Wall time of f() in ms.
template <class F>
double timeMs(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3;
}

}  // namespace hbvp::bench
