// The per-node passes of a QLevel besides the smoothers, a vector of nodes at a time: the residual
// of (I - W) u = f, the update norm of a cycle, the relative residual of the solution level,
// its field ln q, and back from a field to u for a warm start. Each reads the whole level once per
// cycle (per sweep, for GS and SOR). As scalar loops they were about a fifth of a default solve on
// willow_garage (perf), much of it a running maximum that the compiler kept in memory.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "kernels/level_memory.hpp"
#include "qspace/norm_rows.hpp"
#include "kernels/parallel.hpp"
#include "qspace/relax.hpp"
#include "qspace/residual_row.hpp"
#include "kernels/simd.hpp"
#include "qspace/simd_weights.hpp"

namespace hbvp::detail {
namespace {

template <class V, bool kUniform, bool kDrop>
[[gnu::always_inline]] inline void residualRows(QLevel& L, int first, int last, double drop) {
  const kernel::Weights<kUniform> w(L);
  const simd::Weights<V, kUniform> vw(L);
  for (int py = first; py <= last; ++py) residualRowOf<V, kUniform, kDrop>(L, w, vw, py, drop);
}

template <class V, bool kUniform>
[[gnu::always_inline]] inline RelativeResidual relativeRows(const QLevel& L, double mark,
                                                            double above_mark,
                                                            std::vector<int>* rows_above, int lo,
                                                            int hi) {
  RelativeRows<V, kUniform> rows(L, mark, above_mark, rows_above);
  for (int py = lo; py <= hi; ++py) rows.row(py);
  return rows.result();
}

template <class V>
[[gnu::always_inline]] inline void residualOfBandLanes(QLevel& L, int first, int last,
                                                       double drop) {
  if (drop > 0.0) {
    L.uniform ? residualRows<V, true, true>(L, first, last, drop)
              : residualRows<V, false, true>(L, first, last, drop);
  } else {
    L.uniform ? residualRows<V, true, false>(L, first, last, drop)
              : residualRows<V, false, false>(L, first, last, drop);
  }
}

template <class V>
[[gnu::always_inline]] inline void goalDataLanes(QLevel& L) {
  const Node* node = L.node.data();
  double* u = L.u.data();
  const std::size_t n = L.padded();
  for (std::size_t i = 0; i < n; ++i) u[i] = node[i] == Node::Goal ? u[i] : 0.0;  // vectorised
}

template <class V>
[[gnu::always_inline]] inline RelativeResidual relativeResidualOfBandLanes(
    const QLevel& L, double mark, double above_mark, std::vector<int>* rows_above, int lo, int hi) {
  return L.uniform ? relativeRows<V, true>(L, mark, above_mark, rows_above, lo, hi)
                   : relativeRows<V, false>(L, mark, above_mark, rows_above, lo, hi);
}

template <class V>
[[gnu::always_inline]] inline double takeChangeOfBandLanes(QLevel& L, int lo, int hi) {
  ChangeRows<V> change(L);
  change.nodes(lo * L.stride, (hi + 1) * L.stride);
  return change.result();
}

/// ln g of the nodes at map columns x .. x + lanes - 1 of a row whose ln g at column 0 is
/// `row_gauge`: toField adds it and startFromField subtracts it, the same bits both ways.
template <class V>
[[gnu::always_inline]] inline V logGaugeAt(const QLevel& L, V row_gauge, V lane, int x) {
  return row_gauge + simd::splat<V>(L.gauge.ax) * (lane + static_cast<double>(x));
}

template <class V>
[[gnu::always_inline]] inline Field toFieldLanes(const QLevel& L) {
  // As Field::fromQ, without the intermediate grid of q: the output is the one fresh array.
  // std::log per node was a tenth of a kept 513^2 paper solve; simd::log runs a vector at a
  // time, the row tails through the same function (padded with 1), so every node rounds alike.
  using M = simd::MaskOf<V>;
  constexpr int kLanes = simd::kLanesIn<V>;
  // Each row is computed into `row` and appended: the output is written once, not filled
  // first (a pass over 13.6 MB on willow_garage).
  std::vector<double> values = outputValues(static_cast<std::size_t>(L.w) * L.h);
  std::vector<double> row(static_cast<std::size_t>(L.w));
  const double ninf = -std::numeric_limits<double>::infinity();
  const auto* node = reinterpret_cast<const unsigned char*>(L.node.data());
  const unsigned char* reach = L.reach.data();
  const double* u = L.u.data();
  constexpr auto kGoal = static_cast<long long>(Node::Goal);
  // ln q = ln u + ln g, ln g linear along the row: at map column x + k, ln g(x + 1, y + 1).
  const bool gauged = L.gauge.active();
  const V lane = simd::iota<V>();
  for (int y = 0; y < L.h; ++y) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, y + 1));
    double* out = row.data();
    const V row_gauge = simd::splat<V>(L.gauge.logAt(1.0, y + 1.0));
    for (int x = 0; x < L.w; x += kLanes) {
      const std::ptrdiff_t i = b + x;
      const int n = std::min(kLanes, L.w - x);
      V q = simd::splat<V>(1.0);
      M keep{}, goal{};
      if (n == kLanes) {
        q = simd::load<V>(u + i);
        keep = simd::loadFlags<V>(reach + i);
        goal = simd::loadBytes<V>(node + i) == kGoal;
      } else {
        for (int k = 0; k < n; ++k) {
          q[k] = u[i + k];
          keep[k] = reach[i + k] != 0 ? -1 : 0;
          goal[k] = node[i + k] == kGoal ? -1 : 0;
        }
      }
      // Goals hold q = 1 (ln q = 0); free cells not reached and cells with q <= 0 get -inf.
      V l = simd::log(q);
      if (gauged) l += logGaugeAt(L, row_gauge, lane, x);
      const V v = simd::select(goal, V{}, simd::select(keep & (q > 0.0), l, simd::splat<V>(ninf)));
      if (n == kLanes) {
        simd::store(out + x, v);
      } else {
        for (int k = 0; k < n; ++k) out[x + k] = v[k];
      }
    }
    values.insert(values.end(), row.begin(), row.end());
  }
  return Field{Grid<double>::fromValues(L.w, L.h, std::move(values))};
}

