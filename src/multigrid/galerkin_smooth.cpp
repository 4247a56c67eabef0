// Lexicographic Gauss-Seidel and the residual on a Galerkin level (9-point operator), a vector
// of nodes at a time (simd.hpp: 8, 4 or 2).
//
// Gauss-Seidel in lexicographic order is a recurrence along each row:
//   u_x = (rest_x - a3_x u_(x-1)) d_x,   rest_x = f_x - (the 7 neighbours other than west),
// where the rows above are final and the east and south neighbours still hold their old
// values. rest, A_x = rest_x d_x and B_x = -a3_x d_x do not depend on the recurrence, so they
// are computed for 8 nodes at once; u_x = A_x + B_x u_(x-1) is then solved for the 8 nodes by
// a prefix scan (three steps that compose the affine maps 1, 2 and 4 nodes apart), and only
// the last node of each block of 8 is carried to the next. As a scalar loop the recurrence costs
// a multiply-add and a multiply per node in sequence and was about a quarter of a default
// solve on the 1000^2-class maps. The scan only reassociates the recurrence: |B| < 1, so it
// changes u by rounding only.
//
// The smoother runs on one thread whatever SolverOptions::threads says: row y needs row y - 1
// of the same sweep, so the only schedule with the serial bits is a wavefront (thread t takes
// rows t, t + T, ..., each waiting for the row above to pass it). Built and measured on this
// 2-core machine, it gained nothing at any publishing grain from 8 to 256 columns (the cache
// lines of the row above cross cores on every row). The residual is parallel, by rows.
#include <algorithm>

#include "kernels/parallel.hpp"
#include "kernels/simd.hpp"
#include "multigrid/galerkin.hpp"

