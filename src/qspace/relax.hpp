#pragma once
// Relaxation kernels on a QLevel: lexicographic Gauss-Seidel (eq. (2)), SOR (eq. (3)) and
// red-black Gauss-Seidel, plus the residual of (I - W) u = f, the update norm and the relative
// residual. Branch-free inner loops: fixed nodes are skipped by multiplying the update with a
// 0/1 mask, never by testing the node type. The red-black sweep and the per-node passes run
// a vector of nodes at a time (red_black_sweep.cpp, level_kernels.cpp); the scalar kernels here are
// the lexicographic sweeps, the vector kernels' row tails and their test reference.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "qspace/q_level.hpp"

namespace hbvp::detail {

enum class Order { Lexicographic, RedBlack };

/// Padded rows first..last (inclusive) of a level: the rows that a cycle in band mode relaxes
/// (fmg_linear.cpp, "Cycles on the rows still moving"); the rows outside keep their values.
struct RowBand {
  int first = 1, last = 0;
  static RowBand all(int h) { return {1, h}; }
  bool covers(int h) const { return first <= 1 && last >= h; }
};

namespace kernel {

// The stencil as plain locals (or per-node arrays), so the compiler never has to reload the
// weights after a store to u (a double* store may alias any double in the level).
template <bool kUniform>
struct Weights {
  double l, r, up, dn;
  const double* __restrict wl;
  const double* __restrict wr;
  const double* __restrict wu;
  const double* __restrict wd;
  explicit Weights(const QLevel& L)
      : l(L.s.left),
        r(L.s.right),
        up(L.s.up),
        dn(L.s.down),
        wl(L.wl.data()),
        wr(L.wr.data()),
        wu(L.wu.data()),
        wd(L.wd.data()) {}
  double L(std::ptrdiff_t i) const {
    if constexpr (kUniform)
      return l;
    else
      return wl[i];
  }
  double R(std::ptrdiff_t i) const {
    if constexpr (kUniform)
      return r;
    else
      return wr[i];
  }
  double U(std::ptrdiff_t i) const {
    if constexpr (kUniform)
      return up;
    else
      return wu[i];
  }
  double D(std::ptrdiff_t i) const {
    if constexpr (kUniform)
      return dn;
    else
      return wd[i];
  }
};

// Weighted neighbour sum of eq. (2) at padded index i.
template <bool kUniform>
inline double neighbourSum(const double* u, const Weights<kUniform>& w, std::ptrdiff_t i,
                           std::ptrdiff_t s) {
  return w.L(i) * u[i - 1] + w.R(i) * u[i + 1] + w.U(i) * u[i - s] + w.D(i) * u[i + s];
}

// One lexicographic sweep of every free node: u_c += omega * m_c * (sum_nb w u_nb + f_c - u_c).
// omega = 1 is eq. (2), omega > 1 is eq. (3). Returns max |change| when kNorm. Only the left
// neighbour was written in this row, so everything else is computed off the dependency chain
// and the chain is one multiply-add per node.
template <bool kUniform, bool kRhs, bool kNorm>
inline double sweepLex(QLevel& L, double omega) {
  double* u = L.u.data();
  const double* __restrict f = L.f.data();
  const double* __restrict m = L.mask.data();
  const Weights<kUniform> w(L);
  const std::ptrdiff_t s = L.stride;
  double worst = 0.0;
  for (int py = 1; py <= L.h; ++py) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
    const std::ptrdiff_t e = b + L.w;
    double left = u[b - 1];
    for (std::ptrdiff_t i = b; i < e; ++i) {
      const double g = omega * m[i];
      double rest = w.R(i) * u[i + 1] + w.U(i) * u[i - s] + w.D(i) * u[i + s] - u[i];
      if constexpr (kRhs) rest += f[i];
      const double base = u[i] + g * rest;  // independent of the left neighbour
      const double next = base + (g * w.L(i)) * left;
      if constexpr (kNorm) worst = std::max(worst, std::abs(next - u[i]));
      u[i] = next;
      left = next;
    }
  }
  return worst;
}

// One row of one colour of red-black GS: nodes of one colour only read nodes of the other,
// so the loop has no dependence. Stride 2 over the nodes of the colour; fixed nodes get a zero
// mask (no branch on the node type). `skip` (even) leading cells of the row are left out.
template <bool kUniform, bool kRhs, bool kNorm>
inline double sweepColourRow(QLevel& L, const Weights<kUniform>& w, int py, int colour,
                             std::ptrdiff_t skip = 0) {
  double* __restrict u = L.u.data();
  const double* __restrict f = L.f.data();
  const double* __restrict m = L.mask.data();
  const std::ptrdiff_t s = L.stride;
  const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
  const std::ptrdiff_t e = b + L.w;
  double worst = 0.0;
  // First node of the colour in this row: padded (px + py) & 1 == colour, px starts at 1.
  for (std::ptrdiff_t i = b + skip + ((1 + py + colour) & 1); i < e; i += 2) {
    double rhs = neighbourSum<kUniform>(u, w, i, s) - u[i];
    if constexpr (kRhs) rhs += f[i];
    const double d = m[i] * rhs;
    u[i] += d;
    if constexpr (kNorm) worst = std::max(worst, std::abs(d));
  }
  return worst;
}

// `sweeps` full red-black sweeps in one pass over memory. Within a sweep, black row y - 1 is
// relaxed right after red row y, when all four of its red neighbours (rows y - 2, y - 1, y)
// are final; sweep k + 1 follows sweep k two rows behind, when the black rows around its red
// row are final in sweep k and not yet needed by it. Every node sees the same neighbour values
// as in one sweep after the other, so the result is the same, but the level streams through
// the cache once instead of `sweeps` times (a 2S + 3 row window stays in cache).
// row(py, colour, last) relaxes one row of one colour and returns its max |change| (wanted
// only when `last`, the final sweep). Always inlined, so that the vector kernels' clones
// (simd.hpp) keep their instruction set through it.
// settled(py) is called once for each row py, in order, as soon as rows py - 1, py and py + 1
// hold their final values (a pass that reads a row and its two neighbours, such as the
// residual, can then run on it while they are still in cache).
// Only the rows of `band` are relaxed: the rows just outside it act as the ghost border does.
template <class Row, class Settled>
[[gnu::always_inline]] inline double fusedRedBlack(RowBand band, int sweeps, Row row,
                                                   Settled settled) {
  double worst = 0.0;
  const int o = band.first - 1, h = band.last - o;  // rows o + 1 .. o + h
  for (int t = 1; t <= h + 1 + 2 * (sweeps - 1); ++t) {
    for (int k = 0; k < sweeps; ++k) {
      const int py = t - 2 * k;  // sweep k's red row at step t
      if (py < 1) break;         // sweep k and the later ones have not started
      const bool last = k + 1 == sweeps;
      if (py <= h) worst = std::max(worst, row(o + py, 0, last));
      if (py >= 2 && py <= h + 1) worst = std::max(worst, row(o + py - 1, 1, last));
    }
    // The last sweep's black row t - 2 (sweeps - 1) - 1 is done: it and every row above it
    // are final.
    const int final_row = t - 2 * (sweeps - 1) - 1;
    if (final_row >= 2) settled(o + final_row - 1);
  }
  if (h >= 1) settled(o + h);  // below the last row is the ghost border (or a fixed row)
  return worst;
}
template <class Row>
[[gnu::always_inline]] inline double fusedRedBlack(int h, int sweeps, Row row) {
  return fusedRedBlack(RowBand::all(h), sweeps, row, [](int) {});
}

// The scalar red-black sweep: the reference that redBlackSweep (vectors of nodes) is tested
// against.
template <bool kUniform, bool kRhs, bool kNorm>
inline double sweepRedBlack(QLevel& L) {
  const Weights<kUniform> w(L);
  return fusedRedBlack(L.h, 1, [&](int py, int colour, bool) {
    return sweepColourRow<kUniform, kRhs, kNorm>(L, w, py, colour);
  });
}

}  // namespace kernel

