#include "qspace/worklist_relaxation.hpp"

#include <cmath>

#include "qspace/relax.hpp"

namespace hbvp::detail {
namespace {

template <bool kUniform>
WorklistOutcome relaxQueue(QLevel& L, const std::vector<int>& rows, double threshold,
                           long long budget, WorklistScratch& scratch) {
  double* u = L.u.data();
  const unsigned char* reach = L.reach.data();
  const kernel::Weights<kUniform> w(L);
  const std::ptrdiff_t s = L.stride;
  // A node needs relaxing when its relative residual is not below the threshold: q > 0 as
  // relativeResidual reads it, or q <= 0 beside a positive neighbour sum (which it then takes).
  const auto high = [&](std::size_t n) {
    if (!reach[n]) return false;
    const auto i = static_cast<std::ptrdiff_t>(n);
    const double sum = kernel::neighbourSum<kUniform>(u, w, i, s);
    if (!(u[i] > 0.0)) return sum > 0.0;
    return !(std::abs(sum - u[i]) < threshold * u[i]);
  };
  WorklistOutcome out;
  LevelArray<std::size_t>& queue = scratch.queue;
  queue.clear();
  scratch.undo.clear();
  // A node may be queued more than once before its turn; a later copy finds it below the
  // threshold and is skipped. The queue never holds more than the seeds (at most budget) and
  // 4 x budget entries, so neither array grows in the loops below.
  queue.reserve(static_cast<std::size_t>(5 * budget + 1));
  scratch.undo.reserve(static_cast<std::size_t>(budget));
  for (const int py : rows) {
    const ColumnSpan c = L.liveIn(py);
    for (int px = c.lo; px <= c.hi; ++px) {
      const std::size_t i = L.at(px, py);
      if (!high(i)) continue;
      queue.push_back(i);
      if (static_cast<long long>(queue.size()) > budget) {  // too many: not one update
        out.seeds = static_cast<long long>(queue.size());
        return out;
      }
    }
  }
  out.seeds = static_cast<long long>(queue.size());
  const std::size_t up = static_cast<std::size_t>(s);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t n = queue[head];
    if (!high(n)) continue;
    if (out.relaxations == budget) {
      undoRelaxations(L, scratch);
      return out;
    }
    const auto i = static_cast<std::ptrdiff_t>(n);
    scratch.undo.push_back({n, u[i]});
    u[i] = kernel::neighbourSum<kUniform>(u, w, i, s);  // eq. (2), f = 0
    ++out.relaxations;
    for (const std::size_t j : {n - 1, n + 1, n - up, n + up}) {
      if (high(j)) queue.push_back(j);
    }
  }
  out.drained = true;
  return out;
}

}  // namespace

WorklistOutcome relaxAboveThreshold(QLevel& L, const std::vector<int>& rows, double threshold,
                                    long long budget, WorklistScratch& scratch) {
  return L.uniform ? relaxQueue<true>(L, rows, threshold, budget, scratch)
                   : relaxQueue<false>(L, rows, threshold, budget, scratch);
}

void undoRelaxations(QLevel& L, WorklistScratch& scratch) {
  // Newest first: a node updated twice gets its first value back.
  for (auto it = scratch.undo.rbegin(); it != scratch.undo.rend(); ++it) L.u[it->node] = it->u;
  scratch.undo.clear();
}

}  // namespace hbvp::detail