template <class V>
[[gnu::always_inline]] inline void startFromFieldLanes(QLevel& L, const Field& field) {
  // u = e^(min(ln q, 0) - ln g) on free nodes; fixed nodes keep their Dirichlet values. A
  // scalar std::exp per node was 2% of a willow_garage replan (perf). The row tails run
  // through simd::exp too, so every node rounds alike.
  constexpr int kLanes = simd::kLanesIn<V>;
  const double* lq = field.log_q.values().data();
  const double* mask = L.mask.data();
  double* u = L.u.data();
  const bool gauged = L.gauge.active();
  const V lane = simd::iota<V>();
  for (int y = 0; y < L.h; ++y) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, y + 1));
    const double* l_row = lq + static_cast<std::ptrdiff_t>(y) * L.w;
    const V row_gauge = simd::splat<V>(L.gauge.logAt(1.0, y + 1.0));
    for (int x = 0; x < L.w; x += kLanes) {
      const std::ptrdiff_t i = b + x;
      const int n = std::min(kLanes, L.w - x);
      V l{}, m{}, old{};
      if (n == kLanes) {
        l = simd::load<V>(l_row + x);
        m = simd::load<V>(mask + i);
        old = simd::load<V>(u + i);
      } else {
        for (int k = 0; k < n; ++k) {
          l[k] = l_row[x + k];
          m[k] = mask[i + k];
          old[k] = u[i + k];
        }
      }
      V e = simd::select(0.0 < l, V{}, l);  // ln q <= 0; NaN stays NaN, as with std::min
      if (gauged) e -= logGaugeAt(L, row_gauge, lane, x);
      const V v = simd::select(m != 0.0, simd::exp(e), old);
      if (n == kLanes) {
        simd::store(u + i, v);
      } else {
        for (int k = 0; k < n; ++k) u[i + k] = v[k];
      }
    }
  }
}

}  // namespace

HBVP_SIMD_KERNEL(void, residualOfBand, (QLevel & L, int first, int last, double drop),
                 (L, first, last, drop))
