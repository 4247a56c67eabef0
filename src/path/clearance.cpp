// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", 2012): a 1-D lower envelope of parabolas per column, then per row.
// The map is padded by one ring of obstacle cells, so outside the map counts as obstacle.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hbvp/path.hpp"

namespace hbvp {
namespace {

constexpr double kFar = std::numeric_limits<double>::infinity();

/// d[q] = min_p (q - p)^2 + f[p] over samples with finite f (stride-addressed in and out).
/// v, z: scratch of n and n + 1 entries. Infinite samples never enter the envelope, so no
/// inf - inf arises. Rows/columns of the padded grid always hold a finite sample.
void envelope1d(const double* f, double* d, int n, std::ptrdiff_t stride, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = f[q * stride];
    if (fq == kFar) continue;
    const double aq = fq + static_cast<double>(q) * q;
    while (k >= 0) {
      const int p = v[k];
      const double s = (aq - (f[p * stride] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) {
        ++k;
        v[k] = q;
        z[k] = s;
        break;
      }
      --k;
    }
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kFar;
    }
    z[k + 1] = kFar;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q * stride] = kFar;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q * stride] = dq * dq + f[v[j] * stride];
  }
}

}  // namespace

Grid<double> clearanceMap(const Problem& problem) {
  const int w = problem.width() + 2, h = problem.height() + 2;
  Grid<double> f(w, h, 0.0);  // padding ring: obstacle
  for (int y = 0; y < problem.height(); ++y) {
    for (int x = 0; x < problem.width(); ++x) {
      f(x + 1, y + 1) = problem.nodes(x, y) == Node::Obstacle ? 0.0 : kFar;
    }
  }
  Grid<double> g(w, h, 0.0);
  const int m = std::max(w, h);
  std::vector<int> v(static_cast<std::size_t>(m) + 1);
  std::vector<double> z(static_cast<std::size_t>(m) + 2);
  for (int x = 0; x < w; ++x) envelope1d(f.data() + x, g.data() + x, h, w, v.data(), z.data());
  for (int y = 0; y < h; ++y) {
    envelope1d(g.data() + static_cast<std::ptrdiff_t>(y) * w,
               f.data() + static_cast<std::ptrdiff_t>(y) * w, w, 1, v.data(), z.data());
  }
  Grid<double> out(problem.width(), problem.height());
  for (int y = 0; y < problem.height(); ++y) {
    for (int x = 0; x < problem.width(); ++x) out(x, y) = std::sqrt(f(x + 1, y + 1));
  }
  return out;
}

}  // namespace hbvp
