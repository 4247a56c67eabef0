#pragma once
// Internal: the 8 grid moves and the corner rule shared by A*, Dijkstra, validity and
// streamlines. A diagonal move is legal only when both orthogonal neighbours it passes between
// are traversable (no corner cutting).
#include <cmath>
#include <cstdint>

#include "hbvp/problem.hpp"

namespace hbvp::detail {

inline constexpr double kSqrt2 = 1.41421356237309504880;

/// Move k: orthogonal first (+x, -x, +y, -y), then diagonals. This order is also the
/// documented tie-break of the steepest-descent rule.
inline constexpr int kMoveDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
inline constexpr int kMoveDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
inline constexpr double kMoveCost[8] = {1.0, 1.0, 1.0, 1.0, kSqrt2, kSqrt2, kSqrt2, kSqrt2};

/// Traversable: inside the map and not an obstacle (goal cells are traversable).
inline bool traversable(const Problem& pb, int x, int y) {
  return pb.nodes.contains(x, y) && pb.nodes(x, y) != Node::Obstacle;
}

/// Whether move k from (x, y) is legal: the target is traversable and, for a diagonal, both
/// orthogonal cells it passes between are traversable too.
inline bool moveLegal(const Problem& pb, int x, int y, int k) {
  const int nx = x + kMoveDx[k], ny = y + kMoveDy[k];
  if (!traversable(pb, nx, ny)) return false;
  if (k < 4) return true;
  return traversable(pb, nx, y) && traversable(pb, x, ny);
}

/// Bit k set when move k from (x, y) is legal (same rule as moveLegal, computed once per cell:
/// the orthogonal results are reused for the diagonals).
inline unsigned legalMoves(const Problem& pb, int x, int y) {
  unsigned m = 0;
  for (int k = 0; k < 4; ++k) m |= traversable(pb, x + kMoveDx[k], y + kMoveDy[k]) ? 1u << k : 0u;
  // Diagonal k (4..7) needs its x-neighbour (bit 0 for +x, 1 for -x) and y-neighbour (bit 2
  // for +y, 3 for -y).
  for (int k = 4; k < 8; ++k) {
    const unsigned xbit = kMoveDx[k] > 0 ? 1u : 2u, ybit = kMoveDy[k] > 0 ? 4u : 8u;
    if ((m & xbit) && (m & ybit) && traversable(pb, x + kMoveDx[k], y + kMoveDy[k])) m |= 1u << k;
  }
  return m;
}

/// NavFn's cost of a move of length `len` into cell i, in free steps: its 50 + 0.8 c per cell
/// over the 50 of a free one (hbvp/costs.hpp); the length itself without costs. Never less
/// than the length, so the octile heuristic stays admissible.
inline double stepCost(const Problem& pb, std::size_t i, double len) {
  return pb.costs.empty() ? len : len * (1.0 + 0.016 * static_cast<double>(pb.costs.values()[i]));
}

/// Octile distance: consistent lower bound of the 8-connected path length.
inline double octile(int dx, int dy) {
  const double ax = std::abs(dx), ay = std::abs(dy);
  return ax > ay ? ax + (kSqrt2 - 1.0) * ay : ay + (kSqrt2 - 1.0) * ax;
}

}  // namespace hbvp::detail
