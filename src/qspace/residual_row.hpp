#pragma once
// One row of the residual r = f - (I - W) u, a vector of nodes at a time: shared by the residual
// pass (level_kernels.cpp) and the smoothing pass that ends with it (red_black_sweep.cpp),
// so both give the same bits.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "qspace/relax.hpp"
#include "kernels/simd.hpp"
#include "qspace/simd_weights.hpp"

namespace hbvp::detail {

/// r on padded row py; with kDrop, r = 0 where |r| < drop * u (residualDroppingConverged).
/// kRhs: the level has a right-hand side f (none on the finest level, where it is 0).
template <class V, bool kUniform, bool kDrop, bool kRhs>
[[gnu::always_inline]] inline void residualRow(QLevel& L, const kernel::Weights<kUniform>& w,
                                               const simd::Weights<V, kUniform>& vw, int py,
                                               double drop) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const double* u = L.u.data();
  const double* f = L.f.data();
  const double* m = L.mask.data();
  double* r = L.r.data();
  const std::ptrdiff_t s = L.stride;
  const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
  const std::ptrdiff_t e = b + L.w;
  // r = 0 (the mask) on the fixed ends of the row, the vectors that hold a free node in full.
  const auto [lo, hi] = nodesOf(L.liveIn(py), b, e, kLanes);
  std::fill(r + b, r + lo, 0.0);
  std::ptrdiff_t i = lo;
  for (; i + kLanes <= e && i < hi; i += kLanes) {
    const V sum = vw.sumAt(u, i, s);
    const V c = simd::load<V>(u + i);
    const V ri = kRhs ? simd::load<V>(m + i) * (sum + simd::load<V>(f + i) - c)
                      : simd::load<V>(m + i) * (sum - c);
    if constexpr (kDrop) {
      simd::store(r + i, simd::abs(ri) < simd::splat<V>(drop) * c ? V{} : ri);
    } else {
      simd::store(r + i, ri);
    }
  }
  if (i >= hi) {
    std::fill(r + i, r + e, 0.0);
    return;
  }
  for (; i < e; ++i) {
    const double sum = kernel::neighbourSum<kUniform>(u, w, i, s);
    const double ri = kRhs ? m[i] * (sum + f[i] - u[i]) : m[i] * (sum - u[i]);
    r[i] = kDrop && std::abs(ri) < drop * u[i] ? 0.0 : ri;
  }
}

/// residualRow with f where the level holds one (none on the finest level).
template <class V, bool kUniform, bool kDrop>
[[gnu::always_inline]] inline void residualRowOf(QLevel& L, const kernel::Weights<kUniform>& w,
                                                 const simd::Weights<V, kUniform>& vw, int py,
                                                 double drop) {
  L.f.empty() ? residualRow<V, kUniform, kDrop, false>(L, w, vw, py, drop)
              : residualRow<V, kUniform, kDrop, true>(L, w, vw, py, drop);
}

}  // namespace hbvp::detail
