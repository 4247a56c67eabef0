#pragma once
// Test maps of the exact solvers' tests (test_log_tree, test_log_layers): perfect mazes with
// corridors one or more cells wide, and a problem with given goals and perturbation.
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"

namespace hbvp::testutil {

/// A perfect maze (depth-first backtracker) of cw x ch maze cells, each k x k free cells,
/// walls one cell thick, with openings as wide as the corridors: free space is a tree of
/// k-wide corridors (for k > 1, loops of free cells everywhere at the scale of cells; for
/// k = 1 the free cells themselves form a tree, maze cells at odd coordinates).
inline OccupancyMap wideMaze(int cw, int ch, int k, unsigned seed) {
  OccupancyMap m;
  const int p = k + 1;  // period
  m.cells = Grid<Occupancy>(cw * p + 1, ch * p + 1, Occupancy::Obstacle);
  auto open = [&](int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) m.cells[{x, y}] = Occupancy::Free;
    }
  };
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(cw * ch), 0);
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  seen[0] = 1;
  open(1, 1, k, k);
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    std::vector<std::pair<int, int>> next;
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx >= 0 && ny >= 0 && nx < cw && ny < ch && !seen[ny * cw + nx]) next.push_back({nx, ny});
    }
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const auto [nx, ny] = next[rng() % next.size()];
    seen[ny * cw + nx] = 1;
    open(nx * p + 1, ny * p + 1, k, k);
    if (nx != x) {
      open(std::max(x, nx) * p, y * p + 1, 1, k);  // the wall column between them
    } else {
      open(x * p + 1, std::max(y, ny) * p, k, 1);
    }
    stack.push_back({nx, ny});
  }
  return m;
}

inline Problem withGoals(const OccupancyMap& m, std::vector<Cell> goals, double eps = 0.0,
                         Vec2 dir = {1.0, 0.0}) {
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  po.perturbation.direction = dir;
  return makeProblem(m, goals, po);
}

/// Gives `pb` a per-cell direction field that turns across the map (angle 0.37 x - 0.21 y).
inline void setTurningDirections(Problem& pb) {
  pb.direction_field = Grid<Vec2>(pb.width(), pb.height(), Vec2{1.0, 0.0});
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      const double a = 0.37 * x - 0.21 * y;
      pb.direction_field(x, y) = {std::cos(a), std::sin(a)};
    }
  }
}

}  // namespace hbvp::testutil
