#include "search/supercover.hpp"

#include <algorithm>
#include <cmath>

#include "search/grid_moves.hpp"

namespace hbvp::detail {

bool segmentFree(const Problem& problem, GridPoint a, GridPoint b, double margin) {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) {
    return false;
  }
  // Far outside the map: blocked (and keeps the int conversions below in range).
  const double w = problem.width(), h = problem.height();
  if (std::min(a.x, b.x) < -1.0 || std::min(a.y, b.y) < -1.0 || std::max(a.x, b.x) > w ||
      std::max(a.y, b.y) > h) {
    return false;
  }
  const double dy = b.y - a.y;
  // Rows whose grown band [r - 0.5 - m, r + 0.5 + m] meets the segment's y-range.
  const double ylo = std::min(a.y, b.y) - margin, yhi = std::max(a.y, b.y) + margin;
  const int r0 = static_cast<int>(std::ceil(ylo - 0.5));
  const int r1 = static_cast<int>(std::floor(yhi + 0.5));
  for (int r = r0; r <= r1; ++r) {
    // Parameter interval [t0, t1] of the segment inside the grown row band.
    double t0 = 0.0, t1 = 1.0;
    if (dy != 0.0) {
      const double ta = (r - 0.5 - margin - a.y) / dy;
      const double tb = (r + 0.5 + margin - a.y) / dy;
      t0 = std::max(0.0, std::min(ta, tb));
      t1 = std::min(1.0, std::max(ta, tb));
      if (t0 > t1) continue;
    }
    const double xa = a.x + t0 * (b.x - a.x), xb = a.x + t1 * (b.x - a.x);
    const double xlo = std::min(xa, xb) - margin, xhi = std::max(xa, xb) + margin;
    const int c0 = static_cast<int>(std::ceil(xlo - 0.5));
    const int c1 = static_cast<int>(std::floor(xhi + 0.5));
    for (int c = c0; c <= c1; ++c) {
      if (!traversable(problem, c, r)) return false;
    }
  }
  return true;
}

}  // namespace hbvp::detail
