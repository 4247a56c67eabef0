// Full Dijkstra field from every goal cell (a navigation function like ROS navfn), with the
// same moves as A*: 8-connected octile without corner cutting, or 4-connected.
#include <algorithm>
#include <limits>
#include <vector>

#include "hbvp/search.hpp"
#include "search/grid_moves.hpp"
#include "search/search_workspace.hpp"

namespace hbvp {

Grid<double> dijkstraField(const Problem& problem, Connectivity conn) {
  const double inf = std::numeric_limits<double>::infinity();
  const int w = problem.width();
  Grid<double> dist(problem.width(), problem.height(), inf);
  std::vector<std::uint8_t> done(problem.nodes.size(), 0);
  std::vector<detail::HeapEntry> heap;
  heap.reserve(problem.nodes.size() / 4 + 16);
  const detail::HeapAfter after;
  for (std::size_t i = 0; i < problem.nodes.size(); ++i) {
    if (problem.nodes.values()[i] != Node::Goal) continue;
    dist.values()[i] = 0.0;
    heap.push_back({0.0, 0.0f, static_cast<std::int32_t>(i)});
  }
  std::make_heap(heap.begin(), heap.end(), after);
  const int moves = conn == Connectivity::Eight ? 8 : 4;
  double* d = dist.data();
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), after);
    const detail::HeapEntry e = heap.back();
    heap.pop_back();
    if (done[e.cell] || e.f > d[e.cell]) continue;  // stale
    done[e.cell] = 1;
    const int x = e.cell % w, y = e.cell / w;
    const unsigned legal = detail::legalMoves(problem, x, y);
    for (int k = 0; k < moves; ++k) {
      if (!(legal & (1u << k))) continue;
      const auto ni =
          static_cast<std::int32_t>((y + detail::kMoveDy[k]) * w + x + detail::kMoveDx[k]);
      const double g =
          e.f + detail::stepCost(problem, static_cast<std::size_t>(ni), detail::kMoveCost[k]);
      if (g < d[ni]) {
        d[ni] = g;
        heap.push_back({g, static_cast<float>(g), ni});
        std::push_heap(heap.begin(), heap.end(), after);
      }
    }
  }
  return dist;
}

}  // namespace hbvp
