#pragma once
// One row of the residual r = f - (I - W) u, eight nodes per vector: shared by the residual
// pass (level_kernels.cpp) and the smoothing pass that ends with it (red_black_sweep.cpp),
// so both give the same bits.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "solve/relax.hpp"
#include "solve/simd.hpp"

namespace hbvp::detail {

/// r on padded row py; with kDrop, r = 0 where |r| < drop * u (residualDroppingConverged).
template <bool kUniform, bool kDrop>
[[gnu::always_inline]] inline void residualRow(QLevel& L, const kernel::Weights<kUniform>& w,
                                               const simd::Weights<kUniform>& vw, int py,
                                               double drop) {
  using simd::kLanes;
  using simd::Vec;
  const double* u = L.u.data();
  const double* f = L.f.data();
  const double* m = L.mask.data();
  double* r = L.r.data();
  const std::ptrdiff_t s = L.stride;
  const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
  const std::ptrdiff_t e = b + L.w;
  std::ptrdiff_t i = b;
  for (; i + kLanes <= e; i += kLanes) {
    const Vec sum = vw.sumAt(u, i, s);
    const Vec c = simd::load(u + i);
    const Vec ri = simd::load(m + i) * (sum + simd::load(f + i) - c);
    if constexpr (kDrop) {
      simd::store(r + i, simd::abs(ri) < simd::splat(drop) * c ? Vec{} : ri);
    } else {
      simd::store(r + i, ri);
    }
  }
  for (; i < e; ++i) {
    const double ri = m[i] * (kernel::neighbourSum<kUniform>(u, w, i, s) + f[i] - u[i]);
    r[i] = kDrop && std::abs(ri) < drop * u[i] ? 0.0 : ri;
  }
}

/// takeChange row by row: max |u - prev| over the interior of the rows given to row(), and
/// prev = u there. The same maximum as takeChange when every row that changed is given.
class ChangeRows {
 public:
  [[gnu::always_inline]] void row(QLevel& L, int py) {
    using simd::kLanes;
    using simd::Vec;
    double* u = L.u.data();
    double* prev = L.prev.data();
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
    const std::ptrdiff_t e = b + L.w;
    std::ptrdiff_t i = b;
    for (; i + kLanes <= e; i += kLanes) {
      const Vec c = simd::load(u + i);
      const Vec a = simd::abs(c - simd::load(prev + i));
      nan_ |= a != a;
      worst_ = a > worst_ ? a : worst_;
      simd::store(prev + i, c);
    }
    for (; i < e; ++i) {
      const double a = std::abs(u[i] - prev[i]);
      tail_nan_ |= std::isnan(a);
      tail_ = std::max(tail_, a);
      prev[i] = u[i];
    }
  }
  /// The maximum, NaN if any node changed by NaN.
  double result() const {
    bool any_nan = tail_nan_;
    for (int k = 0; k < simd::kLanes; ++k) any_nan |= nan_[k] != 0;
    return any_nan ? std::numeric_limits<double>::quiet_NaN()
                   : std::max(simd::maxLane(worst_), tail_);
  }

 private:
  simd::Vec worst_{};
  simd::Mask nan_{};
  double tail_ = 0.0;
  bool tail_nan_ = false;
};

/// relativeResidual (relax.hpp) row by row: row() for every interior row in order, then
/// result(). Rows are read with their neighbours, so a row may be given as soon as it and the
/// rows beside it hold their final values.
template <bool kUniform>
class RelativeRows {
 public:
  RelativeRows(const QLevel& L, const kernel::Weights<kUniform>& w,
               const simd::Weights<kUniform>& vw, double mark)
      : L_(L), w_(w), vw_(vw), mark_(mark), vmark_(simd::splat(mark)) {}

  [[gnu::always_inline]] void row(int py) {
    using simd::kLanes;
    using simd::Vec;
    const double* u = L_.u.data();
    const unsigned char* reach = L_.reach.data();
    const std::ptrdiff_t s = L_.stride;
    const double inf = std::numeric_limits<double>::infinity();
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L_.at(1, py));
    const std::ptrdiff_t e = b + L_.w;
    std::ptrdiff_t i = b;
    simd::Mask moving{};  // lanes of this row at or above the mark, or with q <= 0
    bool row_moving = false;
    for (; i + kLanes <= e; i += kLanes) {
      const simd::Mask in = simd::loadFlags(reach + i);
      const Vec c = simd::load(u + i);
      const simd::Mask pos = in & (c > 0.0);
      const simd::Mask neg = in & (c < 0.0);
      underflowed_ += in & ~pos & ~neg;
      negative_ += neg;
      const Vec sum = vw_.sumAt(u, i, s);
      const Vec rel = simd::select(pos, simd::abs(sum - c) / c, Vec{});
      nan_ |= rel != rel;
      moving |= (in & ~pos) | ~(rel < vmark_);
      worst_ = rel > worst_ ? rel : worst_;
      const Vec q = simd::select(pos, c, simd::splat(inf));
      smallest_ = q < smallest_ ? q : smallest_;
    }
    for (; i < e; ++i) {
      if (!reach[i]) continue;
      if (!(u[i] > 0.0)) {
        ++(u[i] < 0.0 ? out_.negative : out_.underflowed);
        row_moving = true;
        continue;
      }
      const double rel = std::abs(kernel::neighbourSum<kUniform>(u, w_, i, s) - u[i]) / u[i];
      scalar_nan_ |= std::isnan(rel);
      row_moving |= !(rel < mark_);
      out_.max = std::max(out_.max, rel);
      out_.min_q = std::min(out_.min_q, u[i]);
    }
    for (int k = 0; k < kLanes; ++k) row_moving |= moving[k] != 0;
    if (row_moving) {
      out_.active.first = std::min(out_.active.first, py);
      out_.active.last = py;
    }
  }

  RelativeResidual result() const {
    RelativeResidual out = out_;
    bool any_nan = scalar_nan_;
    for (int k = 0; k < simd::kLanes; ++k) {
      out.max = std::max(out.max, worst_[k]);
      out.min_q = std::min(out.min_q, smallest_[k]);
      out.underflowed -= underflowed_[k];
      out.negative -= negative_[k];
      any_nan |= nan_[k] != 0;
    }
    if (any_nan) out.max = std::numeric_limits<double>::quiet_NaN();
    return out;
  }

 private:
  const QLevel& L_;
  const kernel::Weights<kUniform>& w_;
  const simd::Weights<kUniform>& vw_;
  double mark_;
  simd::Vec vmark_;
  simd::Vec worst_{}, smallest_ = simd::splat(std::numeric_limits<double>::infinity());
  simd::Mask nan_{}, underflowed_{}, negative_{};  // counts are negated: a true lane is -1
  RelativeResidual out_;
  bool scalar_nan_ = false;
};

}  // namespace hbvp::detail
