#pragma once
// Test-only helpers for the path/search/validity tests: an independent segment checker, an
// independent distance reference and random maps.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hbvp/geometry.hpp"
#include "hbvp/grid.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"

namespace hbvp::testing {

inline bool passable(const Problem& pb, int x, int y) {
  return pb.nodes.contains(x, y) && pb.nodes(x, y) != Node::Obstacle;
}

/// Whether the closed segment a-b meets the closed square of cell (cx, cy): Liang-Barsky
/// clipping, so touching an edge or a corner counts.
inline bool segmentMeetsCell(GridPoint a, GridPoint b, int cx, int cy) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - (cx - 0.5), (cx + 0.5) - a.x, a.y - (cy - 0.5), (cy + 0.5) - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
  }
  return t0 <= t1;
}

/// True when the segment touches (even at one corner point) a blocked or outside cell: this is
/// how "enters an obstacle or cuts a blocked corner" is checked, independently of the library.
inline bool segmentTouchesBlocked(const Problem& pb, GridPoint a, GridPoint b) {
  // Candidate cells: those whose closed square overlaps the segment's bounding box.
  const int x0 = static_cast<int>(std::ceil(std::min(a.x, b.x) - 0.5));
  const int x1 = static_cast<int>(std::floor(std::max(a.x, b.x) + 0.5));
  const int y0 = static_cast<int>(std::ceil(std::min(a.y, b.y) - 0.5));
  const int y1 = static_cast<int>(std::floor(std::max(a.y, b.y) + 0.5));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (!passable(pb, x, y) && segmentMeetsCell(a, b, x, y)) return true;
    }
  }
  return false;
}

/// Index of the first bad segment of a polyline (or of a non-finite point), -1 when clean.
inline long firstBadSegment(const Problem& pb, const std::vector<GridPoint>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y)) return static_cast<long>(i);
    if (i > 0 && segmentTouchesBlocked(pb, pts[i - 1], pts[i])) return static_cast<long>(i);
  }
  return -1;
}

/// Distance from p to the nearest goal cell centre (brute force).
inline double distanceToGoal(const Problem& pb, GridPoint p) {
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (pb.nodes(x, y) == Node::Goal) best = std::min(best, std::hypot(p.x - x, p.y - y));
    }
  }
  return best;
}

/// Shortest path lengths to the nearest goal by repeated relaxation sweeps (Bellman-Ford):
/// deliberately unlike the library's heap-based Dijkstra. eight: octile, no corner cutting.
inline Grid<double> referenceDistances(const Problem& pb, bool eight) {
  const double inf = std::numeric_limits<double>::infinity();
  Grid<double> d(pb.width(), pb.height(), inf);
  for (int y = 0; y < pb.height(); ++y)
    for (int x = 0; x < pb.width(); ++x)
      if (pb.nodes(x, y) == Node::Goal) d(x, y) = 0.0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        if (!passable(pb, x, y)) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || !passable(pb, x + dx, y + dy)) continue;
            const bool diag = dx != 0 && dy != 0;
            if (diag && (!eight || !passable(pb, x + dx, y) || !passable(pb, x, y + dy))) continue;
            const double c = d(x + dx, y + dy) + (diag ? std::sqrt(2.0) : 1.0);
            if (c < d(x, y) - 1e-12) {
              d(x, y) = c;
              changed = true;
            }
          }
        }
      }
    }
  }
  return d;
}

inline OccupancyMap randomMap(int w, int h, double density, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution blocked(density);
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  for (auto& c : m.cells.values()) c = blocked(rng) ? Occupancy::Obstacle : Occupancy::Free;
  return m;
}

}  // namespace hbvp::testing
