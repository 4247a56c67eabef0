// Red-black Gauss-Seidel on a QLevel, one vector of nodes at a time (simd.hpp: 8, 4 or 2).
//
// The natural layout keeps both colours in one row, so a row of one colour is a stride-2
// access. Instead each vector holds consecutive nodes of the row, all their updates are
// computed, and the other colour's lanes get a zero increment (their mask is multiplied by an
// alternating 1, 0 pattern). Half the lanes are wasted, but with 8-lane vectors that is still
// four useful updates per instruction instead of one.
//
// Nodes of one colour read only nodes of the other, so computing the whole row from the values
// before the pass is exact. The row's own left and right neighbours come from registers (the
// previous and current vectors, shifted by one lane), never from a load that overlaps the
// vector just stored: such a load cannot be forwarded from the store and stalls until it
// retires (an earlier in-place attempt that reloaded u[i - 1] ran 10x slower). The other two
// neighbours are in rows that this row pass does not write.
//
// Per colour lane the arithmetic is the scalar kernel's, in the same order (neighbourSum,
// minus u, plus f, times the mask), so both give the same result (hbvp_core is built without
// contraction into FMA).
#include "solve/norm_rows.hpp"
#include "solve/relax.hpp"
#include "solve/residual_row.hpp"
#include "solve/simd.hpp"

