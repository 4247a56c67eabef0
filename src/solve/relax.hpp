#pragma once
// Relaxation kernels on a QLevel: lexicographic Gauss-Seidel (eq. (2)), SOR (eq. (3)) and
// red-black Gauss-Seidel, plus the residual of (I - W) u = f. Branch-free inner loops: fixed
// nodes are skipped by multiplying the update with a 0/1 mask, never by testing the node type.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "solve/q_level.hpp"

namespace hbvp::detail {

enum class Order { Lexicographic, RedBlack };

namespace kernel {

// Weighted neighbour sum of eq. (2) at padded index i.
template <bool kUniform>
inline double neighbourSum(const double* u, const QLevel& L, std::ptrdiff_t i) {
  const std::ptrdiff_t s = L.stride;
  if constexpr (kUniform) {
    return L.s.left * u[i - 1] + L.s.right * u[i + 1] + L.s.up * u[i - s] + L.s.down * u[i + s];
  } else {
    return L.wl[i] * u[i - 1] + L.wr[i] * u[i + 1] + L.wu[i] * u[i - s] + L.wd[i] * u[i + s];
  }
}

// One relaxation of every node selected by `m` (the free mask or a colour mask), in
// lexicographic order: u_c += omega * m_c * (sum_nb w u_nb + f_c - u_c). omega = 1 is eq. (2),
// omega > 1 is eq. (3). Returns max |change| when kNorm.
template <bool kUniform, bool kRhs, bool kNorm>
inline double sweepLex(QLevel& L, const double* m, double omega) {
  double* u = L.u.data();
  const double* f = L.f.data();
  double worst = 0.0;
  for (int py = 1; py <= L.h; ++py) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
    const std::ptrdiff_t e = b + L.w;
    for (std::ptrdiff_t i = b; i < e; ++i) {
      double rhs = neighbourSum<kUniform>(u, L, i) - u[i];
      if constexpr (kRhs) rhs += f[i];
      const double d = omega * m[i] * rhs;
      u[i] += d;
      if constexpr (kNorm) worst = std::max(worst, std::abs(d));
    }
  }
  return worst;
}

// One colour of red-black GS. Nodes of one colour only read nodes of the other, so the whole
// row can be computed as one contiguous vector loop: nodes of the other colour get a zero
// mask, i.e. are rewritten with their own (unchanged) value, and ivdep is safe.
template <bool kUniform, bool kRhs, bool kNorm>
inline double sweepColour(QLevel& L, int colour) {
  double* u = L.u.data();
  const double* f = L.f.data();
  const double* m = L.colour[colour].data();
  double worst = 0.0;
  for (int py = 1; py <= L.h; ++py) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
    const std::ptrdiff_t e = b + L.w;
#pragma GCC ivdep
    for (std::ptrdiff_t i = b; i < e; ++i) {
      double rhs = neighbourSum<kUniform>(u, L, i) - u[i];
      if constexpr (kRhs) rhs += f[i];
      const double d = m[i] * rhs;
      u[i] += d;
      if constexpr (kNorm) worst = std::max(worst, std::abs(d));
    }
  }
  return worst;
}

template <bool kUniform, bool kRhs, bool kNorm>
inline double relaxImpl(QLevel& L, Order order, double omega) {
  if (order == Order::Lexicographic) {
    return sweepLex<kUniform, kRhs, kNorm>(L, L.mask.data(), omega);
  }
  const double a = sweepColour<kUniform, kRhs, kNorm>(L, 0);
  const double b = sweepColour<kUniform, kRhs, kNorm>(L, 1);
  return std::max(a, b);
}

}  // namespace kernel

/// One sweep over the level. kRhs: include f (coarse levels). kNorm: return max |change|.
template <bool kRhs, bool kNorm>
inline double relax(QLevel& L, Order order, double omega = 1.0) {
  return L.uniform ? kernel::relaxImpl<true, kRhs, kNorm>(L, order, omega)
                   : kernel::relaxImpl<false, kRhs, kNorm>(L, order, omega);
}

/// r = f - (I - W) u on free nodes, 0 on fixed nodes (ghost border stays 0).
template <bool kUniform>
inline void residualImpl(QLevel& L) {
  const double* u = L.u.data();
  const double* f = L.f.data();
  const double* m = L.mask.data();
  double* r = L.r.data();
  for (int py = 1; py <= L.h; ++py) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
    const std::ptrdiff_t e = b + L.w;
    for (std::ptrdiff_t i = b; i < e; ++i) {
      r[i] = m[i] * (kernel::neighbourSum<kUniform>(u, L, i) + f[i] - u[i]);
    }
  }
}
inline void residual(QLevel& L) {
  L.uniform ? residualImpl<true>(L) : residualImpl<false>(L);
}

/// Relative residual of the solution level (f = 0): max over free reachable nodes with q > 0
/// of |sum w q_nb - q_c| / q_c. `underflowed` counts free reachable nodes where q == 0, whose
/// relative residual is undefined (q underflowed, or the iteration has not reached them yet).
struct RelativeResidual {
  double max = 0.0;
  long long underflowed = 0;
};
inline RelativeResidual relativeResidual(const QLevel& L) {
  RelativeResidual out;
  const double* u = L.u.data();
  for (int py = 1; py <= L.h; ++py) {
    for (int px = 1; px <= L.w; ++px) {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(L.at(px, py));
      if (!L.reach[i]) continue;
      if (!(u[i] > 0.0)) {
        ++out.underflowed;
        continue;
      }
      const double sum =
          L.uniform ? kernel::neighbourSum<true>(u, L, i) : kernel::neighbourSum<false>(u, L, i);
      const double rel = std::abs(sum - u[i]) / u[i];
      if (!(rel <= out.max)) out.max = rel;  // keeps NaN
    }
  }
  return out;
}

/// max |u - prev| over the interior (the update norm of a whole V-cycle).
inline double maxChange(const QLevel& L) {
  double worst = 0.0;
  const std::size_t n = L.padded();
  for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(L.u[i] - L.prev[i]));
  return worst;
}

}  // namespace hbvp::detail