namespace hbvp::detail {
namespace {

using simd::loadFloats;

// The prefix scan on a block of 8 nodes held in P = 8 / N vectors, whatever the width N, so
// that every width rounds alike. Step S: node k's map now reaches back to node k - 2S (or to
// the block's start): lane k of the block takes lane k - S of it, the first S lanes from the
// fill (0 for A, 1 for B).
constexpr int kScan = 8;
template <int S, class V, int P>
[[gnu::always_inline]] inline void compose(V (&A)[P], V (&B)[P]) {
  constexpr int N = simd::kLanesIn<V>;
  V sa[P], sb[P];
  simd::unroll<P>([&](auto part) __attribute__((always_inline)) {
    constexpr int p = decltype(part)::value;
    V fa{}, fb = simd::splat<V>(1.0);
    if constexpr (S < N) {  // from this vector and the one before it
      if constexpr (p > 0) {
        fa = A[p - 1];
        fb = B[p - 1];
      }
      sa[p] = simd::shuffle<simd::ShiftIn<S>>(fa, A[p]);
      sb[p] = simd::shuffle<simd::ShiftIn<S>>(fb, B[p]);
    } else {  // a whole vector S / N before
      constexpr int q = p - S / N;
      if constexpr (q >= 0) {
        fa = A[q];
        fb = B[q];
      }
      sa[p] = fa;
      sb[p] = fb;
    }
  });
  simd::unroll<P>([&](auto part) __attribute__((always_inline)) {
    constexpr int p = decltype(part)::value;
    A[p] += B[p] * sa[p];
    B[p] *= sb[p];
  });
}

// The 9 coefficient planes of a level, offset to padded index 0.
struct Planes {
  const float* k[9];
  explicit Planes(const GalerkinLevel& L) {
    for (int j = 0; j < 9; ++j) k[j] = L.a.data() + static_cast<std::size_t>(j) * L.padded();
  }
  /// sum_k a_k u_(i + offset k) for a vector of nodes from i, k in order; without the west and
  /// centre terms (3, 4) unless kAll. The same sums, in the same order, as the scalar tails.
  template <class V, bool kAll>
  [[gnu::always_inline]] V apply(const double* u, std::ptrdiff_t i, std::ptrdiff_t s) const {
    using simd::load;
    const double* n = u + i - s;
    const double* so = u + i + s;
    V sum = loadFloats<V>(k[0] + i) * load<V>(n - 1) + loadFloats<V>(k[1] + i) * load<V>(n) +
            loadFloats<V>(k[2] + i) * load<V>(n + 1);
    if constexpr (kAll) {
      sum = sum + loadFloats<V>(k[3] + i) * load<V>(u + i - 1) +
            loadFloats<V>(k[4] + i) * load<V>(u + i);
    }
    return sum + loadFloats<V>(k[5] + i) * load<V>(u + i + 1) +
           loadFloats<V>(k[6] + i) * load<V>(so - 1) + loadFloats<V>(k[7] + i) * load<V>(so) +
           loadFloats<V>(k[8] + i) * load<V>(so + 1);
  }
  /// The same sum for node i alone (the row tails).
  template <bool kAll>
  double apply1(const double* u, std::ptrdiff_t i, std::ptrdiff_t s) const {
    const double* n = u + i - s;
    const double* so = u + i + s;
    double sum = k[0][i] * n[-1] + k[1][i] * n[0] + k[2][i] * n[1];
    if constexpr (kAll) sum = sum + k[3][i] * u[i - 1] + k[4][i] * u[i];
    return sum + k[5][i] * u[i + 1] + k[6][i] * so[-1] + k[7][i] * so[0] + k[8][i] * so[1];
  }
};

// The residual r = f - A u of interior row y (0 on dead nodes).
template <class V>
[[gnu::always_inline]] inline void residualRow(GalerkinLevel& L, const Planes& c, int y) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const double* u = L.u.data();
  const double* f = L.f.data();
  const double* d = L.dinv.data();
  double* r = L.r.data();
  const std::ptrdiff_t s = L.stride;
  const std::ptrdiff_t b = y * s + 1, e = b + L.w;
  // r = 0 on the dead ends of the row, the vectors that hold a live node in full.
  const auto [lo, hi] = nodesOf(L.liveIn(y), b, e, kLanes);
  std::fill(r + b, r + lo, 0.0);
  std::ptrdiff_t i = lo;
  for (; i + kLanes <= e && i < hi; i += kLanes) {
    const V au = c.apply<V, true>(u, i, s);
    const V live = simd::load<V>(d + i);
    simd::store(r + i, live != 0.0 ? simd::load<V>(f + i) - au : V{});
  }
  if (i >= hi) {
    std::fill(r + i, r + e, 0.0);
    return;
  }
  for (; i < e; ++i) {
    r[i] = d[i] != 0.0 ? f[i] - c.apply1<true>(u, i, s) : 0.0;
  }
}

template <class V>
[[gnu::always_inline]] inline void galerkinSmoothLanes(GalerkinLevel& L, int sweeps,
                                                       bool then_residual, int first, int last) {
  constexpr int kLanes = simd::kLanesIn<V>, kParts = kScan / kLanes;
  double* u = L.u.data();
  const double* f = L.f.data();
  const double* d = L.dinv.data();
  const Planes c(L);
  const std::ptrdiff_t s = L.stride;
  // `first_sweep`: the row's dead ends are set to 0 then, and stay so for the later sweeps.
  auto row = [&](int y, bool first_sweep) __attribute__((always_inline)) {
    const std::ptrdiff_t b = y * s + 1, e = b + L.w;
    // Only the blocks that hold a live node; the dead ends of the row get u = 0, which is
    // what the recurrence gives a dead node (d = 0), so the live nodes get the same bits.
    const auto [lo, hi] = nodesOf(L.liveIn(y), b, e, kScan);
    if (first_sweep) std::fill(u + b, u + lo, 0.0);
    V west = simd::splat<V>(u[lo - 1]);  // in every lane: the left ghost or a dead node's 0
    std::ptrdiff_t i = lo;
    for (; i + kScan <= e && i < hi; i += kScan) {
      V A[kParts], B[kParts];
      simd::unroll<kParts>([&](auto part) __attribute__((always_inline)) {
        const std::ptrdiff_t j = i + decltype(part)::value * kLanes;
        const V sum = c.apply<V, false>(u, j, s);
        const V dv = simd::load<V>(d + j);
        A[part] = (simd::load<V>(f + j) - sum) * dv;
        B[part] = -(loadFloats<V>(c.k[3] + j) * dv);
      });
      compose<1>(A, B);
      compose<2>(A, B);
      compose<4>(A, B);
      V x;
      simd::unroll<kParts>([&](auto part) __attribute__((always_inline)) {
        x = A[part] + B[part] * west;
        simd::store(u + i + decltype(part)::value * kLanes, x);
      });
      // The last lane to every lane in one permute: the carried recurrence is the row's
      // critical path, and a lane extract then a broadcast is one step longer (2% of the sweep).
      west = simd::shuffle<simd::Last>(x, x);
    }
    if (i >= hi) {
      if (first_sweep) std::fill(u + i, u + e, 0.0);
      return;
    }
    for (double w = west[0]; i < e; ++i) {
      const double rest = f[i] - c.apply1<false>(u, i, s);
      w = (rest - c.k[3][i] * w) * d[i];
      u[i] = w;
    }
  };
  // Sweep k + 1 relaxes row y - 1 right after sweep k relaxed row y: rows y - 2 .. y then
  // hold exactly what sweep k + 1 would see one sweep after the other (a 9-point row reads
  // only its own row and the two beside it), so the result is the same and the level streams
  // through the cache once per call instead of once per sweep.
  // With then_residual, row y's residual is taken as soon as rows y - 1 .. y + 1 are final
  // (the last sweep has passed row y + 1), while they are still in cache.
  // Rows first..last only (all: 1..h); the rows just outside them are held fixed.
  first = std::max(first, 1);
  last = std::min(last, L.h);
  for (int t = first; t <= last + sweeps - 1; ++t) {
    for (int k = 0; k < sweeps; ++k) {
      const int y = t - k;
      if (y < first) break;
      if (y <= last) row(y, k == 0);
    }
    if (then_residual && t - sweeps >= first) residualRow<V>(L, c, t - sweeps);
  }
  // The loop took rows first .. last - 1.
  if (then_residual && last >= first) residualRow<V>(L, c, last);
}

template <class V>
[[gnu::always_inline]] inline void galerkinResidualRowsLanes(GalerkinLevel& L, int lo, int hi) {
  const Planes c(L);
  for (int y = lo; y <= hi; ++y) residualRow<V>(L, c, y);
}

HBVP_SIMD_KERNEL(void, galerkinResidualRows, (GalerkinLevel & L, int lo, int hi), (L, lo, hi))

}  // namespace

HBVP_SIMD_KERNEL(void, galerkinSmooth,
                 (GalerkinLevel & L, int sweeps, bool then_residual, int first, int last),
                 (L, sweeps, then_residual, first, last))

void galerkinResidual(GalerkinLevel& L) {
  forRows(1, L.h, static_cast<std::size_t>(L.stride),
          [&](int, int, int lo, int hi) { galerkinResidualRows(L, lo, hi); });
}

}  // namespace hbvp::detail
