#include "multigrid/goal_relaxation.hpp"

#include <algorithm>
#include <array>

#include "qspace/relax.hpp"

namespace hbvp::detail {

void findGoalNeighbourhood(const QLevel& L, int radius, std::vector<std::size_t>& nodes) {
  nodes.clear();
  struct Box {
    int x0, x1, y0, y1;
  };
  std::array<Box, kMaxPointGoalCells> boxes;
  int count = 0;
  const std::ptrdiff_t s = L.stride;
  for (const std::size_t i : L.goals) {
    const bool boundary = L.node[i - 1] == Node::Free || L.node[i + 1] == Node::Free ||
                          L.node[i - s] == Node::Free || L.node[i + s] == Node::Free;
    if (!boundary) continue;
    if (count == kMaxPointGoalCells) {
      nodes.clear();
      return;
    }
    const int px = static_cast<int>(i % static_cast<std::size_t>(s));
    const int py = static_cast<int>(i / static_cast<std::size_t>(s));
    boxes[count++] = {std::max(1, px - radius), std::min(L.w, px + radius),
                      std::max(1, py - radius), std::min(L.h, py + radius)};
  }
  // Row by row, the union of the boxes' intervals (a node is listed once).
  std::array<std::pair<int, int>, kMaxPointGoalCells> spans;
  for (int py = 1; py <= L.h; ++py) {
    int n = 0;
    for (int b = 0; b < count; ++b) {
      if (boxes[b].y0 <= py && py <= boxes[b].y1) spans[n++] = {boxes[b].x0, boxes[b].x1};
    }
    std::sort(spans.begin(), spans.begin() + n);
    int next = 1;  // first column not listed yet in this row
    for (int k = 0; k < n; ++k) {
      for (int px = std::max(next, spans[k].first); px <= spans[k].second; ++px) {
        const std::size_t i = L.at(px, py);
        if (L.node[i] == Node::Free) nodes.push_back(i);
      }
      next = std::max(next, spans[k].second + 1);
    }
  }
}

namespace {

template <bool kUniform>
void relaxNodes(QLevel& L, const std::vector<std::size_t>& nodes, int sweeps) {
  double* u = L.u.data();
  const kernel::Weights<kUniform> w(L);
  const std::ptrdiff_t s = L.stride;
  for (int k = 0; k < sweeps; ++k) {
    for (const std::size_t n : nodes) {
      const auto i = static_cast<std::ptrdiff_t>(n);
      u[i] = kernel::neighbourSum<kUniform>(u, w, i, s);  // eq. (2), f = 0
    }
  }
}

}  // namespace

void relaxGoalNeighbourhood(QLevel& L, const std::vector<std::size_t>& nodes, int sweeps) {
  if (L.uniform) {
    relaxNodes<true>(L, nodes, sweeps);
  } else {
    relaxNodes<false>(L, nodes, sweeps);
  }
}

}  // namespace hbvp::detail
