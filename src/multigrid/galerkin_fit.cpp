// Interpolation fitted to the field (GalerkinHierarchy::fitTo): the default solver's q-space
// attempt rebuilds its coarse levels once, from a field already right to a relative residual
// of 0.1, with each fine node's row of P scaled so that P reproduces that field there.
//
// Why: q falls exponentially into deep rooms (e^-139 at the back of willow_garage), and the
// operator-dependent P reproduces that fall between coarse nodes only roughly. A coarse
// correction then reaches the deep rooms with a relative error of its own, which the next
// cycles must remove: the deep rooms settle about 10 units of ln q a cycle, and they set the
// cycle count (docs/numerics.md, "Where the error of the q-space cycles sits, by depth"). With
// P fitted to a field of the right shape the coarse levels see that fall: willow_garage 16 ->
// 6 cycles. Each weight of a fine node f is multiplied by t_f / sum_J P_fJ t_J, clamped to
// [1/2, 2] (wider clamps, or fitting to a rougher field, made some maps slower: numerics.md).
#include "multigrid/galerkin.hpp"
#include "multigrid/galerkin_rows.hpp"

namespace hbvp::detail {
namespace {

using galerkin_rows::ifBothPositive;
using galerkin_rows::kVector;
using galerkin_rows::ldf;
using galerkin_rows::stf;

constexpr double kFitClamp = 2.0;

// The field at fine columns 2I, 2I + 1 and 2I + 2 of fine row y, for the lanes' coarse
// columns I, I + 1, ... (V = double: one node, through FitField::at); negative values as 0.
template <class V>
struct Columns {
  V even, odd, next;
};
template <class V>
[[gnu::always_inline]] inline Columns<V> columnsAt(const FitField& t, int y, int I) {
  if constexpr (kVector<V>) {
    constexpr int N = simd::kLanesIn<V>;
    const double* row = t.u + y * t.stride + 2 * I;
    const V a = simd::load<V>(row), b = simd::load<V>(row + N);
    const V even = simd::shuffle<simd::Evens>(a, b);
    const V odd = simd::shuffle<simd::Odds>(a, b);
    const V next = simd::shuffle<simd::ShiftOut>(even, simd::splat<V>(row[2 * N]));
    auto positive = [](V v) __attribute__((always_inline)) {
      return v > 0.0 ? v : V{};
    };
    return {positive(even), positive(odd), positive(next)};
  } else {
    return {t.at(2 * I, y), t.at(2 * I + 1, y), t.at(2 * I + 2, y)};
  }
}

// Scales the weights `slots` of fine node f (value tf) at coarse column I by tf / (their sum
// against the coarse values tc), clamped, where that sum and tf are positive. The scalar
// order of operations in every lane; the comparisons stand alone in their ?: (see
// galerkin_rows::ifNonzero).
template <class V, int N>
[[gnu::always_inline]] inline void fitRow(float* const (&w)[N], std::ptrdiff_t I, const V (&tc)[N],
                                          V tf) {
  V sum{};
  for (int k = 0; k < N; ++k) sum += ldf<V>(w[k] + I) * tc[k];
  const V x = tf / sum;
  const V low = x < 1.0 / kFitClamp ? V{} + 1.0 / kFitClamp : x;  // std::clamp's order
  const V scale = ifBothPositive(sum, tf, kFitClamp < low ? V{} + kFitClamp : low);
  for (int k = 0; k < N; ++k) {
    const V wk = ldf<V>(w[k] + I);
    stf(w[k] + I, scale > 0.0 ? wk * scale : wk);
  }
}

float* planeRow(UninitialisedLevelArray<float>& p, const GalerkinLevel& G, int slot, int J) {
  return p.data() + static_cast<std::size_t>(slot) * G.padded() + G.at(0, J);
}

// The coarse columns from lo whose fine columns 2I .. 2I + 2N are inside t's padded rows, and
// rows 2J .. 2J + 2 likewise, a vector at a time; the rest one node at a time (FitField::at,
// 0 outside).
template <class V, class F>
[[gnu::always_inline]] inline void forColumns(const FitField& t, int J, int lo, int hi, F&& f) {
  constexpr int N = kVector<V> ? simd::kLanesIn<V> : 1;
  int I = lo;
  if (lo >= 0 && 2 * J + 2 <= t.h + 1) {
    for (; I + N - 1 <= hi && 2 * I + 2 * N <= t.w + 1; I += N) f(V{}, I);
  }
  for (; I <= hi; ++I) f(0.0, I);
}

template <class V>
[[gnu::always_inline]] inline void fitEdgeWeightsLanes(UninitialisedLevelArray<float>& p,
                                                       const GalerkinLevel& G, const FitField& t,
                                                       int J, int lo, int hi) {
  float* const h[2] = {planeRow(p, G, kH0, J), planeRow(p, G, kH1, J)};
  float* const v[2] = {planeRow(p, G, kV0, J), planeRow(p, G, kV1, J)};
  forColumns<V>(
      t, J, lo, hi, [&](auto lanes, int I) __attribute__((always_inline)) {
        using L = decltype(lanes);
        const Columns<L> on = columnsAt<L>(t, 2 * J, I), between = columnsAt<L>(t, 2 * J + 1, I),
                         below = columnsAt<L>(t, 2 * J + 2, I);
        fitRow<L, 2>(h, I, {on.even, on.next}, on.odd);
        fitRow<L, 2>(v, I, {on.even, below.even}, between.even);
      });
}

template <class V>
[[gnu::always_inline]] inline void fitCellWeightsLanes(UninitialisedLevelArray<float>& p,
                                                       const GalerkinLevel& G, const FitField& t,
                                                       int J, int lo, int hi) {
  float* const d[4] = {planeRow(p, G, kD00, J), planeRow(p, G, kD10, J), planeRow(p, G, kD01, J),
                       planeRow(p, G, kD11, J)};
  forColumns<V>(
      t, J, lo, hi, [&](auto lanes, int I) __attribute__((always_inline)) {
        using L = decltype(lanes);
        const Columns<L> on = columnsAt<L>(t, 2 * J, I), between = columnsAt<L>(t, 2 * J + 1, I),
                         below = columnsAt<L>(t, 2 * J + 2, I);
        fitRow<L, 4>(d, I, {on.even, on.next, below.even, below.next}, between.odd);
      });
}

}  // namespace

HBVP_SIMD_KERNEL(void, fitEdgeWeights,
                 (UninitialisedLevelArray<float> & p, const GalerkinLevel& G, const FitField& t,
                  int J, int lo, int hi),
                 (p, G, t, J, lo, hi))
HBVP_SIMD_KERNEL(void, fitCellWeights,
                 (UninitialisedLevelArray<float> & p, const GalerkinLevel& G, const FitField& t,
                  int J, int lo, int hi),
                 (p, G, t, J, lo, hi))

bool GalerkinHierarchy::fitTo(const QLevel& fine) {
  if (levels_.empty() || !levels_[0].symmetric) return false;
  const FitField t{fine.u.data(), fine.stride, fine.w, fine.h};
  coarsenAll(fine, &t);
  fitted_ = true;
  return true;
}

}  // namespace hbvp::detail
