// A* on the grid (8-connected octile without corner cutting, or 4-connected), to one goal or
// to the nearest goal cell. Binary heap on a flat array, lazy deletion, reusable scratch.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/search.hpp"
#include "search/grid_moves.hpp"
#include "search/search_workspace.hpp"

namespace hbvp {
namespace {

using detail::HeapEntry;
using detail::SearchWorkspace;

/// Above this many goal cells the nearest-goal search uses h = 0 (plain Dijkstra): the min over
/// all goals would cost more per node than it saves. Still exact.
constexpr std::size_t kMaxHeuristicGoals = 32;

std::string cellText(Cell c) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d,%d)", c.x, c.y);
  return buf;
}

void requireFree(const Problem& pb, Cell c, const char* what) {
  if (!pb.nodes.contains(c)) {
    throw InputError(std::string(what) + " " + cellText(c) + " is outside the " +
                     std::to_string(pb.width()) + "x" + std::to_string(pb.height()) + " map");
  }
  if (pb.nodes[c] == Node::Obstacle) {
    throw InputError(std::string(what) + " " + cellText(c) + " is on an obstacle");
  }
}

/// Admissible, consistent heuristic: min over the targets of the octile (or Manhattan)
/// distance. Both ignore obstacles, so |h(a) - h(b)| <= cost(a, b) for every legal move.
class Heuristic {
 public:
  Heuristic(std::vector<Cell> targets, Connectivity conn)
      : targets_(std::move(targets)), eight_(conn == Connectivity::Eight) {}
  double operator()(int x, int y) const {
    double best = SearchWorkspace::kInf;
    for (const Cell& t : targets_) {
      const int dx = x - t.x, dy = y - t.y;
      const double h = eight_ ? detail::octile(dx, dy) : std::abs(dx) + std::abs(dy);
      best = std::min(best, h);
    }
    return targets_.empty() ? 0.0 : best;
  }

 private:
  std::vector<Cell> targets_;
  bool eight_;
};

/// The search itself. `goal_index` >= 0: stop at that cell; < 0: stop at any Goal node.
SearchResult search(const Problem& pb, Cell start, std::int64_t goal_index, const Heuristic& h,
                    Connectivity conn) {
  SearchResult result;
  const int w = pb.width();
  const std::size_t n = pb.nodes.size();
  SearchWorkspace& ws = detail::threadWorkspace();
  ws.begin(n);
  const int moves = conn == Connectivity::Eight ? 8 : 4;
  const Node* nodes = pb.nodes.data();

  const auto s = static_cast<std::int32_t>(pb.nodes.index(start));
  ws.set(s, 0.0, -1);
  ws.push({h(start.x, start.y), 0.0f, s});
  std::int32_t found = -1;
  while (!ws.empty()) {
    const HeapEntry e = ws.pop();
    // A cell's first pop carries its optimal g (consistent heuristic); later pops are stale.
    if (ws.closed(e.cell)) continue;
    ws.close(e.cell);
    ++result.expanded;
    const bool is_goal = goal_index >= 0 ? e.cell == goal_index : nodes[e.cell] == Node::Goal;
    if (is_goal) {
      found = e.cell;
      break;
    }
    const int x = e.cell % w, y = e.cell / w;
    const double ge = ws.g(e.cell);
    const unsigned legal = detail::legalMoves(pb, x, y);
    for (int k = 0; k < moves; ++k) {
      if (!(legal & (1u << k))) continue;
      const int nx = x + detail::kMoveDx[k], ny = y + detail::kMoveDy[k];
      const auto ni = static_cast<std::int32_t>(ny * w + nx);
      if (ws.closed(ni)) continue;
      const double g =
          ge + detail::stepCost(pb, static_cast<std::size_t>(ni), detail::kMoveCost[k]);
      if (g < ws.g(ni)) {
        ws.set(ni, g, e.cell);
        ws.push({g + h(nx, ny), static_cast<float>(g), ni});
      }
    }
  }
  if (found < 0) return result;
  result.found = true;
  result.cost = ws.g(found);
  for (std::int32_t i = found; i >= 0; i = ws.parent(i)) result.cells.push_back(pb.nodes.cellAt(i));
  std::reverse(result.cells.begin(), result.cells.end());
  result.length = result.cost;
  if (!pb.costs.empty()) {  // the cost is NavFn's: the length is the moves' own
    result.length = 0.0;
    for (std::size_t i = 1; i < result.cells.size(); ++i) {
      const bool diagonal =
          result.cells[i].x != result.cells[i - 1].x && result.cells[i].y != result.cells[i - 1].y;
      result.length += diagonal ? detail::kSqrt2 : 1.0;
    }
  }
  return result;
}

}  // namespace

namespace detail {
SearchWorkspace& threadWorkspace() {
  thread_local SearchWorkspace ws;
  return ws;
}
}  // namespace detail

SearchResult astar(const Problem& problem, Cell start, Connectivity conn) {
  requireFree(problem, start, "start");
  std::vector<Cell> goals;
  for (std::size_t i = 0; i < problem.nodes.size(); ++i) {
    if (problem.nodes.values()[i] == Node::Goal) goals.push_back(problem.nodes.cellAt(i));
    if (goals.size() > kMaxHeuristicGoals) {
      goals.clear();  // h = 0: Dijkstra to the nearest goal
      break;
    }
  }
  return search(problem, start, -1, Heuristic(std::move(goals), conn), conn);
}

SearchResult astar(const Problem& problem, Cell start, Cell goal, Connectivity conn) {
  requireFree(problem, start, "start");
  requireFree(problem, goal, "goal");
  return search(problem, start, static_cast<std::int64_t>(problem.nodes.index(goal)),
                Heuristic({goal}, conn), conn);
}

}  // namespace hbvp