HBVP_SIMD_KERNEL(RelativeResidual, relativeResidualOfBand,
                 (const QLevel& L, double mark, double above_mark, std::vector<int>* rows_above,
                  int lo, int hi),
                 (L, mark, above_mark, rows_above, lo, hi))
HBVP_SIMD_KERNEL(double, takeChangeOfBand, (QLevel & L, int lo, int hi), (L, lo, hi))

// Rows are independent in these passes, and their norms combine by max, min and counts
// (norm_rows.hpp: merge): a band of rows per thread (parallel.hpp), the same results.
void residualOfRows(QLevel& L, int first, int last, double drop) {
  forRows(std::max(first, 1), std::min(last, L.h), static_cast<std::size_t>(L.stride),
          [&](int, int, int lo, int hi) { residualOfBand(L, lo, hi, drop); });
}

namespace {
RelativeResidual relativeResidualOfRows(const QLevel& L, double mark, double above_mark,
                                        std::vector<int>* rows_above, int first, int last) {
  const int bands = bandsFor(first, last, static_cast<std::size_t>(L.stride));
  if (bands == 1) return relativeResidualOfBand(L, mark, above_mark, rows_above, first, last);
  std::array<CycleNorms, kMaxThreads> part;
  std::array<std::vector<int>, kMaxThreads>& lists = bandRowLists();
  forBands(first, last, bands, [&](int b, int, int lo, int hi) {
    const auto k = static_cast<std::size_t>(b);
    part[k].residual = relativeResidualOfBand(L, mark, above_mark,
                                              rows_above != nullptr ? &lists[k] : nullptr, lo, hi);
  });
  return combine(part.data(), bands, lists.data(), rows_above).residual;
}
}  // namespace

RelativeResidual relativeResidual(const QLevel& L, double mark, double above_mark,
                                  std::vector<int>* rows_above) {
  return relativeResidualOfRows(L, mark, above_mark, rows_above, 1, L.h);
}

namespace {
double takeChangeOfRows(QLevel& L, int first, int last) {
  const int bands = bandsFor(first, last, static_cast<std::size_t>(L.stride));
  if (bands == 1) return takeChangeOfBand(L, first, last);
  std::array<double, kMaxThreads> part{};
  forBands(first, last, bands, [&](int b, int, int lo, int hi) {
    part[static_cast<std::size_t>(b)] = takeChangeOfBand(L, lo, hi);
  });
  double m = part[0];
  for (int b = 1; b < bands; ++b) m = maxOrNaN(m, part[static_cast<std::size_t>(b)]);
  return m;
}
}  // namespace

double takeChange(QLevel& L) {
  return takeChangeOfRows(L, 0, L.h + 1);
}

void residual(QLevel& L) {
  residualOfRows(L, 1, L.h, 0.0);
}

namespace {
HBVP_SIMD_KERNEL(void, goalData, (QLevel & L), (L))
}  // namespace

void residualOfGoalData(QLevel& L) {
  goalData(L);
  const std::size_t n = L.padded();
  // L.goals is in index order (finishLevel): rows g0 + 1 .. g1 - 1 hold every goal.
  const auto s = static_cast<std::size_t>(L.stride);
  const int g0 = L.goals.empty() ? L.h + 1 : static_cast<int>(L.goals.front() / s) - 1;
  const int g1 = L.goals.empty() ? L.h + 1 : static_cast<int>(L.goals.back() / s) + 1;
  double* r = L.r.data();
  // Away from the goals every term of the residual is +0: the rows are zeroed instead.
  std::fill(r + s, r + static_cast<std::size_t>(std::max(g0, 1)) * s, 0.0);
  std::fill(r + static_cast<std::size_t>(std::min(g1 + 1, L.h + 1)) * s, r + n - s, 0.0);
  residualOfRows(L, g0, g1, 0.0);
}

void residualDroppingConverged(QLevel& L, double drop) {
  residualOfRows(L, 1, L.h, drop);
}

HBVP_SIMD_KERNEL(Field, toField, (const QLevel& L), (L))
HBVP_SIMD_KERNEL(void, startFromField, (QLevel & L, const Field& field), (L, field))

}  // namespace hbvp::detail
