#pragma once
// Shared pieces of bench_paper: wall-clock timing, medians, the longest A* query of a map, the
// resolution pyramid of an environment (Fig. 3) and the record of one measurement.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/search.hpp"
#include "hbvp/solver.hpp"

namespace hbvp::bench {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// One method on one map: every repetition's wall time (solve() call including hierarchy
/// setup, as the paper counts it) and the report of the last repetition.
struct Measurement {
  std::string suite;  // "paper" (random environments) or "map" (shared maps)
  std::string map;    // environment or map name
  int size = 0;       // side of a paper environment; 0 for shared maps
  int width = 0, height = 0;
  std::int64_t free_cells = 0;
  std::string method;            // bench id, e.g. "hbvp_paper"
  std::vector<double> times_ms;  // every repetition
  double median_ms = std::numeric_limits<double>::quiet_NaN();
  bool over_budget = false;  // stopped by the time budget (or skipped after the size above)
  bool skipped = false;      // not run: a smaller size was already over budget
  std::string reason;        // StopReason, "found"/"not-found" for A*, "done" for Dijkstra
  int iterations = 0;
  double residual = 0.0;
  double max_rel_residual = 0.0;
  double solver_time_ms = 0.0;  // SolveReport::time_ms of the last repetition
  std::string error;            // exception text when the method threw
  std::string note;
};

/// The longest A* query of a map, as the paper times A*: from the reachable cell farthest
/// from the goals (by the Dijkstra field) to the nearest goal.
struct LongestQuery {
  Cell start;
  double optimal = 0.0;  // octile length, cells
  bool valid = false;
};

inline LongestQuery farthestStart(const Grid<double>& dist) {
  LongestQuery q;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    const double d = dist.values()[i];
    if (std::isfinite(d) && d > q.optimal) {
      q.optimal = d;
      q.start = dist.cellAt(i);
      q.valid = true;
    }
  }
  return q;
}

/// The reachable cell (finite distance) nearest to a target position; used to carry one start
/// across resolutions.
inline Cell nearestReachable(const Grid<double>& dist, GridPoint target) {
  Cell best{0, 0};
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (!std::isfinite(dist.values()[i]) || dist.values()[i] <= 0.0) continue;
    const Cell c = dist.cellAt(i);
    const double d = std::hypot(c.x - target.x, c.y - target.y);
    if (d < bd) {
      bd = d;
      best = c;
    }
  }
  return best;
}

/// Halves a (2^k + 1)-sided map: coarse cell i sits on fine cell 2i and is an obstacle when
/// most of the in-map fine cells of its 3x3 footprint are (a majority vote neither grows the
/// blocks nor closes gaps level after level); the goal moves to its coarse cell, which is kept
/// free. This stands in for the per-level fields of the solver's hierarchy.
inline OccupancyMap halve(const OccupancyMap& fine) {
  const int w = (fine.width() + 1) / 2, h = (fine.height() + 1) / 2;
  OccupancyMap coarse;
  coarse.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int inside = 0, blocked = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell f{2 * x + dx, 2 * y + dy};
          if (!fine.cells.contains(f)) continue;
          ++inside;
          blocked += fine.cells[f] == Occupancy::Obstacle;
        }
      }
      if (2 * blocked > inside) coarse.cells(x, y) = Occupancy::Obstacle;
    }
  }
  for (const Cell g : fine.goals) {
    const Cell c{std::min(w - 1, (g.x + 1) / 2), std::min(h - 1, (g.y + 1) / 2)};
    coarse.cells[c] = Occupancy::Free;
    if (std::find(coarse.goals.begin(), coarse.goals.end(), c) == coarse.goals.end()) {
      coarse.goals.push_back(c);
    }
  }
  return coarse;
}

/// The paper's HBVP settings (Sec. IV): Algorithms 1-2 line by line, alpha1 = 3, alpha2 = 4,
/// eta until ||update||_inf <= 1e-3, hierarchy down to about 9 x 9.
inline SolverOptions paperHbvpOptions(double budget_s) {
  SolverOptions o;
  o.threads = 1;  // one core (the default is every hardware thread)
  o.method = Method::HbvpPaper;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = 1e-3;
  o.time_limit_s = budget_s;
  o.paper.pre_smooth = 3;
  o.paper.post_smooth = 4;
  o.paper.coarsest_cells = 9;
  o.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Injection;
  return o;
}

/// BVP-GS / BVP-SOR of the paper: same criterion and tolerance as paper HBVP, under a budget.
inline SolverOptions stationaryOptions(Method m, double budget_s) {
  SolverOptions o;
  o.threads = 1;
  o.method = m;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = 1e-3;
  o.time_limit_s = budget_s;
  return o;
}

}  // namespace hbvp::bench
