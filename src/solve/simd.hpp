#pragma once
// Eight-lane double vectors (GCC vector extensions) for the kernels that run once per node per
// sweep or cycle. The files that use them compile each kernel for AVX-512 (x86-64-v4), AVX2
// (x86-64-v3) and the baseline (HBVP_SIMD_CLONES), picked once at load time, so one binary runs
// everywhere and uses the widest vectors the CPU has. On the baseline an 8-lane operation
// becomes four SSE2 ones. hbvp_core is built with -ffp-contract=off, so all clones round alike.
#include <cstring>

#include "solve/q_level.hpp"

// Helpers and lambdas inside these kernels must be always_inline: GCC lowers the vector
// operations of each function for that function's own target before the ordinary inliner
// runs, so a helper compiled for the baseline arrives in the AVX-512 clone as scalar code.
//
// Defined empty, one clone for the compiler's own -march (to inspect one instruction set's code,
// e.g. with -Wvector-operation-performance).
// Elsewhere than x86-64 the kernels are compiled once, for the compiler's target.
#ifndef HBVP_SIMD_CLONES
#if defined(__x86_64__)
#define HBVP_SIMD_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define HBVP_SIMD_CLONES
#endif
#endif

namespace hbvp::detail::simd {

constexpr int kLanes = 8;
using Vec = double __attribute__((vector_size(kLanes * sizeof(double))));
using Mask = long long __attribute__((vector_size(kLanes * sizeof(long long))));  // 0 or -1

[[gnu::always_inline]] inline Vec load(const double* p) {
  Vec v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Vec v) {
  std::memcpy(p, &v, sizeof v);
}
/// Eight floats at p, widened (the Galerkin levels store their coefficients as float).
[[gnu::always_inline]] inline Vec loadFloats(const float* p) {
  using Floats = float __attribute__((vector_size(kLanes * sizeof(float))));
  Floats f;
  std::memcpy(&f, p, sizeof f);
  return __builtin_convertvector(f, Vec);
}
[[gnu::always_inline]] inline Vec splat(double x) {
  return Vec{} + x;
}
/// Lanes of the eight flags at p that are non-zero: the eight bytes as one word, each lane
/// testing its own byte (a broadcast and a test; a byte-to-lane conversion is scalarised).
[[gnu::always_inline]] inline Mask loadFlags(const unsigned char* p) {
  long long word;
  std::memcpy(&word, p, sizeof word);
  const Mask bytes{0xff,           0xff00,           0xff0000,           0xff000000,
                   0xff00000000LL, 0xff0000000000LL, 0xff000000000000LL, -0x100000000000000LL};
  return ((Mask{} + word) & bytes) != 0;
}
/// Lanes of a where m is set, of b elsewhere, by bits. A ?: whose condition is not itself a
/// comparison is expanded lane by lane (GCC 12), so combined masks select through this.
[[gnu::always_inline]] inline Vec select(Mask m, Vec a, Vec b) {
  return reinterpret_cast<Vec>((reinterpret_cast<Mask>(a) & m) | (reinterpret_cast<Mask>(b) & ~m));
}
[[gnu::always_inline]] inline Vec abs(Vec v) {
  return v < 0 ? -v : v;
}
/// The eight bytes at p, one per lane (0..255).
[[gnu::always_inline]] inline Mask loadBytes(const unsigned char* p) {
  long long word;
  std::memcpy(&word, p, sizeof word);
  return ((Mask{} + word) >> Mask{0, 8, 16, 24, 32, 40, 48, 56}) & 0xff;
}

/// ln x for finite x > 0, subnormals included (other lanes: unspecified), within 2 ulp of
/// the exact value. x = 2^e m with m in [sqrt(1/2), sqrt(2)), and with f = m - 1 (exact) and
/// s = f / (2 + f), ln m = 2 atanh s = f - (f^2/2 - s (f^2/2 + R)), R = sum_k 2 s^2k / (2k + 1)
/// for k = 1..10: the truncation is below 1e-18 relative, as s^2 <= 0.0295. e ln 2 is added
/// in two parts, ln2_hi having 33 bits so that e ln2_hi is exact.
[[gnu::always_inline]] inline Vec log(Vec x) {
  const Mask tiny = x < 0x1p-1022;  // subnormal: scale into the normal range first
  x = select(tiny, x * 0x1p54, x);
  const Mask bits = reinterpret_cast<Mask>(x);
  Mask e = (bits >> 52) - 1023 - (tiny & 54);
  Vec m = reinterpret_cast<Vec>((bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL);
  const Mask big = m > 1.4142135623730951;
  m = select(big, 0.5 * m, m);
  e -= big;  // big lanes are -1
  const Vec f = m - 1.0;
  const Vec s = f / (2.0 + f);
  const Vec z = s * s;
  Vec r = 2.0 / 21 * z + 2.0 / 19;  // Horner in z
  r = r * z + 2.0 / 17;
  r = r * z + 2.0 / 15;
  r = r * z + 2.0 / 13;
  r = r * z + 2.0 / 11;
  r = r * z + 2.0 / 9;
  r = r * z + 2.0 / 7;
  r = r * z + 2.0 / 5;
  r = (r * z + 2.0 / 3) * z;
  const Vec hfsq = 0.5 * f * f;
  const Vec k = __builtin_convertvector(e, Vec);
  constexpr double kLn2Hi = 0x1.62e42feep-1, kLn2Lo = 0x1.a39ef35793c76p-33;
  return k * kLn2Hi - ((hfsq - (s * (hfsq + r) + k * kLn2Lo)) - f);
}

/// e^x within 2 ulp of the exact value, subnormal results included; 0 for x = -inf, inf past
/// ln DBL_MAX, NaN for NaN. x = n ln 2 + r with n = rint(x / ln 2), |r| <= ln 2 / 2 (n has at
/// most 11 bits and ln2_hi 32, so n ln2_hi is exact); e^r by its Taylor series to r^13 (the rest
/// is below 4e-18 relative); 2^n as two normal factors, so that n from -1558 to 1024 needs no
/// special case.
[[gnu::always_inline]] inline Vec exp(Vec x) {
  x = x < -1080.0 ? splat(-1080.0) : x;  // e^-1080 is 0, like e^-inf; NaN stays NaN
  x = x > 710.0 ? splat(710.0) : x;      // e^710 overflows, like e^inf
  // Adding 1.5 2^52 rounds to an integer n, held in the low bits of t: n as an integer is the
  // difference of the bits (no double-to-integer conversion, which AVX2 lacks).
  const Vec shift = splat(0x1.8p52);
  const Vec t = x * 1.4426950408889634 + shift;
  const Vec n = t - shift;
  const Mask k = reinterpret_cast<Mask>(t) - reinterpret_cast<Mask>(shift);
  constexpr double kLn2Hi = 0x1.62e42feep-1, kLn2Lo = 0x1.a39ef35793c76p-33;
  const Vec r = (x - n * kLn2Hi) - n * kLn2Lo;
  Vec p = r * (1.0 / 6227020800) + 1.0 / 479001600;  // 1/13!, 1/12!, Horner in r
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
  const Mask k1 = k >> 1, k2 = k - k1;  // each in [-779, 512]
  const Vec s1 = reinterpret_cast<Vec>((k1 + 1023) << 52);
  const Vec s2 = reinterpret_cast<Vec>((k2 + 1023) << 52);
  return p * s1 * s2;
}

[[gnu::always_inline]] inline double maxLane(Vec v) {
  double m = v[0];
  for (int k = 1; k < kLanes; ++k) m = v[k] > m ? v[k] : m;
  return m;
}

/// The stencil weights of a level as vectors: uniform ones splatted once, per-node ones loaded.
template <bool kUniform>
struct Weights {
  Vec l, r, up, dn;
  const double* wl;
  const double* wr;
  const double* wu;
  const double* wd;
  explicit Weights(const QLevel& L)
      : l(splat(L.s.left)),
        r(splat(L.s.right)),
        up(splat(L.s.up)),
        dn(splat(L.s.down)),
        wl(L.wl.data()),
        wr(L.wr.data()),
        wu(L.wu.data()),
        wd(L.wd.data()) {}
  /// Weighted neighbour sum of eq. (2) at padded index i, in kernel::neighbourSum's order.
  [[gnu::always_inline]] Vec sum(std::ptrdiff_t i, Vec L, Vec R, Vec U, Vec D) const {
    if constexpr (kUniform) {
      return l * L + r * R + up * U + dn * D;
    } else {
      return load(wl + i) * L + load(wr + i) * R + load(wu + i) * U + load(wd + i) * D;
    }
  }
  /// The same with the four neighbours loaded from u (passes that do not write u).
  [[gnu::always_inline]] Vec sumAt(const double* u, std::ptrdiff_t i, std::ptrdiff_t s) const {
    return sum(i, load(u + i - 1), load(u + i + 1), load(u + i - s), load(u + i + s));
  }
};

}  // namespace hbvp::detail::simd
