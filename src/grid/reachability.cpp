#include "hbvp/reachability.hpp"

#include <vector>

namespace hbvp {

Grid<std::uint8_t> reachableFromGoals(const Problem& problem) {
  const Grid<Node>& nodes = problem.nodes;
  Grid<std::uint8_t> seen(nodes.width(), nodes.height(), 0);
  std::vector<Cell> stack;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes.values()[i] == Node::Goal) {
      seen.values()[i] = 1;
      stack.push_back(nodes.cellAt(i));
    }
  }
  constexpr int dx[4] = {1, -1, 0, 0};
  constexpr int dy[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    for (int k = 0; k < 4; ++k) {
      const Cell n{c.x + dx[k], c.y + dy[k]};
      if (!nodes.contains(n) || seen[n] || nodes[n] == Node::Obstacle) continue;
      seen[n] = 1;
      stack.push_back(n);
    }
  }
  return seen;
}

}  // namespace hbvp
