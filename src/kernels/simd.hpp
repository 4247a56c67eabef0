#pragma once
// Vectors of doubles (GCC vector extensions) for the kernels that run once per node per sweep
// or cycle, written once for any lane count. Each kernel is compiled for three widths
// (HBVP_SIMD_KERNEL below): 8 lanes with AVX-512 (x86-64-v4), 4 with AVX2 (x86-64-v3) and 2
// with the baseline's SSE2, each for that instruction set, and runs on the widest the CPU
// has (simd_lanes.cpp), so one binary runs everywhere. Every width fills exactly
// one register: GCC 12 lowers a comparison, a ?: or a shuffle of a vector wider than the
// target's registers lane by lane, and the 8-lane kernels built for AVX2 ran 3.5 times
// slower than for AVX-512 (docs/solvers.md). hbvp_core is built with -ffp-contract=off, so
// every width rounds alike: each lane does the scalar code's operations in its order.
#include <cstddef>
#include <cstring>
#include <utility>
#include <vector>

// Helpers and lambdas inside these kernels must be always_inline: GCC lowers the vector
// operations of each function for that function's own target before the ordinary inliner
// runs, so a helper compiled for the baseline arrives in the AVX-512 kernel as scalar code.
//
// HBVP_SIMD_KERNEL(ret, name, (params), (args)) defines `ret name(params)`, which runs
// `name##Lanes<V>(args)` (an always_inline template over the vector type V) at the width
// simd::lanes() names: per call a switch on one integer, against kernels that each run over
// a level or a band of rows. A kernel may leave V unused: its plain loops are then compiled,
// and auto-vectorised, for each width's target. Elsewhere than x86-64 the kernels run on 2
// lanes (128 bits).
#if defined(__x86_64__)
#define HBVP_SIMD_WIDTHS(ret, name, params, args)                     \
  __attribute__((target("arch=x86-64-v4"))) ret name##Width8 params { \
    return name##Lanes<::hbvp::detail::simd::Vec<8>> args;            \
  }                                                                   \
  __attribute__((target("arch=x86-64-v3"))) ret name##Width4 params { \
    return name##Lanes<::hbvp::detail::simd::Vec<4>> args;            \
  }
#define HBVP_SIMD_CASES(name, args) \
  case 8:                           \
    return name##Width8 args;       \
  case 4:                           \
    return name##Width4 args;
#else
#define HBVP_SIMD_WIDTHS(ret, name, params, args)
#define HBVP_SIMD_CASES(name, args)
#endif
#define HBVP_SIMD_KERNEL(ret, name, params, args)          \
  namespace {                                              \
  HBVP_SIMD_WIDTHS(ret, name, params, args)                \
  ret name##Width2 params {                                \
    return name##Lanes<::hbvp::detail::simd::Vec<2>> args; \
  }                                                        \
  }                                                        \
  ret name params {                                        \
    switch (::hbvp::detail::simd::lanes()) {               \
      HBVP_SIMD_CASES(name, args)                          \
      default:                                             \
        return name##Width2 args;                          \
    }                                                      \
  }

