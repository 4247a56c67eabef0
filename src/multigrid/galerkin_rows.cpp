// Gathering of fine operator rows for the Galerkin setup (galerkin_rows.hpp): N fine nodes of
// one column parity per vector, their 2N consecutive values split by shuffles.
#include "multigrid/galerkin_rows.hpp"

namespace hbvp::detail::galerkin_rows {
namespace {

// x where `flag` (exactly 0 or 1, as QLevel::mask) is 1, +0 elsewhere: by the bits of the
// flag (1.0 has bit 61 set, 0.0 none), integer operations that every x86-64 level vectorises.
template <class V>
[[gnu::always_inline]] inline V onlyWhere(V flag, V x) {
  if constexpr (kVector<V>) {
    using M = simd::MaskOf<V>;
    const M m = -((reinterpret_cast<M>(flag) >> 61) & 1);
    return reinterpret_cast<V>(reinterpret_cast<M>(x) & m);
  } else {
    return flag != 0.0 ? x : 0.0;
  }
}

// The rows of A (and with kT of A^T, a^T(i, k) = a(i + off_k, 8 - k) where that node is
// live) of lanes from fine node i (padded), row index I. The problem's level: centre 1, side
// k the negated weight of eq. (2) towards a free node, no corners.
template <bool kT, bool kUniform, class V>
[[gnu::always_inline]] inline void qNodes(const QLevel& L, std::ptrdiff_t i, std::ptrdiff_t I,
                                          const OpRow& a, const OpRow* at) {
  const std::ptrdiff_t s = L.stride;
  const double* m = L.mask.data();
  const V mc = ld2<V>(m + i);  // 1 on free nodes: also the centre and the live flag
  const V mu = ld2<V>(m + i - s), ml = ld2<V>(m + i - 1), mr = ld2<V>(m + i + 1),
          md = ld2<V>(m + i + s);
  auto w = [&](double uniform, const LevelArray<double>& v, std::ptrdiff_t j)
      __attribute__((always_inline)) {
    if constexpr (kUniform) {
      return V{} + uniform;
    } else {
      return ld2<V>(v.data() + j);
    }
  };
  const auto put = [I](const OpRow& r, int k, V v) __attribute__((always_inline)) {
    st(r.k[k] + I, v);
  };
  put(a, 1, onlyWhere(mc, -w(L.s.up, L.wu, i) * mu));
  put(a, 3, onlyWhere(mc, -w(L.s.left, L.wl, i) * ml));
  put(a, 5, onlyWhere(mc, -w(L.s.right, L.wr, i) * mr));
  put(a, 7, onlyWhere(mc, -w(L.s.down, L.wd, i) * md));
  auto fixed = [&](const OpRow& r) __attribute__((always_inline)) {
    put(r, 4, mc);
    put(r, kLive, mc);
  };
  fixed(a);
  if constexpr (kT) {
    fixed(*at);
    // a(j, 8 - k) = -(weight of j towards i) * m[i].
    put(*at, 1, onlyWhere(mc, onlyWhere(mu, -w(L.s.down, L.wd, i - s) * mc)));
    put(*at, 3, onlyWhere(mc, onlyWhere(ml, -w(L.s.right, L.wr, i - 1) * mc)));
    put(*at, 5, onlyWhere(mc, onlyWhere(mr, -w(L.s.left, L.wl, i + 1) * mc)));
    put(*at, 7, onlyWhere(mc, onlyWhere(md, -w(L.s.up, L.wu, i + s) * mc)));
  }
}

// The same on a Galerkin level: its 9 coefficients as they are, since the rows of dead nodes
// and the couplings into them hold +0 already (coarsen() writes them so), and so do ghosts.
template <bool kT, class V>
[[gnu::always_inline]] inline void gNodes(const GalerkinLevel& L, std::ptrdiff_t i,
                                          std::ptrdiff_t I, const OpRow& a, const OpRow* at) {
  const std::size_t n = L.padded();
  const V one = ifNonzero(ld2<V>(L.dinv.data() + i), V{} + 1.0);
  unroll<9>([&](auto slot) __attribute__((always_inline)) {
    constexpr int k = decltype(slot)::value;
    const float* plane = L.a.data() + static_cast<std::size_t>(k) * n;
    const V c = ld2<V>(plane + i);
    st(a.k[k] + I, c);
    if constexpr (kT) {
      if constexpr (k == 4) {
        st(at->k[4] + I, c);
      } else {
        const std::ptrdiff_t j = i + kDx(k) + kDy(k) * L.stride;
        st(at->k[k] + I, ld2<V>(L.a.data() + static_cast<std::size_t>(8 - k) * n + j));
      }
    }
  });
  st(a.k[kLive] + I, one);
  if constexpr (kT) st(at->k[kLive] + I, one);
}

// Fine row y at column parity `parity` for I in [lo, hi] (fine nodes 2I + parity), into a
// and, unless null, at. Lanes read 2N values from 2I + parity + offset, offset within one
// row and column: a vector runs where those stay inside the padded level, one node at a time
// elsewhere (only nodes inside the map read anything there).
template <class V, class Nodes>
[[gnu::always_inline]] inline void gatherRow(int w, int h, std::ptrdiff_t s, std::size_t padded,
                                             int y, int parity, int lo, int hi, const OpRow& a,
                                             const OpRow* at, Nodes&& nodes) {
  auto zero = [&](int I) {
    for (const OpRow* r : {&a, at}) {
      if (r == nullptr) continue;
      for (double* plane : r->k) plane[I] = 0.0;
    }
  };
  if (y < 1 || y > h) {
    for (int I = lo; I <= hi; ++I) zero(I);
    return;
  }
  constexpr int kLanes = simd::kLanesIn<V>;
  const auto last = static_cast<std::ptrdiff_t>(padded) - 1;
  for (int I = lo; I <= hi;) {
    const std::ptrdiff_t i = y * s + 2 * I + parity;
    if (I + kLanes - 1 <= hi && i - s - 1 >= 0 && i + s + 2 * kLanes <= last) {
      nodes(V{}, i, I);
      I += kLanes;
      continue;
    }
    const int x = 2 * I + parity;
    if (x >= 1 && x <= w) {
      nodes(0.0, i, I);
    } else {
      zero(I);
    }
    ++I;
  }
}

template <class V>
[[gnu::always_inline]] inline void gatherOpRowLanes(const QLevel& L, int y, int parity, int lo,
                                                    int hi, const OpRow& a, const OpRow* at) {
  auto run = [&]<bool kT, bool kUniform>() __attribute__((always_inline)) {
    gatherRow<V>(
        L.w, L.h, L.stride, L.padded(), y, parity, lo, hi, a,
        at, [&](auto v, std::ptrdiff_t i, std::ptrdiff_t I) __attribute__((always_inline)) {
          qNodes<kT, kUniform, decltype(v)>(L, i, I, a, at);
        });
  };
  if (at != nullptr) {
    L.uniform ? run.template operator()<true, true>() : run.template operator()<true, false>();
  } else {
    L.uniform ? run.template operator()<false, true>() : run.template operator()<false, false>();
  }
}

template <class V>
[[gnu::always_inline]] inline void gatherOpRowLanes(const GalerkinLevel& L, int y, int parity,
                                                    int lo, int hi, const OpRow& a,
                                                    const OpRow* at) {
  auto run = [&]<bool kT>() __attribute__((always_inline)) {
    gatherRow<V>(
        L.w, L.h, L.stride, L.padded(), y, parity, lo, hi, a,
        at, [&](auto v, std::ptrdiff_t i, std::ptrdiff_t I) __attribute__((always_inline)) {
          gNodes<kT, decltype(v)>(L, i, I, a, at);
        });
  };
  at != nullptr ? run.template operator()<true>() : run.template operator()<false>();
}

}  // namespace

HBVP_SIMD_KERNEL(void, gatherOpRow,
                 (const QLevel& L, int y, int parity, int lo, int hi, const OpRow& a,
                  const OpRow* at),
                 (L, y, parity, lo, hi, a, at))
HBVP_SIMD_KERNEL(void, gatherOpRow,
                 (const GalerkinLevel& L, int y, int parity, int lo, int hi, const OpRow& a,
                  const OpRow* at),
                 (L, y, parity, lo, hi, a, at))

}  // namespace hbvp::detail::galerkin_rows
