#pragma once
// The one way the kernels use the threads of a solve (threads.hpp): a range of rows split into
// contiguous bands, one per thread.
//
// Every parallel kernel computes each node with the same arithmetic, in the same order, as the
// serial one, and combines its bands only by max, min, counts or in band order, so a solve
// gives the same bits for every thread count (test_threads). Bands are equal row counts, so a
// thread keeps the same rows from one pass to the next (its share of the level stays in its
// core's cache).
#include <omp.h>

#include <algorithm>
#include <cstddef>

#include "kernels/threads.hpp"

namespace hbvp::detail {

/// The bands a pass over rows first..last of `row_nodes` nodes each is split into.
inline int bandsFor(int first, int last, std::size_t row_nodes, int min_rows = 1) {
  const int rows = last - first + 1;
  if (rows <= 0) return 1;
  const int t = solveThreads();
  if (t <= 1 || static_cast<std::size_t>(rows) * row_nodes < parallelNodes()) return 1;
  return std::max(1, std::min(t, rows / std::max(1, min_rows)));
}

/// Band b of n over rows first..last: [lo, hi].
inline void bandRows(int first, int last, int b, int n, int& lo, int& hi) {
  const long long rows = last - first + 1;
  lo = first + static_cast<int>(rows * b / n);
  hi = first + static_cast<int>(rows * (b + 1) / n) - 1;
}

/// f(band, bands, lo, hi) for every band of rows first..last, one thread per band; `bands`
/// from bandsFor. With one band, f runs on the calling thread.
template <class F>
void forBands(int first, int last, int bands, F&& f) {
  if (bands <= 1) {
    f(0, 1, first, last);
    return;
  }
#pragma omp parallel num_threads(bands)
  {
    // The team may be smaller than asked (a nested region, or a limit the caller set): the
    // threads that came take the bands in turn.
    const int team = omp_get_num_threads();
    for (int b = omp_get_thread_num(); b < bands; b += team) {
      int lo = 0, hi = -1;
      bandRows(first, last, b, bands, lo, hi);
      f(b, bands, lo, hi);
    }
  }
}

/// One parallel region for passes that need each other's results: f(b, n, barrier) on each
/// thread of a team of up to `bands` (n: the team the runtime gave, b in [0, n)), where
/// barrier() returns once every thread of the team has called it. With one band, f runs on the
/// calling thread. A region costs a wake-up of the team where a barrier costs a spin.
template <class F>
void forTeam(int bands, F&& f) {
  if (bands <= 1) {
    f(0, 1, [] {});
    return;
  }
#pragma omp parallel num_threads(bands)
  {
    const auto barrier = [] {
#pragma omp barrier
    };
    f(omp_get_thread_num(), omp_get_num_threads(), barrier);
  }
}

/// forBands with the bands bandsFor chooses.
template <class F>
void forRows(int first, int last, std::size_t row_nodes, F&& f) {
  forBands(first, last, bandsFor(first, last, row_nodes), static_cast<F&&>(f));
}

}  // namespace hbvp::detail
