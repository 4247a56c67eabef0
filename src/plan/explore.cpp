// Exploration: frontier clusters as the goals of one field (hbvp/explore.hpp).
#include "hbvp/explore.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hbvp/error.hpp"
#include "util/format.hpp"

namespace hbvp {

void FrontierOptions::validate() const {
  if (min_cluster_size < 1) {
    throw InputError("frontier.min_cluster_size = " + std::to_string(min_cluster_size) +
                     ": must be >= 1");
  }
}

void ExploreOptions::validate() const {
  frontier.validate();
  problem.perturbation.validate();
  solver.validate();
  streamline.validate();
}

std::vector<Frontier> findFrontiers(const OccupancyMap& map, const FrontierOptions& options) {
  options.validate();
  const int w = map.width(), h = map.height();
  auto unknown = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && map.cells(x, y) == Occupancy::Unknown;
  };
  Grid<std::uint8_t> frontier(w, h, 0);  // 1: a frontier cell not yet in a cluster
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (map.cells(x, y) != Occupancy::Free) continue;
      if (unknown(x - 1, y) || unknown(x + 1, y) || unknown(x, y - 1) || unknown(x, y + 1)) {
        frontier(x, y) = 1;
      }
    }
  }
  // Clusters by a flood fill over the 8 neighbours; the stack is the cluster itself.
  std::vector<Frontier> out;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (frontier(x, y) != 1) continue;
      Frontier f;
      frontier(x, y) = 2;
      f.cells.push_back({x, y});
      for (std::size_t k = 0; k < f.cells.size(); ++k) {
        const Cell c = f.cells[k];
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = c.x + dx, ny = c.y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h || frontier(nx, ny) != 1) continue;
            frontier(nx, ny) = 2;
            f.cells.push_back({nx, ny});
          }
        }
      }
      if (static_cast<int>(f.cells.size()) < options.min_cluster_size) continue;
      std::sort(f.cells.begin(), f.cells.end(),
                [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
      out.push_back(std::move(f));
    }
  }
  return out;
}

Exploration explore(const OccupancyMap& map, GridPoint start, const ExploreOptions& options) {
  options.validate();
  const Cell s{static_cast<int>(std::lround(start.x)), static_cast<int>(std::lround(start.y))};
  const std::string where =
      "start (" + detail::formatNumber(start.x) + "," + detail::formatNumber(start.y) + ")";
  if (!map.cells.contains(s)) throw InputError(where + " is outside the map");
  if (map.cells[s] != Occupancy::Free) {
    throw InputError(where + (map.cells[s] == Occupancy::Unknown ? " is on an unknown cell"
                                                                 : " is on an obstacle"));
  }
  Exploration out;
  out.frontiers = findFrontiers(map, options.frontier);
  if (out.frontiers.empty()) {
    throw InputError("no frontier: no cluster of at least " +
                     std::to_string(options.frontier.min_cluster_size) +
                     " free cells next to unknown ones (the map is explored)");
  }
  std::vector<Cell> goals;
  for (const Frontier& f : out.frontiers) goals.insert(goals.end(), f.cells.begin(), f.cells.end());
  ProblemOptions po = options.problem;
  po.unknown = UnknownPolicy::Obstacle;
  out.problem = makeProblem(map, goals, po);
  out.solution = solve(out.problem, options.solver);
  const SolveReport& r = out.solution.report;
  if (!r.converged()) throw Error("explore: the field did not converge: " + r.brief());
  out.path = traceStreamline(out.problem, out.solution.field, start, options.streamline);
  if (!out.path.reached()) return out;
  // The frontier cell nearest the path's end (the streamline stops within its goal radius).
  const GridPoint end = out.path.points.back();
  double best = INFINITY;
  for (std::size_t k = 0; k < out.frontiers.size(); ++k) {
    for (Cell c : out.frontiers[k].cells) {
      const double d = std::hypot(c.x - end.x, c.y - end.y);
      if (d < best) best = d, out.target = c, out.cluster = k;
    }
  }
  return out;
}

}  // namespace hbvp
