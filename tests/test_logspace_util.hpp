#pragma once
// Test helper of the log-space solver tests: an independent steepest-descent validity check.
#include <cmath>
#include <cstdint>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"

namespace hbvp::testutil {

/// Fraction of reachable free cells that have an 8-neighbour with strictly larger ln q,
/// diagonal steps only between two free orthogonal neighbours (no corner cutting). Also
/// counts cells whose ln q is NaN or not finite as invalid.
inline double validFraction(const Problem& pb, const Field& f) {
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  const int w = pb.width(), h = pb.height();
  auto blocked = [&](int x, int y) { return pb.at({x, y}) == Node::Obstacle; };
  std::int64_t total = 0, good = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (pb.nodes(x, y) != Node::Free || !reach(x, y)) continue;
      ++total;
      const double lc = f.log_q(x, y);
      if (!std::isfinite(lc)) continue;
      bool ok = false;
      for (int dy = -1; dy <= 1 && !ok; ++dy) {
        for (int dx = -1; dx <= 1 && !ok; ++dx) {
          if ((dx == 0 && dy == 0) || blocked(x + dx, y + dy)) continue;
          if (dx != 0 && dy != 0 && (blocked(x + dx, y) || blocked(x, y + dy))) continue;
          ok = f.log_q(x + dx, y + dy) > lc;
        }
      }
      good += ok;
    }
  }
  return total == 0 ? 1.0 : static_cast<double>(good) / static_cast<double>(total);
}

}  // namespace hbvp::testutil
