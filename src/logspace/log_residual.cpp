#include "logspace/log_residual.hpp"

#include <cmath>
#include <limits>

#include "kernels/simd.hpp"
#include "util/worst.hpp"

namespace hbvp::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One cell, bounds checked: the map's border, row tails and maps with a per-cell direction.
// 0 for a cell that has no residual (not free, or ln q not finite).
double cellResidual(const Problem& pb, const Grid<double>& l, int x, int y) {
  const int w = pb.width(), h = pb.height();
  auto at = [&](int i, int j) { return (i < 0 || j < 0 || i >= w || j >= h) ? -kInf : l(i, j); };
  const double lc = l(x, y);
  if (pb.nodes(x, y) != Node::Free || !std::isfinite(lc)) return 0.0;
  const Stencil s = pb.stencil(x, y);
  // sum_nb w_nb e^(l_nb - l_c), accumulated without overflow: l_nb - l_c is bounded by the
  // local ratio of neighbours, never by the global range of q.
  const double sum = s.left * std::exp(at(x - 1, y) - lc) + s.right * std::exp(at(x + 1, y) - lc) +
                     s.up * std::exp(at(x, y - 1) - lc) + s.down * std::exp(at(x, y + 1) - lc);
  return std::abs(sum - 1.0);
}

// A vector of cells at a time with simd::exp, on the rows and columns that have all four neighbours
// inside the map: four exponentials a cell made the scalar loop exp-bound (14.5 ms on
// large_maze's 806 372 cells, and the layer solver's own pass over its breadth-first order
// 22 ms, its neighbour lookups scattered).
template <class V>
[[gnu::always_inline]] inline double logRelativeResidualLanes(const Problem& pb,
                                                              const Grid<double>& l) {
  constexpr int kLanes = simd::kLanesIn<V>;
  using simd::load;
  const int w = pb.width(), h = pb.height();
  const bool vectors = pb.uniform();
  const Stencil s = pb.stencil(0, 0);  // every cell's, when uniform
  const V wl = simd::splat<V>(s.left), wr = simd::splat<V>(s.right), wu = simd::splat<V>(s.up),
          wd = simd::splat<V>(s.down);
  double worst = 0.0;
  V worst_v{}, nan_v{};  // nan_v: 0, or NaN in a lane that met one
  for (int y = 0; y < h; ++y) {
    const unsigned char* node = reinterpret_cast<const unsigned char*>(&pb.nodes(0, y));
    int x = 0;
    if (vectors && y > 0 && y + 1 < h) {
      const double* c = &l(0, y);
      const double* up = &l(0, y - 1);
      const double* dn = &l(0, y + 1);
      for (x = 1; x + kLanes < w; x += kLanes) {
        const V lc = load<V>(c + x);
        const V sum = wl * simd::exp(load<V>(c + x - 1) - lc) +
                      wr * simd::exp(load<V>(c + x + 1) - lc) +
                      wu * simd::exp(load<V>(up + x) - lc) + wd * simd::exp(load<V>(dn + x) - lc);
        const V r = simd::abs(sum - 1.0);
        // r on free cells (Node::Free is 0) with a finite ln q (a NaN ln q fails the test), 0
        // elsewhere; a NaN r apart. GCC 12 expands lane by lane (even for AVX-512) comparisons
        // stored as masks or merged into one condition, as nested ?: with a common value are:
        // here one comparison per ?:, and the node test by integer arithmetic (byte 0: -1).
        const simd::MaskOf<V> free = ((simd::loadBytes<V>(node + x) + 255) >> 8) - 1;
        const V candidate = simd::select(free, simd::abs(lc) < kInf ? r : V{}, V{});
        worst_v = candidate > worst_v ? candidate : worst_v;
        nan_v = candidate != candidate ? candidate : nan_v;
      }
      raiseWorst(worst, cellResidual(pb, l, 0, y));
    }
    for (; x < w; ++x) raiseWorst(worst, cellResidual(pb, l, x, y));
  }
  for (int k = 0; k < kLanes; ++k) {
    raiseWorst(worst, worst_v[k]);
    raiseWorst(worst, nan_v[k]);
  }
  return worst;
}

}  // namespace

HBVP_SIMD_KERNEL(double, logRelativeResidual, (const Problem& pb, const Grid<double>& l), (pb, l))

}  // namespace hbvp::detail