namespace hbvp::detail {
namespace {

// One row of one colour: nodes b + first, b + first + 2, ... below b + n. Returns max |change|
// when kNorm.
template <class V, bool kUniform, bool kRhs, bool kNorm>
[[gnu::always_inline]] inline double colourRow(QLevel& L, const kernel::Weights<kUniform>& w,
                                               const simd::Weights<V, kUniform>& vw, int py,
                                               int colour) {
  constexpr int kLanes = simd::kLanesIn<V>;
  double* u = L.u.data();
  const double* f = L.f.data();
  const double* m = L.mask.data();
  const std::ptrdiff_t s = L.stride;
  const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
  const std::ptrdiff_t n = L.w;
  const int first = (1 + py + colour) & 1;  // as kernel::sweepColourRow
  const V even = simd::evenLanes<V>();
  const V pick = first == 0 ? even : 1.0 - even;
  // Only the vectors that hold a free node: fixed nodes do not change (mask 0), so skipping
  // the row's fixed ends gives the same bits.
  const auto [lo, hi] = nodesOf(L.liveIn(py), 0, n, kLanes);  // node offsets from b
  if (lo == n) return 0.0;
  V worst{};
  std::ptrdiff_t j = lo;
  // The last lane is the node left of the first vector: the left ghost, or a fixed node.
  V prev = simd::splat<V>(u[b + j - 1]);
  for (; j + kLanes <= n && j < hi; j += kLanes) {
    const std::ptrdiff_t i = b + j;
    const V c = simd::load<V>(u + i);
    // u[i + kLanes]: the next vector's first node or the right ghost; not written yet in this
    // pass.
    const V next = simd::splat<V>(u[i + kLanes]);
    const V left = simd::shuffle<simd::ShiftIn<1>>(prev, c);
    const V right = simd::shuffle<simd::ShiftOut>(c, next);
    V rhs = vw.sum(i, left, right, simd::load<V>(u + i - s), simd::load<V>(u + i + s)) - c;
    if constexpr (kRhs) rhs += simd::load<V>(f + i);
    const V d = (simd::load<V>(m + i) * pick) * rhs;
    simd::store(u + i, c + d);
    if constexpr (kNorm) {
      const V a = simd::abs(d);
      worst = worst < a ? a : worst;
    }
    prev = c;  // the other colour's lanes, the only ones the next vector reads, are unchanged
  }
  // The last n % kLanes nodes, when free nodes lie among them: the scalar row kernel.
  const double tail =
      j < hi ? kernel::sweepColourRow<kUniform, kRhs, kNorm>(L, w, py, colour, j) : 0.0;
  return kNorm ? std::max(simd::maxLane(worst), tail) : 0.0;
}

template <class V, bool kUniform, bool kRhs, bool kNorm>
[[gnu::always_inline]] inline double sweep(QLevel& L, int sweeps, RowBand band) {
  const kernel::Weights<kUniform> w(L);
  const simd::Weights<V, kUniform> vw(L);
  return kernel::fusedRedBlack(
      band, sweeps,
      [&](int py, int colour, bool last) __attribute__((always_inline)) {
        return last ? colourRow<V, kUniform, kRhs, kNorm>(L, w, vw, py, colour)
                    : colourRow<V, kUniform, kRhs, false>(L, w, vw, py, colour);
      },
      [](int) {});
}

template <class V, bool kUniform, bool kRhs, bool kDrop>
[[gnu::always_inline]] inline void sweepThenResidual(QLevel& L, int sweeps, double drop,
                                                     RowBand band) {
  const kernel::Weights<kUniform> w(L);
  const simd::Weights<V, kUniform> vw(L);
  kernel::fusedRedBlack(
      band, sweeps,
      [&](int py, int colour, bool) __attribute__((always_inline)) {
        return colourRow<V, kUniform, kRhs, false>(L, w, vw, py, colour);
      },
      [&](int py) __attribute__((always_inline)) {
        residualRowOf<V, kUniform, kDrop>(L, w, vw, py, drop);
      });
}

template <class V, bool kUniform>
[[gnu::always_inline]] inline CycleNorms sweepThenNorms(QLevel& L, int sweeps, double mark,
                                                        double above_mark,
                                                        std::vector<int>* rows_above) {
  const kernel::Weights<kUniform> w(L);
  const simd::Weights<V, kUniform> vw(L);
  RelativeRows<V, kUniform> relative(L, mark, above_mark, rows_above);
  ChangeRows<V> change(L);
  const std::ptrdiff_t s = L.stride;
  change.nodes(0, s);  // the ghost rows do not change, but takeChange covers them too
  kernel::fusedRedBlack(
      RowBand::all(L.h), sweeps,
      [&](int py, int colour, bool) __attribute__((always_inline)) {
        return colourRow<V, kUniform, false, false>(L, w, vw, py, colour);
      },
      [&](int py) __attribute__((always_inline)) {
        change.nodes(py * s, (py + 1) * s);
        relative.row(py);
      });
  change.nodes((L.h + 1) * s, (L.h + 2) * s);
  return {change.result(), relative.result()};
}

template <class V, bool kUniform>
[[gnu::always_inline]] inline void sweepThenResidual(QLevel& L, bool rhs, int sweeps, double drop,
                                                     RowBand band) {
  if (drop > 0.0) {
    rhs ? sweepThenResidual<V, kUniform, true, true>(L, sweeps, drop, band)
        : sweepThenResidual<V, kUniform, false, true>(L, sweeps, drop, band);
  } else {
    rhs ? sweepThenResidual<V, kUniform, true, false>(L, sweeps, drop, band)
        : sweepThenResidual<V, kUniform, false, false>(L, sweeps, drop, band);
  }
}

// The sweeps on the rows of `band` (within the level), for the stencil kind, f and norm.
template <class V>
[[gnu::always_inline]] inline double sweepRows(QLevel& L, bool rhs, bool norm, int sweeps,
                                               RowBand band) {
  auto run = [&]<bool kUniform, bool kRhs>() __attribute__((always_inline)) {
    return norm ? sweep<V, kUniform, kRhs, true>(L, sweeps, band)
                : sweep<V, kUniform, kRhs, false>(L, sweeps, band);
  };
  if (L.uniform) {
    return rhs ? run.template operator()<true, true>() : run.template operator()<true, false>();
  }
  return rhs ? run.template operator()<false, true>() : run.template operator()<false, false>();
}

RowBand clip(RowBand band, const QLevel& L) {
  return {std::max(band.first, 1), std::min(band.last, L.h)};
}

template <class V>
[[gnu::always_inline]] inline void redBlackSweepThenResidualLanes(QLevel& L, bool rhs, int sweeps,
                                                                  double drop, RowBand band) {
  band = clip(band, L);
  L.uniform ? sweepThenResidual<V, true>(L, rhs, sweeps, drop, band)
            : sweepThenResidual<V, false>(L, rhs, sweeps, drop, band);
}

template <class V>
[[gnu::always_inline]] inline CycleNorms redBlackSweepThenNormsLanes(QLevel& L, int sweeps,
                                                                     double mark, double above_mark,
                                                                     std::vector<int>* rows_above) {
  return L.uniform ? sweepThenNorms<V, true>(L, sweeps, mark, above_mark, rows_above)
                   : sweepThenNorms<V, false>(L, sweeps, mark, above_mark, rows_above);
}

template <class V>
[[gnu::always_inline]] inline double redBlackSweepLanes(QLevel& L, bool rhs, bool norm,
                                                        int sweeps) {
  return sweepRows<V>(L, rhs, norm, sweeps, RowBand::all(L.h));
}

template <class V>
[[gnu::always_inline]] inline void redBlackSweepRowsLanes(QLevel& L, bool rhs, int sweeps,
                                                          RowBand band) {
  sweepRows<V>(L, rhs, false, sweeps, clip(band, L));
}

}  // namespace

HBVP_SIMD_KERNEL(void, redBlackSweepThenResidual,
                 (QLevel & L, bool rhs, int sweeps, double drop, RowBand band),
                 (L, rhs, sweeps, drop, band))
HBVP_SIMD_KERNEL(CycleNorms, redBlackSweepThenNorms,
                 (QLevel & L, int sweeps, double mark, double above_mark,
                  std::vector<int>* rows_above),
                 (L, sweeps, mark, above_mark, rows_above))
HBVP_SIMD_KERNEL(double, redBlackSweep, (QLevel & L, bool rhs, bool norm, int sweeps),
                 (L, rhs, norm, sweeps))
HBVP_SIMD_KERNEL(void, redBlackSweepRows, (QLevel & L, bool rhs, int sweeps, RowBand band),
                 (L, rhs, sweeps, band))

void redBlackSweepThenResidual(QLevel& L, bool rhs, int sweeps, double drop) {
  redBlackSweepThenResidual(L, rhs, sweeps, drop, RowBand::all(L.h));
}

}  // namespace hbvp::detail
