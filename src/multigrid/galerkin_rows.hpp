#pragma once
// The pieces of the Galerkin setup (galerkin_setup.cpp) that work on fine operator rows:
// lane helpers written once for V a vector (simd.hpp: 8, 4 or 2 coarse nodes) and V = double
// (one node, the row tails), so that both run the same operations in the same order, and the
// gathering
// of one fine row of A or A^T split by column parity (galerkin_rows.cpp).
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

#include "kernels/simd.hpp"
#include "multigrid/galerkin.hpp"

namespace hbvp::detail::galerkin_rows {

using simd::unroll;

// Lanes: V is a vector of doubles or double (one node, the row tails).
template <class V>
constexpr bool kVector = !std::is_same_v<V, double>;
template <class V>
[[gnu::always_inline]] inline V ld(const double* p) {
  if constexpr (kVector<V>) {
    return simd::load<V>(p);
  } else {
    return *p;
  }
}
template <class V>
[[gnu::always_inline]] inline V ldf(const float* p) {
  if constexpr (kVector<V>) {
    return simd::loadFloats<V>(p);
  } else {
    return static_cast<double>(*p);
  }
}
template <class V>
[[gnu::always_inline]] inline void st(double* p, V v) {
  if constexpr (kVector<V>) {
    simd::store(p, v);
  } else {
    *p = v;
  }
}
template <class V>
[[gnu::always_inline]] inline void stf(float* p, V v) {
  if constexpr (kVector<V>) {
    using F = typename simd::Types<simd::kLanesIn<V>>::UnalignedFloats;  // as simd::store
    *reinterpret_cast<F*>(p) = __builtin_convertvector(v, simd::FloatsOf<V>);
  } else {
    *p = static_cast<float>(v);
  }
}
/// v rounded to float and back.
template <class V>
[[gnu::always_inline]] inline V roundToFloat(V v) {
  if constexpr (kVector<V>) {
    return simd::widen<V>(__builtin_convertvector(v, simd::FloatsOf<V>));
  } else {
    return static_cast<double>(static_cast<float>(v));
  }
}
/// x where the comparison holds, +0 elsewhere. The comparison is written inside the ?: so
/// that GCC lowers it as a vector blend: a ?: on a stored mask, or a select on combined
/// masks, is expanded lane by lane for AVX2 and the baseline (GCC 12), which made those
/// builds of this setup as slow as the scalar code. Combined conditions nest.
template <class V>
[[gnu::always_inline]] inline V ifNonzero(V c, V x) {
  return c != 0.0 ? x : V{};
}
template <class V>
[[gnu::always_inline]] inline V ifPositive(V c, V x) {
  return c > 0.0 ? x : V{};
}
template <class V>
[[gnu::always_inline]] inline V ifGreater(V a, V b, V x) {
  return a > b ? x : V{};
}
/// x where both a and b are positive, +0 elsewhere: a ?: on a ?:'s value, which GCC 12 keeps
/// as two vector blends. Two comparisons in one condition (nested ?: merge into one) or a
/// comparison stored as a mask are expanded lane by lane, even in the AVX-512 kernels: the
/// helper's own body is lowered for the baseline before it is inlined.
template <class V>
[[gnu::always_inline]] inline V ifBothPositive(V a, V b, V x) {
  return ifPositive(ifPositive(b, a), x);
}
template <class V>
[[gnu::always_inline]] inline V magnitude(V v) {
  if constexpr (kVector<V>) {
    using M = simd::MaskOf<V>;
    return reinterpret_cast<V>(reinterpret_cast<M>(v) & 0x7fffffffffffffffLL);
  } else {
    return std::abs(v);
  }
}
/// f(lanes, i) over [lo, hi]: a vector V at a time, then one at a time.
template <class V, class F>
[[gnu::always_inline]] inline void lanes(std::ptrdiff_t lo, std::ptrdiff_t hi, F&& f) {
  constexpr int kLanes = simd::kLanesIn<V>;
  std::ptrdiff_t i = lo;
  for (; i + kLanes - 1 <= hi; i += kLanes) f(V{}, i);
  for (; i <= hi; ++i) f(0.0, i);
}

// One fine row of the operator at one column parity: plane k (0..8) holds op(node, k) and
// plane kLive 1 on live nodes, at index I for fine node (2I + parity, y); 0 where that node
// is fixed, dead or outside the map.
constexpr int kLive = 9;
constexpr int kRowPlanes = 10;
struct OpRow {
  double* k[kRowPlanes];
};
/// Slot k is a corner, which the problem's 5-point operator does not couple (its planes are
/// not gathered; the kernels take a constant 0, which rounds as the loaded 0 would).
constexpr bool isCorner(int k) {
  return k == 0 || k == 2 || k == 6 || k == 8;
}

// Lanes p[0], p[2], ..., p[2N - 2] (V a vector of N: reads p[0 .. 2N - 1]) or p[0] (V =
// double): one column parity of a fine row.
template <class V, class T>
[[gnu::always_inline]] inline V ld2(const T* p) {
  if constexpr (!kVector<V>) {
    return static_cast<double>(*p);
  } else if constexpr (std::is_same_v<T, float>) {
    using F = simd::FloatsOf<V>;
    F a, b;
    std::memcpy(&a, p, sizeof a);
    std::memcpy(&b, p + simd::kLanesIn<V>, sizeof b);
    return simd::widen<V>(simd::shuffle<simd::Evens>(a, b));
  } else {
    return simd::shuffle<simd::Evens>(simd::load<V>(p), simd::load<V>(p + simd::kLanesIn<V>));
  }
}

/// Fine row y of a level at column parity `parity`, for I in [lo, hi] (fine nodes
/// 2I + parity): A into `a` and, unless null, A^T (a^T(i, k) = a(i + off_k, 8 - k) where
/// that node is live) into `at`. On the problem's level the corner planes are not written.
void gatherOpRow(const QLevel& L, int y, int parity, int lo, int hi, const OpRow& a,
                 const OpRow* at);
void gatherOpRow(const GalerkinLevel& L, int y, int parity, int lo, int hi, const OpRow& a,
                 const OpRow* at);

}  // namespace hbvp::detail::galerkin_rows
