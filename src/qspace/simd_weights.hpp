#pragma once
// The stencil weights of a QLevel as vectors of the kernels' width (kernels/simd.hpp).
#include <cstddef>

#include "kernels/simd.hpp"
#include "qspace/q_level.hpp"

namespace hbvp::detail::simd {

/// The stencil weights of a level as vectors: uniform ones splatted once, per-node ones loaded.
template <class V, bool kUniform>
struct Weights {
  V l, r, up, dn;
  const double* wl;
  const double* wr;
  const double* wu;
  const double* wd;
  explicit Weights(const QLevel& L)
      : l(splat<V>(L.s.left)),
        r(splat<V>(L.s.right)),
        up(splat<V>(L.s.up)),
        dn(splat<V>(L.s.down)),
        wl(L.wl.data()),
        wr(L.wr.data()),
        wu(L.wu.data()),
        wd(L.wd.data()) {}
  /// Weighted neighbour sum of eq. (2) at padded index i, in kernel::neighbourSum's order.
  [[gnu::always_inline]] V sum(std::ptrdiff_t i, V L, V R, V U, V D) const {
    if constexpr (kUniform) {
      return l * L + r * R + up * U + dn * D;
    } else {
      return load<V>(wl + i) * L + load<V>(wr + i) * R + load<V>(wu + i) * U + load<V>(wd + i) * D;
    }
  }
  /// The same with the four neighbours loaded from u (passes that do not write u).
  [[gnu::always_inline]] V sumAt(const double* u, std::ptrdiff_t i, std::ptrdiff_t s) const {
    return sum(i, load<V>(u + i - 1), load<V>(u + i + 1), load<V>(u + i - s), load<V>(u + i + s));
  }
};

}  // namespace hbvp::detail::simd
