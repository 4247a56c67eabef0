#pragma once
// The two norms a cycle ends with, one row at a time: the relative residual of the solution
// level (relativeResidual) and the update norm of the cycle (takeChange). Shared by their own
// passes (level_kernels.cpp) and by the smoothing pass that ends with them
// (redBlackSweepThenNorms, red_black_sweep.cpp), so that both give the same results.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "kernels/parallel.hpp"
#include "qspace/relax.hpp"
#include "kernels/simd.hpp"
#include "qspace/simd_weights.hpp"

namespace hbvp::detail {

/// The max of two norms where NaN wins (std::max drops a NaN second argument).
inline double maxOrNaN(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : std::max(a, b);
}

/// The relative residual of rows above those of `part`, with part's rows added (max, min and
/// counts: the result does not depend on how the rows were split).
inline void merge(RelativeResidual& into, const RelativeResidual& part) {
  into.max = maxOrNaN(into.max, part.max);
  into.underflowed += part.underflowed;
  into.negative += part.negative;
  into.above += part.above;
  into.min_q = std::min(into.min_q, part.min_q);
  into.active.first = std::min(into.active.first, part.active.first);
  into.active.last = std::max(into.active.last, part.active.last);
}

/// The calling thread's row lists of a banded norm pass, one per band (kept, so that a pass
/// allocates nothing once they have grown).
inline std::array<std::vector<int>, kMaxThreads>& bandRowLists() {
  thread_local std::array<std::vector<int>, kMaxThreads> lists;
  return lists;
}

/// The norms of `bands` bands of rows, in band order; rows_above (if not null) gets their row
/// lists in that order, which is row order.
inline CycleNorms combine(const CycleNorms* part, int bands, const std::vector<int>* lists,
                          std::vector<int>* rows_above) {
  CycleNorms out{part[0].update, part[0].residual};
  for (int b = 1; b < bands; ++b) {
    out.update = maxOrNaN(out.update, part[b].update);
    merge(out.residual, part[b].residual);
  }
  if (rows_above != nullptr) {
    rows_above->clear();
    for (int b = 0; b < bands; ++b)
      rows_above->insert(rows_above->end(), lists[b].begin(), lists[b].end());
  }
  return out;
}

/// relativeResidual's sums, fed the rows 1..h in order (rows_above lists rows in that order,
/// and `active` takes the first and last).
template <class V, bool kUniform>
class RelativeRows {
 public:
  [[gnu::always_inline]] RelativeRows(const QLevel& L, double mark, double above_mark,
                                      std::vector<int>* rows_above)
      : L_(L),
        w_(L),
        vw_(L),
        mark_(mark),
        above_mark_(above_mark),
        vmark_(simd::splat<V>(mark)),
        vabove_(simd::splat<V>(above_mark)),
        rows_above_(rows_above) {
    if (rows_above_ != nullptr) rows_above_->clear();
  }

