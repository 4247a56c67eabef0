// Path-quality metrics: length, clearance sampled bilinearly from the distance transform,
// total turning and maximum discrete curvature (definitions in docs/paths.md).
#include <algorithm>
#include <cmath>

#include "hbvp/path.hpp"

namespace hbvp {
namespace {

/// Bilinear sample of the clearance grid at p; cells outside the map count as 0 (obstacle).
double sampleClearance(const Grid<double>& c, GridPoint p) {
  const double fx = std::floor(p.x), fy = std::floor(p.y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const double tx = p.x - fx, ty = p.y - fy;
  auto at = [&](int x, int y) { return c.contains(x, y) ? c(x, y) : 0.0; };
  return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) +
         ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

/// |heading change| between two segment directions, in [0, pi].
double turnAngle(double ax, double ay, double bx, double by) {
  return std::abs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
}

}  // namespace

PathMetrics measurePath(std::span<const GridPoint> points, const Grid<double>& clearance,
                        std::optional<double> resolution_m) {
  PathMetrics m;
  m.points = static_cast<std::int64_t>(points.size());
  if (points.empty()) return m;
  double min_c = sampleClearance(clearance, points[0]), sum_c = 0.0;
  for (const GridPoint& p : points) {
    const double c = sampleClearance(clearance, p);
    min_c = std::min(min_c, c);
    sum_c += c;
  }
  m.min_clearance_cells = min_c;
  m.mean_clearance_cells = sum_c / static_cast<double>(points.size());

  // Segments of zero length carry no heading; turning is measured between consecutive
  // non-degenerate segments, and curvature at their shared vertex is
  // |heading change| / (mean length of the two segments).
  bool have_prev = false;
  double px = 0.0, py = 0.0, plen = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double dx = points[i].x - points[i - 1].x, dy = points[i].y - points[i - 1].y;
    const double len = std::hypot(dx, dy);
    m.length_cells += len;
    if (!(len > 0.0)) continue;
    if (have_prev) {
      const double turn = turnAngle(px, py, dx, dy);
      m.turning_rad += turn;
      m.max_curvature = std::max(m.max_curvature, turn / (0.5 * (plen + len)));
    }
    px = dx;
    py = dy;
    plen = len;
    have_prev = true;
  }
  if (resolution_m) m.length_m = m.length_cells * *resolution_m;
  return m;
}

}  // namespace hbvp