/// `sweeps` times kernel::sweepRedBlack, a vector of nodes at a time, in one pass over memory
/// (red_black_sweep.cpp); the same result. With `norm`, max |change| of the last sweep.
double redBlackSweep(QLevel& L, bool rhs, bool norm, int sweeps = 1);
/// The same on the rows of `band` only.
void redBlackSweepRows(QLevel& L, bool rhs, int sweeps, RowBand band);

/// One sweep over the level. kRhs: include f (coarse levels). kNorm: return max |change|.
template <bool kRhs, bool kNorm>
inline double relax(QLevel& L, Order order, double omega = 1.0) {
  if (order == Order::RedBlack) return redBlackSweep(L, kRhs, kNorm);
  return L.uniform ? kernel::sweepLex<true, kRhs, kNorm>(L, omega)
                   : kernel::sweepLex<false, kRhs, kNorm>(L, omega);
}

/// `sweeps` red-black sweeps without the norm, then the residual (residual(), or with `drop`
/// > 0 residualDroppingConverged()), in the same pass over memory: each row's residual is
/// taken as soon as its neighbour rows are final. The same result as the two calls.
void redBlackSweepThenResidual(QLevel& L, bool rhs, int sweeps, double drop);
/// The same on the rows of `band` only (the residual of those rows).
void redBlackSweepThenResidual(QLevel& L, bool rhs, int sweeps, double drop, RowBand band);

