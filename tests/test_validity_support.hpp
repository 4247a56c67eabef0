#pragma once
// Naive validity reference for the validity tests: simulates each cell's steepest-descent walk
// on its own, with a step cap, with no memoisation and no shared state.
#include <vector>

#include "hbvp/grid.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"
#include "test_path_support.hpp"

namespace hbvp::testing {

struct NaiveValidity {
  long reachable = 0;
  long valid = 0;
  std::vector<Cell> invalid;  // all of them, row-major
};

inline NaiveValidity naiveValidity(const Problem& pb, const Grid<double>& value) {
  // Neighbour order = documented tie-break: +x, -x, +y, -y, then (+1,+1), (-1,+1), (+1,-1),
  // (-1,-1).
  const int dx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  const int dy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  NaiveValidity out;
  const long cap = static_cast<long>(pb.nodes.size()) + 1;
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (pb.nodes(x, y) != Node::Free || !reach(x, y)) continue;
      ++out.reachable;
      int cx = x, cy = y;
      bool ok = false;
      for (long step = 0; step < cap; ++step) {
        if (pb.nodes(cx, cy) == Node::Goal) {
          ok = true;
          break;
        }
        int bx = -1, by = -1;
        double best = value(cx, cy);
        for (int k = 0; k < 8; ++k) {
          const int nx = cx + dx[k], ny = cy + dy[k];
          if (!passable(pb, nx, ny)) continue;
          if (k >= 4 && (!passable(pb, nx, cy) || !passable(pb, cx, ny))) continue;
          if (value(nx, ny) < best) {
            best = value(nx, ny);
            bx = nx;
            by = ny;
          }
        }
        if (bx < 0) break;
        cx = bx;
        cy = by;
      }
      if (ok)
        ++out.valid;
      else
        out.invalid.push_back({x, y});
    }
  }
  return out;
}

}  // namespace hbvp::testing