  [[gnu::always_inline]] void row(int py) {
    constexpr int kLanes = simd::kLanesIn<V>;
    const double* u = L_.u.data();
    const unsigned char* reach = L_.reach.data();
    const std::ptrdiff_t s = L_.stride;
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L_.at(1, py));
    const std::ptrdiff_t e = b + L_.w;
    // Reachable nodes are free: only the vectors that hold a free node.
    const auto [lo, hi] = nodesOf(L_.liveIn(py), b, e, kLanes);
    std::ptrdiff_t i = lo;
    M moving{};  // lanes of this row at or above the mark, or with q <= 0
    M high{};    // lanes of this row at or above above_mark
    bool row_moving = false, row_high = false;
    for (; i + kLanes <= e && i < hi; i += kLanes) {
      const M in = simd::loadFlags<V>(reach + i);
      const V c = simd::load<V>(u + i);
      const M pos = in & (c > 0.0);
      const M neg = in & (c < 0.0);
      underflowed_ += in & ~pos & ~neg;
      negative_ += neg;
      const V sum = vw_.sumAt(u, i, s);
      const V rel = simd::select(pos, simd::abs(sum - c) / c, V{});
      nan_ |= rel != rel;
      moving |= (in & ~pos) | ~(rel < vmark_);
      const M hi_lanes = pos & ~(rel < vabove_);
      high |= hi_lanes;
      above_ += hi_lanes;
      worst_ = rel > worst_ ? rel : worst_;
      const V q = simd::select(pos, c, simd::splat<V>(kInf));
      smallest_ = q < smallest_ ? q : smallest_;
    }
    for (; i < hi; ++i) {
      if (!reach[i]) continue;
      if (!(u[i] > 0.0)) {
        ++(u[i] < 0.0 ? out_.negative : out_.underflowed);
        row_moving = true;
        continue;
      }
      const double rel = std::abs(kernel::neighbourSum<kUniform>(u, w_, i, s) - u[i]) / u[i];
      scalar_nan_ |= std::isnan(rel);
      row_moving |= !(rel < mark_);
      if (!(rel < above_mark_)) {
        ++out_.above;
        row_high = true;
      }
      out_.max = std::max(out_.max, rel);
      out_.min_q = std::min(out_.min_q, u[i]);
    }
    row_moving |= simd::anyLane(moving);
    if (rows_above_ != nullptr && (row_high || simd::anyLane(high))) rows_above_->push_back(py);
    if (row_moving) {
      out_.active.first = std::min(out_.active.first, py);
      out_.active.last = py;
    }
  }

  [[gnu::always_inline]] RelativeResidual result() const {
    RelativeResidual out = out_;
    for (int k = 0; k < simd::kLanesIn<V>; ++k) {
      out.max = std::max(out.max, worst_[k]);
      out.min_q = std::min(out.min_q, smallest_[k]);
      out.underflowed -= underflowed_[k];
      out.negative -= negative_[k];
      out.above -= above_[k];
    }
    if (scalar_nan_ || simd::anyLane(nan_)) out.max = std::numeric_limits<double>::quiet_NaN();
    return out;
  }

 private:
  using M = simd::MaskOf<V>;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  const QLevel& L_;
  const kernel::Weights<kUniform> w_;
  const simd::Weights<V, kUniform> vw_;
  const double mark_, above_mark_;
  const V vmark_, vabove_;
  std::vector<int>* rows_above_;
  V worst_{}, smallest_ = simd::splat<V>(kInf);
  M nan_{}, underflowed_{}, negative_{}, above_{};  // counts are negated: a true lane is -1
  RelativeResidual out_;
  bool scalar_nan_ = false;
};

/// takeChange's maximum, and prev = u, over nodes [b, e) of the padded level (whole padded
/// rows, in any order).
template <class V>
class ChangeRows {
 public:
  [[gnu::always_inline]] explicit ChangeRows(QLevel& L) : u_(L.u.data()), prev_(L.prev.data()) {}

  [[gnu::always_inline]] void nodes(std::ptrdiff_t b, std::ptrdiff_t e) {
    constexpr int kLanes = simd::kLanesIn<V>;
    std::ptrdiff_t i = b;
    for (; i + kLanes <= e; i += kLanes) {
      const V c = simd::load<V>(u_ + i);
      const V a = simd::abs(c - simd::load<V>(prev_ + i));
      nan_ |= a != a;
      worst_ = a > worst_ ? a : worst_;
      simd::store(prev_ + i, c);
    }
    for (; i < e; ++i) {
      const double a = std::abs(u_[i] - prev_[i]);
      scalar_nan_ |= std::isnan(a);
      scalar_ = std::max(scalar_, a);
      prev_[i] = u_[i];
    }
  }

  /// NaN if any node changed by NaN.
  [[gnu::always_inline]] double result() const {
    if (scalar_nan_ || simd::anyLane(nan_)) return std::numeric_limits<double>::quiet_NaN();
    return std::max(scalar_, simd::maxLane(worst_));
  }

 private:
  double* u_;
  double* prev_;
  V worst_{};
  simd::MaskOf<V> nan_{};
  double scalar_ = 0.0;
  bool scalar_nan_ = false;
};

}  // namespace hbvp::detail