namespace hbvp::detail::simd {

/// The lanes the kernels run on: the widest the CPU has (8 with AVX-512, 4 with AVX2, else
/// 2), unless setLanes chose another.
int lanes();
int widestLanes();
/// The widths this CPU runs, widest first.
std::vector<int> runnableLanes();
/// Runs the kernels on n lanes from now on (2, 4 or 8, at most widestLanes(); otherwise
/// std::invalid_argument): for tests and benchmarks that compare the widths in one process.
/// Every width gives the same results bit for bit. Not for use while a solve runs.
void setLanes(int n);

/// The vector types of one width: N doubles, N 64-bit lane masks (0 or -1), N floats, and
/// the doubles and floats at their elements' alignment (for stores to arrays).
template <int N>
struct Types;
template <>
struct Types<2> {
  using Vec = double __attribute__((vector_size(16)));
  using Mask = long long __attribute__((vector_size(16)));
  using Floats = float __attribute__((vector_size(8)));
  using UnalignedVec = double __attribute__((vector_size(16), aligned(8)));
  using UnalignedFloats = float __attribute__((vector_size(8), aligned(4)));
};
template <>
struct Types<4> {
  using Vec = double __attribute__((vector_size(32)));
  using Mask = long long __attribute__((vector_size(32)));
  using Floats = float __attribute__((vector_size(16)));
  using UnalignedVec = double __attribute__((vector_size(32), aligned(8)));
  using UnalignedFloats = float __attribute__((vector_size(16), aligned(4)));
};
template <>
struct Types<8> {
  using Vec = double __attribute__((vector_size(64)));
  using Mask = long long __attribute__((vector_size(64)));
  using Floats = float __attribute__((vector_size(32)));
  using UnalignedVec = double __attribute__((vector_size(64), aligned(8)));
  using UnalignedFloats = float __attribute__((vector_size(32), aligned(4)));
};

template <int N>
using Vec = typename Types<N>::Vec;
/// Lanes of any vector type T.
template <class T>
constexpr int kLanesIn = static_cast<int>(sizeof(T) / sizeof(T{}[0]));
template <class V>
using MaskOf = typename Types<kLanesIn<V>>::Mask;
template <class V>
using FloatsOf = typename Types<kLanesIn<V>>::Floats;
/// The widest vector of any build: the slack that whole-vector reads past an end need.
constexpr int kMaxLanes = 8;

template <class V>
[[gnu::always_inline]] inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
/// Stored as a vector of doubles (8-byte aligned), not by memcpy: a memcpy store may alias
/// anything, so GCC reloaded every pointer a kernel keeps in memory after each one (the
/// Galerkin setup's plane pointers: apRow ran 27% fewer instructions, the willow_garage solve
/// 3%; solvers.md, "Vector kernels"). A vector type aliases its element type only.
template <class V>
[[gnu::always_inline]] inline void store(double* p, V v) {
  *reinterpret_cast<typename Types<kLanesIn<V>>::UnalignedVec*>(p) = v;
}
/// Floats widened to doubles, lane by lane.
template <class V>
[[gnu::always_inline]] inline V widen(FloatsOf<V> f) {
#if defined(__x86_64__)
  if constexpr (kLanesIn<V> >= 4) {
    // One vcvtps2pd (AVX: the 4- and 8-lane kernels' targets). GCC 12 lowers the conversion
    // as two half-width ones, an extract and an insert, and the Galerkin smoother widens 8
    // coefficients per node: default solves ran 4-9% faster at 8 lanes and 10-16% at 4
    // (docs/solvers.md, "Vector kernels"). The same bits: widening is exact. Widening 4 or 8
    // lanes in a function built for the baseline fails to compile (impossible constraint).
    V v;
    asm("vcvtps2pd %1, %0" : "=v"(v) : "vm"(f));
    return v;
  }
#endif
  return __builtin_convertvector(f, V);
}
/// The floats at p, widened (the Galerkin levels store their coefficients as float).
template <class V>
[[gnu::always_inline]] inline V loadFloats(const float* p) {
  FloatsOf<V> f;
  std::memcpy(&f, p, sizeof f);
  return widen<V>(f);
}
template <class V>
[[gnu::always_inline]] inline V splat(double x) {
  return V{} + x;
}

namespace impl {
template <class T, std::size_t... K>
[[gnu::always_inline]] inline T byteMasks(std::index_sequence<K...>) {
  return T{static_cast<long long>(0xffULL << (8 * K))...};
}
template <class T, std::size_t... K>
[[gnu::always_inline]] inline T byteShifts(std::index_sequence<K...>) {
  return T{static_cast<long long>(8 * K)...};
}
template <class T, std::size_t... K>
[[gnu::always_inline]] inline T iota(std::index_sequence<K...>) {
  return T{static_cast<decltype(T{}[0])>(K)...};
}
template <class T, std::size_t... K>
[[gnu::always_inline]] inline T evenLanes(std::index_sequence<K...>) {
  return T{(K % 2 == 0 ? 1.0 : 0.0)...};
}
template <class Pick, class T, std::size_t... K>
[[gnu::always_inline]] inline T shuffle(T a, T b, std::index_sequence<K...>) {
  return __builtin_shufflevector(a, b, Pick::template lane<kLanesIn<T>>(K)...);
}
template <class T>
using Indices = std::make_index_sequence<static_cast<std::size_t>(kLanesIn<T>)>;
}  // namespace impl

/// The lanes of a and then b (2N lanes, as one vector of twice the width) that Pick::lane<N>(k)
/// names for each lane k: constant indices, so each width gets its own permute instructions.
template <class Pick, class T>
[[gnu::always_inline]] inline T shuffle(T a, T b) {
  return impl::shuffle<Pick>(a, b, impl::Indices<T>{});
}
/// Lane k: v[k - S], the first S lanes from the last S of `fill` (a row's left neighbours).
template <int S>
struct ShiftIn {
  template <int N>
  static constexpr int lane(std::size_t k) {
    return N - S + static_cast<int>(k);
  }
};
/// Lane k: v[k + 1], the last lane from next[0] (a row's right neighbours).
struct ShiftOut {
  template <int N>
  static constexpr int lane(std::size_t k) {
    return static_cast<int>(k) + 1;
  }
};
/// Lanes a[0], a[2], ... then b[0], b[2], ...: the even entries of 2N consecutive values.
struct Evens {
  template <int N>
  static constexpr int lane(std::size_t k) {
    return 2 * static_cast<int>(k);
  }
};
struct Odds {
  template <int N>
  static constexpr int lane(std::size_t k) {
    return 2 * static_cast<int>(k) + 1;
  }
};
/// a[0], b[0], a[1], b[1], ...: the first (kHigh: second) half of a and b interleaved.
template <bool kHigh>
struct Interleave {
  template <int N>
  static constexpr int lane(std::size_t k) {
    return (kHigh ? N / 2 : 0) + static_cast<int>(k / 2) + (k % 2 == 1 ? N : 0);
  }
};
/// The last lane of the first vector in every lane.
struct Last {
  template <int N>
  static constexpr int lane(std::size_t) {
    return N - 1;
  }
};

/// Calls f(std::integral_constant<int, k>) for k = 0..N-1: k is a compile-time constant in
/// the body, so offsets and array indices fold away (arrays of vectors stay in registers).
template <int N, class F>
[[gnu::always_inline]] inline void unroll(F&& f) {
  [&]<int... K>(std::integer_sequence<int, K...>) __attribute__((always_inline)) {
    (f(std::integral_constant<int, K>{}), ...);
  }
  (std::make_integer_sequence<int, N>{});
}

/// 0, 1, ..., N - 1.
template <class T>
[[gnu::always_inline]] inline T iota() {
  return impl::iota<T>(impl::Indices<T>{});
}
/// 1, 0, 1, 0, ...: the lanes of one colour in a red-black row.
template <class V>
[[gnu::always_inline]] inline V evenLanes() {
  return impl::evenLanes<V>(impl::Indices<V>{});
}
/// Lanes of the flags at p that are non-zero: the bytes as one word, each lane testing its
/// own byte (a broadcast and a test; a byte-to-lane conversion is scalarised).
template <class V>
[[gnu::always_inline]] inline MaskOf<V> loadFlags(const unsigned char* p) {
  using M = MaskOf<V>;
  long long word = 0;
  std::memcpy(&word, p, kLanesIn<V>);
  return ((M{} + word) & impl::byteMasks<M>(impl::Indices<M>{})) != 0;
}
/// The bytes at p, one per lane (0..255).
template <class V>
[[gnu::always_inline]] inline MaskOf<V> loadBytes(const unsigned char* p) {
  using M = MaskOf<V>;
  long long word = 0;
  std::memcpy(&word, p, kLanesIn<V>);
  return ((M{} + word) >> impl::byteShifts<M>(impl::Indices<M>{})) & 0xff;
}
/// Lanes of a where m is set, of b elsewhere, by bits. A ?: whose condition is not itself a
/// comparison is expanded lane by lane (GCC 12), so combined masks select through this.
template <class V>
[[gnu::always_inline]] inline V select(MaskOf<V> m, V a, V b) {
  using M = MaskOf<V>;
  return reinterpret_cast<V>((reinterpret_cast<M>(a) & m) | (reinterpret_cast<M>(b) & ~m));
}
template <class V>
[[gnu::always_inline]] inline V abs(V v) {
  return v < 0 ? -v : v;
}
/// Whether any lane of m is set.
template <class M>
[[gnu::always_inline]] inline bool anyLane(M m) {
  bool any = false;
  for (int k = 0; k < kLanesIn<M>; ++k) any |= m[k] != 0;
  return any;
}
template <class V>
[[gnu::always_inline]] inline double maxLane(V v) {
  double m = v[0];
  for (int k = 1; k < kLanesIn<V>; ++k) m = v[k] > m ? v[k] : m;
  return m;
}

/// ln x for finite x > 0, subnormals included (other lanes: unspecified), within 2 ulp of
/// the exact value. x = 2^e m with m in [sqrt(1/2), sqrt(2)), and with f = m - 1 (exact) and
/// s = f / (2 + f), ln m = 2 atanh s = f - (f^2/2 - s (f^2/2 + R)), R = sum_k 2 s^2k / (2k + 1)
/// for k = 1..10: the truncation is below 1e-18 relative, as s^2 <= 0.0295. e ln 2 is added
/// in two parts, ln2_hi having 33 bits so that e ln2_hi is exact.
template <class V>
[[gnu::always_inline]] inline V log(V x) {
  using M = MaskOf<V>;
  const M tiny = x < 0x1p-1022;  // subnormal: scale into the normal range first
  x = select(tiny, x * 0x1p54, x);
  const M bits = reinterpret_cast<M>(x);
  M e = (bits >> 52) - 1023 - (tiny & 54);
  V m = reinterpret_cast<V>((bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL);
  const M big = m > 1.4142135623730951;
  m = select(big, 0.5 * m, m);
  e -= big;  // big lanes are -1
  const V f = m - 1.0;
  const V s = f / (2.0 + f);
  const V z = s * s;
  V r = 2.0 / 21 * z + 2.0 / 19;  // Horner in z
  r = r * z + 2.0 / 17;
  r = r * z + 2.0 / 15;
  r = r * z + 2.0 / 13;
  r = r * z + 2.0 / 11;
  r = r * z + 2.0 / 9;
  r = r * z + 2.0 / 7;
  r = r * z + 2.0 / 5;
  r = (r * z + 2.0 / 3) * z;
  const V hfsq = 0.5 * f * f;
  // e as a double by its bits (exact for |e| < 2^51): AVX2 has no 64-bit integer conversion.
  const V k = reinterpret_cast<V>(e + 0x4338000000000000LL) - 0x1.8p52;
  constexpr double kLn2Hi = 0x1.62e42feep-1, kLn2Lo = 0x1.a39ef35793c76p-33;
  return k * kLn2Hi - ((hfsq - (s * (hfsq + r) + k * kLn2Lo)) - f);
}

/// e^x within 2 ulp of the exact value, subnormal results included; 0 for x = -inf, inf past
/// ln DBL_MAX, NaN for NaN. x = n ln 2 + r with n = rint(x / ln 2), |r| <= ln 2 / 2 (n has at
/// most 11 bits and ln2_hi 32, so n ln2_hi is exact); e^r by its Taylor series to r^13 (the rest
/// is below 4e-18 relative); 2^n as two normal factors, so that n from -1558 to 1024 needs no
/// special case.
template <class V>
[[gnu::always_inline]] inline V exp(V x) {
  using M = MaskOf<V>;
  x = x < -1080.0 ? splat<V>(-1080.0) : x;  // e^-1080 is 0, like e^-inf; NaN stays NaN
  x = x > 710.0 ? splat<V>(710.0) : x;      // e^710 overflows, like e^inf
  // Adding 1.5 2^52 rounds to an integer n, held in the low bits of t: n as an integer is the
  // difference of the bits (no double-to-integer conversion, which AVX2 lacks).
  const V shift = splat<V>(0x1.8p52);
  const V t = x * 1.4426950408889634 + shift;
  const V n = t - shift;
  const M k = reinterpret_cast<M>(t) - reinterpret_cast<M>(shift);
  constexpr double kLn2Hi = 0x1.62e42feep-1, kLn2Lo = 0x1.a39ef35793c76p-33;
  const V r = (x - n * kLn2Hi) - n * kLn2Lo;
  V p = r * (1.0 / 6227020800) + 1.0 / 479001600;  // 1/13!, 1/12!, Horner in r
  p = p * r + 1.0 / 39916800;
  p = p * r + 1.0 / 3628800;
  p = p * r + 1.0 / 362880;
  p = p * r + 1.0 / 40320;
  p = p * r + 1.0 / 5040;
  p = p * r + 1.0 / 720;
  p = p * r + 1.0 / 120;
  p = p * r + 1.0 / 24;
  p = p * r + 1.0 / 6;
  p = p * r + 0.5;
  p = (p * r + 1.0) * r + 1.0;
  const M k1 = k >> 1, k2 = k - k1;  // each in [-779, 512]
  const V s1 = reinterpret_cast<V>((k1 + 1023) << 52);
  const V s2 = reinterpret_cast<V>((k2 + 1023) << 52);
  return p * s1 * s2;
}

}  // namespace hbvp::detail::simd
