#pragma once
// Graph-search baselines on the grid: A* and a full Dijkstra field (like ROS navfn).
#include <cstdint>
#include <span>
#include <vector>

#include "hbvp/geometry.hpp"
#include "hbvp/grid.hpp"
#include "hbvp/problem.hpp"

namespace hbvp {

enum class Connectivity {
  Four,   // unit moves
  Eight,  // octile: diagonal sqrt(2), a diagonal only when both orthogonal neighbours are free
};

struct SearchResult {
  bool found = false;
  std::vector<Cell> cells;  // start first, goal last; empty if not found
  double length = 0.0;      // cells
  /// What the search minimised: the length, or with costs (Problem::costs) NavFn's cost, 50 +
  /// 0.8 c per cell entered over 50 per free cell (a path through free cells: its length).
  double cost = 0.0;
  std::int64_t expanded = 0;  // nodes popped
};

/// A* from start to the nearest of the problem's goal cells (obstacles block). Throws
/// InputError if start is outside the map or blocked.
SearchResult astar(const Problem& problem, Cell start, Connectivity conn = Connectivity::Eight);
/// A* from start to one given goal cell.
SearchResult astar(const Problem& problem, Cell start, Cell goal,
                   Connectivity conn = Connectivity::Eight);

/// Path length (cells) from every cell to the nearest goal, or with costs NavFn's cost (as
/// SearchResult::cost); +inf where unreachable or blocked.
Grid<double> dijkstraField(const Problem& problem, Connectivity conn = Connectivity::Eight);

/// Standard line-of-sight shortcut smoothing: keeps a subsequence of the path whose straight
/// segments pass only through free cells (supercover test).
std::vector<GridPoint> smoothLineOfSight(const Problem& problem, std::span<const Cell> path);

}  // namespace hbvp
