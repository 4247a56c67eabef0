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
//
// On several threads (parallel.hpp) the rows are split into bands and each sweep is two passes:
// every band's red rows, then its black rows but its first and last; and once every band is
// done, those. A red row reads the black nodes of its own row and of the rows beside it, which
// the first pass has not written (its band's black rows come after its red ones, the other
// bands' edge rows in the second pass), and a black row inside a band reads red rows of its
// band only. So every node sees what it sees in the serial sweep: the same bits, at one pass
// over memory per sweep instead of one for all of them. The norms and the residual follow as
// their own parallel passes.
#include <algorithm>
#include <array>

#include "qspace/norm_rows.hpp"
#include "kernels/parallel.hpp"
#include "qspace/relax.hpp"
#include "qspace/residual_row.hpp"
#include "kernels/simd.hpp"
#include "qspace/simd_weights.hpp"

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

// Pass 0 of a banded sweep on rows lo..hi: the red rows, then the black rows but lo and hi;
// pass 1: black rows lo and hi. With `norm`, max |change|.
template <class V, bool kUniform, bool kRhs, bool kNorm>
[[gnu::always_inline]] inline double bandPass(QLevel& L, int lo, int hi, int pass) {
  const kernel::Weights<kUniform> w(L);
  const simd::Weights<V, kUniform> vw(L);
  double worst = 0.0;
  const auto row = [&](int py, int colour) __attribute__((always_inline)) {
    worst = std::max(worst, colourRow<V, kUniform, kRhs, kNorm>(L, w, vw, py, colour));
  };
  if (pass == 0) {
    for (int py = lo; py <= hi; ++py) row(py, 0);
    for (int py = lo + 1; py < hi; ++py) row(py, 1);
  } else {
    row(lo, 1);
    if (hi > lo) row(hi, 1);
  }
  return worst;
}

