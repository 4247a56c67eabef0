#include "logspace/log_march.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hbvp::detail {
namespace {

// Tentative l of free cell i from its current neighbour states (see the header).
double tentative(const PaddedProblem& pp, const std::vector<double>& l,
                 const std::vector<std::uint8_t>& done, std::size_t i) {
  // Known neighbours: finalized ones, and not yet finalized ones that already hold a
  // tentative value (lateral cells of the same front); the rest are "ahead" (A_U).
  double lp = kNegInf;
  for (int k = 0; k < 4; ++k) {
    const std::size_t j = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + pp.offset[k]);
    if ((done[j] || pp.nodes[j] == Node::Free) && l[j] > lp) lp = l[j];
  }
  double s = 0.0, au = 0.0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t j = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + pp.offset[k]);
    if (done[j] || (pp.nodes[j] == Node::Free && l[j] > kNegInf)) {
      s += pp.weight[k][i] * std::exp(l[j] - lp);
    } else if (pp.nodes[j] == Node::Free) {
      au += pp.weight[k][i];
    }
  }
  const double disc = std::max(0.0, 1.0 - 4.0 * au * s);
  return lp + std::log(2.0 * s / (1.0 + std::sqrt(disc)));
}

}  // namespace

void marchFrom(const PaddedProblem& pp, std::vector<double>& l, std::vector<std::uint8_t>& done,
               const std::vector<std::uint32_t>& seeds, double stop_below,
               std::vector<std::uint32_t>& order, MarchScratch& scratch) {
  // A binary max-heap on the scratch's vector (std::push_heap / pop_heap, as
  // std::priority_queue does), so that its memory is reused.
  auto& heap = scratch.heap;
  auto& touched = scratch.touched;
  heap.clear();
  touched.clear();
  auto push = [&](double t, std::uint32_t j) {
    heap.emplace_back(t, j);
    std::push_heap(heap.begin(), heap.end());
  };
  auto relaxNeighbours = [&](std::size_t i) {
    for (int k = 0; k < 4; ++k) {
      const std::size_t j = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + pp.offset[k]);
      if (done[j] || pp.nodes[j] != Node::Free) continue;
      const double t = tentative(pp, l, done, j);
      // Lazy deletion: stale entries are skipped when popped (l[j] holds the newest value,
      // which uses the most finalized neighbours and may be lower than an earlier one).
      if (t != l[j]) {
        if (l[j] == kNegInf) touched.push_back(static_cast<std::uint32_t>(j));
        l[j] = t;
        push(t, static_cast<std::uint32_t>(j));
      }
    }
  };
  for (std::uint32_t s : seeds) relaxNeighbours(s);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const auto [t, j] = heap.back();
    heap.pop_back();
    if (done[j] || t != l[j]) continue;
    if (t < stop_below) break;
    done[j] = 1;
    order.push_back(j);
    relaxNeighbours(j);
  }
  for (std::uint32_t j : touched) {
    if (!done[j]) l[j] = kNegInf;
  }
}

}  // namespace hbvp::detail