/// `count` sweeps without the norm (the smoothing steps of a V-cycle).
template <bool kRhs>
inline void relaxTimes(QLevel& L, Order order, int count) {
  if (count <= 0) return;
  if (order == Order::RedBlack) {
    redBlackSweep(L, kRhs, false, count);
    return;
  }
  for (int a = 0; a < count; ++a) relax<kRhs, false>(L, order);
}

/// r = f - (I - W) u on free nodes, 0 on fixed nodes (ghost border stays 0).
void residual(QLevel& L);
/// The same, with r = 0 also where |r| < drop * u: nodes whose relative residual is already
/// far below the tolerance (fmg_linear.cpp, "Converged nodes leave the coarse correction").
void residualDroppingConverged(QLevel& L, double drop);
/// The residual (with `drop` > 0: residualDroppingConverged's) of padded rows first..last
/// only, clipped to the interior; the other rows of r keep their values.
void residualOfRows(QLevel& L, int first, int last, double drop);
/// u = the Dirichlet data (goal nodes keep their value, every other node 0) and r = its
/// residual, W u on the free neighbours of a goal and 0 elsewhere: the same bits as residual()
/// after that u, but only the rows beside a goal are evaluated (the FMG start's b_0).
void residualOfGoalData(QLevel& L);

/// Relative residual of the solution level (f = 0): max over free reachable nodes with q > 0
/// of |sum w q_nb - q_c| / q_c. `underflowed` counts free reachable nodes where q == 0 (or
/// NaN), whose relative residual is undefined (q underflowed, or the iteration has not reached
/// them yet); `negative` those where q < 0 (an overshoot of a coarse correction in the tail
/// of q, which later cycles remove). `min_q` is the smallest q > 0 there. `max` is NaN if any
/// node's relative residual is.
/// `active`: the first and last rows holding a free reachable node whose relative residual is
/// not below `mark` (or whose q is not positive); empty (first > last) if none.
/// `above`: the free reachable nodes with q > 0 whose relative residual is not below
/// `above_mark`; with `rows_above`, the rows holding one, in order (the seeds of
/// relaxAboveThreshold, worklist_relaxation.hpp).
struct RelativeResidual {
  double max = 0.0;
  long long underflowed = 0;
  long long negative = 0;
  long long above = 0;
  double min_q = std::numeric_limits<double>::infinity();
  RowBand active{1 << 30, -1};
};
RelativeResidual relativeResidual(const QLevel& L,
                                  double mark = std::numeric_limits<double>::infinity(),
                                  double above_mark = std::numeric_limits<double>::infinity(),
                                  std::vector<int>* rows_above = nullptr);

/// max |u - prev| over the level (the update norm of a whole V-cycle), and prev = u for the
/// next cycle: one pass instead of a copy plus a compare.
/// NaN if any node changed by NaN.
double takeChange(QLevel& L);

/// The one-thread parts of residualOfRows, relativeResidual and takeChange on padded rows
/// lo..hi (within the interior for the first two), for a caller that splits the rows over the
/// threads of its own parallel region (red_black_sweep.cpp).
void residualOfBand(QLevel& L, int lo, int hi, double drop);
RelativeResidual relativeResidualOfBand(const QLevel& L, double mark, double above_mark,
                                        std::vector<int>* rows_above, int lo, int hi);
double takeChangeOfBand(QLevel& L, int lo, int hi);

/// What a solution level's cycle ends with: its update norm (takeChange) and its relative
/// residual.
struct CycleNorms {
  double update = 0.0;
  RelativeResidual residual;
};
/// `sweeps` red-black sweeps without f (relaxTimes<false>), then takeChange(L) and
/// relativeResidual(L, mark, above_mark, rows_above), each row's part as soon as the rows
/// beside it are final: the same results as the three calls, in one pass over memory
/// (red_black_sweep.cpp).
CycleNorms redBlackSweepThenNorms(QLevel& L, int sweeps, double mark, double above_mark,
                                  std::vector<int>* rows_above);

}  // namespace hbvp::detail
