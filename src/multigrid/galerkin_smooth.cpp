// Lexicographic Gauss-Seidel and the residual on a Galerkin level (9-point operator), eight
// nodes per vector.
//
// Gauss-Seidel in lexicographic order is a recurrence along each row:
//   u_x = (rest_x - a3_x u_(x-1)) d_x,   rest_x = f_x - (the 7 neighbours other than west),
// where the rows above are final and the east and south neighbours still hold their old
// values. rest, A_x = rest_x d_x and B_x = -a3_x d_x do not depend on the recurrence, so they
// are computed for 8 nodes at once; u_x = A_x + B_x u_(x-1) is then solved for the 8 nodes by
// a prefix scan (three steps that compose the affine maps 1, 2 and 4 nodes apart), and only
// the last node of each vector is carried to the next. As a scalar loop the recurrence costs
// a multiply-add and a multiply per node in sequence and was about a quarter of a default
// solve on the 1000^2-class maps. The scan only reassociates the recurrence: |B| < 1, so it
// changes u by rounding only.
#include <algorithm>

#include "multigrid/galerkin.hpp"
#include "solve/simd.hpp"

namespace hbvp::detail {
namespace {

using simd::kLanes;
using simd::loadFloats;
using simd::Mask;
using simd::Vec;

// Lanes shifted up by S (lane k takes lane k - S), the first S lanes from `fill`.
template <int S>
[[gnu::always_inline]] inline Vec shiftUp(Vec v, Vec fill) {
  if constexpr (S == 1) {
    return __builtin_shuffle(fill, v, Mask{7, 8, 9, 10, 11, 12, 13, 14});
  } else if constexpr (S == 2) {
    return __builtin_shuffle(fill, v, Mask{6, 7, 8, 9, 10, 11, 12, 13});
  } else {
    static_assert(S == 4);
    return __builtin_shuffle(fill, v, Mask{4, 5, 6, 7, 8, 9, 10, 11});
  }
}

// One scan step: node k's map now reaches back to node k - 2S (or to the vector's start).
template <int S>
[[gnu::always_inline]] inline void compose(Vec& A, Vec& B) {
  A += B * shiftUp<S>(A, Vec{});
  B *= shiftUp<S>(B, simd::splat(1.0));
}

// The 9 coefficient planes of a level, offset to padded index 0.
struct Planes {
  const float* k[9];
  explicit Planes(const GalerkinLevel& L) {
    for (int j = 0; j < 9; ++j) k[j] = L.a.data() + static_cast<std::size_t>(j) * L.padded();
  }
  /// sum_k a_k u_(i + offset k) for 8 nodes from i, k in order; without the west and centre
  /// terms (3, 4) unless kAll. The same sums, in the same order, as the scalar tails.
  template <bool kAll>
  [[gnu::always_inline]] Vec apply(const double* u, std::ptrdiff_t i, std::ptrdiff_t s) const {
    const double* n = u + i - s;
    const double* so = u + i + s;
    Vec sum = loadFloats(k[0] + i) * simd::load(n - 1) + loadFloats(k[1] + i) * simd::load(n) +
              loadFloats(k[2] + i) * simd::load(n + 1);
    if constexpr (kAll) {
      sum = sum + loadFloats(k[3] + i) * simd::load(u + i - 1) +
            loadFloats(k[4] + i) * simd::load(u + i);
    }
    return sum + loadFloats(k[5] + i) * simd::load(u + i + 1) +
           loadFloats(k[6] + i) * simd::load(so - 1) + loadFloats(k[7] + i) * simd::load(so) +
           loadFloats(k[8] + i) * simd::load(so + 1);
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
[[gnu::always_inline]] inline void residualRow(GalerkinLevel& L, const Planes& c, int y) {
  const double* u = L.u.data();
  const double* f = L.f.data();
  const double* d = L.dinv.data();
  double* r = L.r.data();
  const std::ptrdiff_t s = L.stride;
  const std::ptrdiff_t b = y * s + 1, e = b + L.w;
  std::ptrdiff_t i = b;
  for (; i + kLanes <= e; i += kLanes) {
    const Vec au = c.apply<true>(u, i, s);
    const Vec live = simd::load(d + i);
    simd::store(r + i, live != 0.0 ? simd::load(f + i) - au : Vec{});
  }
  for (; i < e; ++i) {
    r[i] = d[i] != 0.0 ? f[i] - c.apply1<true>(u, i, s) : 0.0;
  }
}

}  // namespace

HBVP_SIMD_CLONES void galerkinSmooth(GalerkinLevel& L, int sweeps, bool then_residual, int first,
                                     int last) {
  double* u = L.u.data();
  const double* f = L.f.data();
  const double* d = L.dinv.data();
  const Planes c(L);
  const std::ptrdiff_t s = L.stride;
  auto row = [&](int y) __attribute__((always_inline)) {
    const std::ptrdiff_t b = y * s + 1, e = b + L.w;
    Vec west = simd::splat(u[b - 1]);  // in every lane
    std::ptrdiff_t i = b;
    for (; i + kLanes <= e; i += kLanes) {
      const Vec sum = c.apply<false>(u, i, s);
      const Vec dv = simd::load(d + i);
      Vec A = (simd::load(f + i) - sum) * dv;
      Vec B = -(loadFloats(c.k[3] + i) * dv);
      compose<1>(A, B);
      compose<2>(A, B);
      compose<4>(A, B);
      const Vec x = A + B * west;
      simd::store(u + i, x);
      // The last lane to every lane in one permute: the carried recurrence is the row's
      // critical path, and a lane extract then a broadcast is one step longer (2% of the sweep).
      west = __builtin_shuffle(x, Mask{7, 7, 7, 7, 7, 7, 7, 7});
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
      if (y <= last) row(y);
    }
    if (then_residual && t - sweeps >= first) residualRow(L, c, t - sweeps);
  }
  // The loop took rows first .. last - 1.
  if (then_residual && last >= first) residualRow(L, c, last);
}

HBVP_SIMD_CLONES void galerkinResidual(GalerkinLevel& L) {
  const Planes c(L);
  for (int y = 1; y <= L.h; ++y) residualRow(L, c, y);
}

}  // namespace hbvp::detail
