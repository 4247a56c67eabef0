#pragma once
// The pieces of the Galerkin setup (galerkin_setup.cpp) that work on fine operator rows:
// lane helpers written once for V = simd::Vec (eight coarse nodes) and V = double (one node,
// the row tails), so that both run the same operations in the same order, and the gathering
// of one fine row of A or A^T split by column parity (galerkin_rows.cpp).
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

#include "multigrid/galerkin.hpp"
#include "solve/simd.hpp"

namespace hbvp::detail::galerkin_rows {

using simd::kLanes;
using simd::Vec;

// Calls f(std::integral_constant<int, k>) for k = 0..N-1: k is a compile-time constant in
// the body, so stencil offsets and key indices fold away.
template <int N, class F>
[[gnu::always_inline]] inline void unroll(F&& f) {
  [&]<int... K>(std::integer_sequence<int, K...>) __attribute__((always_inline)) {
    (f(std::integral_constant<int, K>{}), ...);
  }
  (std::make_integer_sequence<int, N>{});
}

// Lanes: V is simd::Vec (eight nodes) or double (one node, the row tails).
template <class V>
[[gnu::always_inline]] inline V ld(const double* p) {
  if constexpr (std::is_same_v<V, Vec>) {
    return simd::load(p);
  } else {
    return *p;
  }
}
template <class V>
[[gnu::always_inline]] inline V ldf(const float* p) {
  if constexpr (std::is_same_v<V, Vec>) {
    return simd::loadFloats(p);
  } else {
    return static_cast<double>(*p);
  }
}
[[gnu::always_inline]] inline void st(double* p, Vec v) {
  simd::store(p, v);
}
[[gnu::always_inline]] inline void st(double* p, double v) {
  *p = v;
}
using Floats = float __attribute__((vector_size(kLanes * sizeof(float))));
[[gnu::always_inline]] inline void stf(float* p, Vec v) {
  const Floats f = __builtin_convertvector(v, Floats);
  std::memcpy(p, &f, sizeof f);
}
[[gnu::always_inline]] inline void stf(float* p, double v) {
  *p = static_cast<float>(v);
}
/// v rounded to float and back.
[[gnu::always_inline]] inline Vec roundToFloat(Vec v) {
  return __builtin_convertvector(__builtin_convertvector(v, Floats), Vec);
}
[[gnu::always_inline]] inline double roundToFloat(double v) {
  return static_cast<double>(static_cast<float>(v));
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
[[gnu::always_inline]] inline Vec magnitude(Vec v) {
  return reinterpret_cast<Vec>(reinterpret_cast<simd::Mask>(v) & 0x7fffffffffffffffLL);
}
[[gnu::always_inline]] inline double magnitude(double v) {
  return std::abs(v);
}
/// f(lanes, i) over [lo, hi]: eight at a time, then one at a time.
template <class F>
[[gnu::always_inline]] inline void lanes(std::ptrdiff_t lo, std::ptrdiff_t hi, F&& f) {
  std::ptrdiff_t i = lo;
  for (; i + kLanes - 1 <= hi; i += kLanes) f(Vec{}, i);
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

// Lanes p[0], p[2], ..., p[14] (V = Vec: reads p[0..15]) or p[0] (V = double): one column
// parity of a fine row. Shuffled in halves of four: on AVX2 slightly faster than one 16-to-8
// shuffle of two 8-double vectors, the same on AVX-512.
using Vec4 = double __attribute__((vector_size(4 * sizeof(double))));
[[gnu::always_inline]] inline Vec4 even4(const double* p) {
  Vec4 a, b;
  std::memcpy(&a, p, sizeof a);
  std::memcpy(&b, p + 4, sizeof b);
  return __builtin_shufflevector(a, b, 0, 2, 4, 6);
}
[[gnu::always_inline]] inline Vec4 even4(const float* p) {
  Floats f;
  std::memcpy(&f, p, sizeof f);
  return __builtin_convertvector(__builtin_shufflevector(f, f, 0, 2, 4, 6), Vec4);
}
template <class V, class T>
[[gnu::always_inline]] inline V ld2(const T* p) {
  if constexpr (std::is_same_v<V, Vec>) {
    static_assert(kLanes == 8);
    return __builtin_shufflevector(even4(p), even4(p + 8), 0, 1, 2, 3, 4, 5, 6, 7);
  } else {
    return static_cast<double>(*p);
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