template <class V>
[[gnu::always_inline]] inline double redBlackBandPassLanes(QLevel& L, bool rhs, bool norm, int lo,
                                                           int hi, int pass) {
  auto run = [&]<bool kUniform, bool kRhs>() __attribute__((always_inline)) {
    return norm ? bandPass<V, kUniform, kRhs, true>(L, lo, hi, pass)
                : bandPass<V, kUniform, kRhs, false>(L, lo, hi, pass);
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
[[gnu::always_inline]] inline void redBlackSweepThenResidualSerialLanes(QLevel& L, bool rhs,
                                                                        int sweeps, double drop,
                                                                        RowBand band) {
  band = clip(band, L);
  L.uniform ? sweepThenResidual<V, true>(L, rhs, sweeps, drop, band)
            : sweepThenResidual<V, false>(L, rhs, sweeps, drop, band);
}

template <class V>
[[gnu::always_inline]] inline CycleNorms redBlackSweepThenNormsSerialLanes(
    QLevel& L, int sweeps, double mark, double above_mark, std::vector<int>* rows_above) {
  return L.uniform ? sweepThenNorms<V, true>(L, sweeps, mark, above_mark, rows_above)
                   : sweepThenNorms<V, false>(L, sweeps, mark, above_mark, rows_above);
}

template <class V>
[[gnu::always_inline]] inline double redBlackSweepSerialLanes(QLevel& L, bool rhs, bool norm,
                                                              int sweeps) {
  return sweepRows<V>(L, rhs, norm, sweeps, RowBand::all(L.h));
}

template <class V>
[[gnu::always_inline]] inline void redBlackSweepRowsSerialLanes(QLevel& L, bool rhs, int sweeps,
                                                                RowBand band) {
  sweepRows<V>(L, rhs, false, sweeps, clip(band, L));
}

HBVP_SIMD_KERNEL(void, redBlackSweepThenResidualSerial,
                 (QLevel & L, bool rhs, int sweeps, double drop, RowBand band),
                 (L, rhs, sweeps, drop, band))
HBVP_SIMD_KERNEL(CycleNorms, redBlackSweepThenNormsSerial,
                 (QLevel & L, int sweeps, double mark, double above_mark,
                  std::vector<int>* rows_above),
                 (L, sweeps, mark, above_mark, rows_above))
HBVP_SIMD_KERNEL(double, redBlackSweepSerial, (QLevel & L, bool rhs, bool norm, int sweeps),
                 (L, rhs, norm, sweeps))
HBVP_SIMD_KERNEL(void, redBlackSweepRowsSerial, (QLevel & L, bool rhs, int sweeps, RowBand band),
                 (L, rhs, sweeps, band))
HBVP_SIMD_KERNEL(double, redBlackBandPass,
                 (QLevel & L, bool rhs, bool norm, int lo, int hi, int pass),
                 (L, rhs, norm, lo, hi, pass))

// The bands of a red-black pass over rows `band` of L (at least 2 rows each), 1: serial.
int redBlackBands(const QLevel& L, RowBand band) {
  band = clip(band, L);
  return bandsFor(band.first, band.last, static_cast<std::size_t>(L.stride), 2);
}

// `sweeps` banded sweeps of rows `band` in one parallel region of up to `bands` threads, the
// passes separated by barriers, then after(b, lo, hi) on each thread's band; with `norm`,
// max |change| of the last sweep.
template <class After>
double bandedSweeps(QLevel& L, bool rhs, bool norm, int sweeps, RowBand band, int bands,
                    After&& after) {
  band = clip(band, L);
  std::array<double, kMaxThreads> worst{};
  forTeam(bands, [&](int b, int n, auto&& barrier) {
    int lo = 0, hi = -1;
    bandRows(band.first, band.last, b, n, lo, hi);
    double& m = worst[static_cast<std::size_t>(b)];
    for (int k = 0; k < sweeps; ++k) {
      const bool last_norm = norm && k + 1 == sweeps;
      m = std::max(m, redBlackBandPass(L, rhs, last_norm, lo, hi, 0));
      barrier();
      m = std::max(m, redBlackBandPass(L, rhs, last_norm, lo, hi, 1));
      barrier();
    }
    after(b, lo, hi);
  });
  return *std::max_element(worst.begin(), worst.begin() + bands);
}

}  // namespace

void redBlackSweepThenResidual(QLevel& L, bool rhs, int sweeps, double drop, RowBand band) {
  const int bands = redBlackBands(L, band);
  if (bands == 1) return redBlackSweepThenResidualSerial(L, rhs, sweeps, drop, band);
  bandedSweeps(L, rhs, false, sweeps, band, bands,
               [&](int, int lo, int hi) { residualOfBand(L, lo, hi, drop); });
}

CycleNorms redBlackSweepThenNorms(QLevel& L, int sweeps, double mark, double above_mark,
                                  std::vector<int>* rows_above) {
  const int bands = redBlackBands(L, RowBand::all(L.h));
  if (bands == 1) return redBlackSweepThenNormsSerial(L, sweeps, mark, above_mark, rows_above);
  // Each band's norms, combined in band order (rows_above stays in row order).
  std::array<CycleNorms, kMaxThreads> part;
  std::array<std::vector<int>, kMaxThreads>& lists = bandRowLists();
  int team = 1;
  bandedSweeps(L, false, false, sweeps, RowBand::all(L.h), bands, [&](int b, int lo, int hi) {
    const auto k = static_cast<std::size_t>(b);
    if (b == 0) team = omp_get_num_threads();
    // The ghost rows do not change, but takeChange covers them too.
    part[k].update = takeChangeOfBand(L, lo == 1 ? 0 : lo, hi == L.h ? L.h + 1 : hi);
    part[k].residual = relativeResidualOfBand(L, mark, above_mark,
                                              rows_above != nullptr ? &lists[k] : nullptr, lo, hi);
  });
  return combine(part.data(), team, lists.data(), rows_above);
}

double redBlackSweep(QLevel& L, bool rhs, bool norm, int sweeps) {
  const int bands = redBlackBands(L, RowBand::all(L.h));
  if (bands == 1) return redBlackSweepSerial(L, rhs, norm, sweeps);
  return bandedSweeps(L, rhs, norm, sweeps, RowBand::all(L.h), bands, [](int, int, int) {});
}

void redBlackSweepRows(QLevel& L, bool rhs, int sweeps, RowBand band) {
  const int bands = redBlackBands(L, band);
  if (bands == 1) return redBlackSweepRowsSerial(L, rhs, sweeps, band);
  bandedSweeps(L, rhs, false, sweeps, band, bands, [](int, int, int) {});
}

void redBlackSweepThenResidual(QLevel& L, bool rhs, int sweeps, double drop) {
  redBlackSweepThenResidual(L, rhs, sweeps, drop, RowBand::all(L.h));
}

}  // namespace hbvp::detail
