// Discrete validity (issue "Paths from every cell"): a free cell is valid when steepest
// descent over its 8 neighbours reaches a goal. Each cell's successor is fixed (the legal
// neighbour with the lowest value strictly below its own; ties: first in the fixed move order
// of search/grid_moves.hpp), so the successor graph is a forest. Every cell is resolved once by
// following successor pointers and writing the outcome back along the walked chain: O(cells).
// The successors, most of the work (8 neighbours a cell), are found first by bands of rows on
// the threads asked for; the walk, in cell order, is then the same on any count.
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/path.hpp"
#include "hbvp/reachability.hpp"
#include "kernels/parallel.hpp"
#include "search/grid_moves.hpp"

namespace hbvp {
namespace {

enum State : std::uint8_t { kUnknown = 0, kOpen = 1, kValid = 2, kInvalid = 3 };
constexpr std::size_t kMaxExamples = 20;

/// Successor of cell (x, y): flat index of the legal neighbour with the lowest value strictly
/// below value(x, y), or -1 (a dead end: local minimum, plateau or NaN).
std::int64_t successor(const Problem& pb, const Grid<double>& value, int x, int y) {
  double best = value(x, y);
  std::int64_t arg = -1;
  const unsigned legal = detail::legalMoves(pb, x, y);
  for (int k = 0; k < 8; ++k) {
    if (!(legal & (1u << k))) continue;
    const int nx = x + detail::kMoveDx[k], ny = y + detail::kMoveDy[k];
    const double v = value(nx, ny);
    if (v < best) {  // strict; false for NaN
      best = v;
      arg = static_cast<std::int64_t>(value.index(nx, ny));
    }
  }
  return arg;
}

}  // namespace

ValidityReport checkValidity(const Problem& problem, const Grid<double>& value, int threads) {
  if (value.width() != problem.width() || value.height() != problem.height()) {
    throw InputError("validity: value grid is " + std::to_string(value.width()) + "x" +
                     std::to_string(value.height()) + " but the map is " +
                     std::to_string(problem.width()) + "x" + std::to_string(problem.height()));
  }
  if (threads < 0) {
    throw InputError("validity: threads = " + std::to_string(threads) +
                     ": must be >= 0 (0 = all hardware threads)");
  }
  const Grid<std::uint8_t> reach = reachableFromGoals(problem);
  const std::size_t n = problem.nodes.size();
  const Node* nodes = problem.nodes.data();
  // -1 on goals and cells not walked from (their successor is never asked for).
  std::vector<std::int64_t> next(n);
  {
    const detail::ThreadScope scope(threads);
    const int w = problem.width();
    detail::forRows(0, problem.height() - 1, static_cast<std::size_t>(w),
                    [&](int, int, int lo, int hi) {
                      for (int y = lo; y <= hi; ++y) {
                        for (int x = 0; x < w; ++x) {
                          const std::size_t i = static_cast<std::size_t>(y) * w + x;
                          next[i] = nodes[i] == Node::Free && reach.values()[i]
                                        ? successor(problem, value, x, y)
                                        : -1;
                        }
                      }
                    });
  }
  std::vector<std::uint8_t> state(n, kUnknown);
  std::vector<std::int64_t> chain;
  chain.reserve(1024);

  ValidityReport report;
  for (std::size_t i = 0; i < n; ++i) {
    if (nodes[i] != Node::Free || !reach.values()[i]) continue;
    ++report.reachable_cells;
    // Walk until a resolved cell, a goal or a dead end; the chain shares that outcome.
    std::int64_t cur = static_cast<std::int64_t>(i);
    std::uint8_t outcome = kInvalid;
    while (true) {
      const std::uint8_t s = state[cur];
      if (s == kValid || s == kInvalid) {
        outcome = s;
        break;
      }
      if (s == kOpen) break;  // a cycle; impossible with strict descent, kept as a guard
      if (nodes[cur] == Node::Goal) {
        outcome = kValid;
        break;
      }
      state[cur] = kOpen;
      chain.push_back(cur);
      cur = next[static_cast<std::size_t>(cur)];
      if (cur < 0) break;
    }
    for (std::int64_t j : chain) state[j] = outcome;
    chain.clear();
    if (state[i] == kValid) {
      ++report.valid_cells;
    } else if (report.invalid_examples.size() < kMaxExamples) {
      report.invalid_examples.push_back(problem.nodes.cellAt(i));
    }
  }
  report.valid_fraction =
      report.reachable_cells == 0
          ? 1.0
          : static_cast<double>(report.valid_cells) / static_cast<double>(report.reachable_cells);
  return report;
}

ValidityReport checkValidity(const Problem& problem, const Field& field, int threads) {
  Grid<double> value(field.width(), field.height());
  for (std::size_t i = 0; i < value.size(); ++i) value.values()[i] = -field.log_q.values()[i];
  return checkValidity(problem, value, threads);
}

}  // namespace hbvp
