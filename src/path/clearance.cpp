// Exact Euclidean distance transform: per column the 1-D distance to the nearest obstacle
// (two linear sweeps, as in Meijster et al. 2000), then per row the lower envelope of
// parabolas of Felzenszwalb & Huttenlocher ("Distance Transforms of Sampled Functions", 2012).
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
  // Column pass. The input is binary (0 on obstacles, far elsewhere), so the 1-D transform
  // along y is the squared distance to the nearest obstacle in the column: two sweeps over
  // whole rows (contiguous, vectorisable) instead of a per-column envelope (Meijster phase 1).
  // The padding rows are obstacles, so every distance is finite.
  Grid<double> g(w, h, 0.0);
  for (int y = 1; y < h; ++y) {
    const double* fr = f.data() + static_cast<std::ptrdiff_t>(y) * w;
    const double* up = g.data() + static_cast<std::ptrdiff_t>(y - 1) * w;
    double* gr = g.data() + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) gr[x] = fr[x] == 0.0 ? 0.0 : up[x] + 1.0;
  }
  for (int y = h - 2; y >= 0; --y) {
    const double* down = g.data() + static_cast<std::ptrdiff_t>(y + 1) * w;
    double* gr = g.data() + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) gr[x] = std::min(gr[x], down[x] + 1.0);
  }
  for (double& d : g.values()) d *= d;
  // Row pass: exact lower envelope of parabolas (Felzenszwalb-Huttenlocher).
  const int m = std::max(w, h);
  std::vector<int> v(static_cast<std::size_t>(m) + 1);
  std::vector<double> z(static_cast<std::size_t>(m) + 2);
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
