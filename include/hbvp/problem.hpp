#pragma once
// The discrete boundary value problem of the paper, eq. (1)-(2), in cell coordinates:
//   p(x,y) = [p(x+1,y) + p(x-1,y) + p(x,y+1) + p(x,y-1)]/4
//          + eps * [(p(x+1,y) - p(x-1,y)) vx + (p(x,y+1) - p(x,y-1)) vy] / 8
// with Dirichlet conditions p = 1 on obstacles and outside the map, p = 0 on goals.
// The weights sum to 1, so q = 1 - p satisfies the same equation with q = 0 on obstacles and
// q = 1 on goals; solvers work on q (or ln q), which keeps far-field values representable.
#include <cstdint>
#include <span>

#include "hbvp/geometry.hpp"
#include "hbvp/grid.hpp"
#include "hbvp/occupancy_map.hpp"

namespace hbvp {

enum class Node : std::uint8_t {
  Free = 0,      // unknown value, relaxed by the solver
  Obstacle = 1,  // Dirichlet p = 1 (q = 0)
  Goal = 2,      // Dirichlet p = 0 (q = 1)
};

enum class UnknownPolicy { Obstacle, Free };

/// Weights of the four neighbours in eq. (2). They sum to 1 and are all positive for eps < 2.
struct Stencil {
  double left = 0.25;   // p(x-1, y)
  double right = 0.25;  // p(x+1, y)
  double up = 0.25;     // p(x, y-1), the previous row ("top" in the paper)
  double down = 0.25;   // p(x, y+1), the next row ("bottom" in the paper)
  friend bool operator==(const Stencil&, const Stencil&) = default;
};

/// Stencil of eq. (2) for perturbation strength eps and unit direction v.
constexpr Stencil stencilFor(double eps, Vec2 v) {
  return {0.25 - eps * v.x / 8.0, 0.25 + eps * v.x / 8.0, 0.25 - eps * v.y / 8.0,
          0.25 + eps * v.y / 8.0};
}

/// The eps * v perturbation of eq. (1).
struct PerturbationOptions {
  double epsilon = 0.0;      // strength, must lie in [0, 2)
  Vec2 direction{1.0, 0.0};  // v; normalised to |v| = 1 by makeProblem, must not be zero
  /// Throws InputError naming the field, the value and the rule broken.
  void validate() const;
};

struct ProblemOptions {
  UnknownPolicy unknown = UnknownPolicy::Obstacle;
  PerturbationOptions perturbation;
  /// W of the cells' conductance k = exp(-W c / 252) where the map has costs c (0-252):
  /// 0 ignores costs; larger W trades length for cheaper cells (docs/costs.md). In [0, 100].
  double cost_weight = 10.0;
};

struct Problem {
  Grid<Node> nodes;
  double epsilon = 0.0;
  Vec2 direction{1.0, 0.0};  // unit vector
  /// Optional per-cell direction v(x, y) (unit vectors, same size as nodes). Empty: uniform.
  Grid<Vec2> direction_field;

  int width() const { return nodes.width(); }
  int height() const { return nodes.height(); }
  /// Per-cell traversal costs (0-252, same size as nodes) and their weight W; empty or W = 0:
  /// none. With them the BVP is div(k grad p) = eps v . grad p, k = exp(-W c / 252)
  /// (docs/costs.md); the stencil weights stay positive and sum to 1.
  Grid<std::uint8_t> costs;
  double cost_weight = 0.0;
  bool weighted() const { return !costs.empty() && cost_weight > 0.0; }
  /// One stencil for every cell: no direction field, no costs.
  bool uniform() const { return direction_field.empty() && !weighted(); }
  /// The conductance of free cell (x, y): exp(-W c / 252); 1 without costs.
  double conductance(int x, int y) const;
  /// The weights of eq. (2) at (x, y), with the costs' conductances where there are costs.
  Stencil stencil(int x, int y) const {
    const Stencil s = stencilFor(epsilon, direction_field.empty() ? direction : direction_field(x, y));
    return weighted() ? weightedStencil(x, y, s) : s;
  }
  /// Node type of c; outside the map is an obstacle.
  Node at(Cell c) const { return nodes.contains(c) ? nodes[c] : Node::Obstacle; }
  /// Throws InputError if eps is out of range, v is not unit, the field or the costs have the
  /// wrong size, or there is no goal.
  void validate() const;

 private:
  Stencil weightedStencil(int x, int y, const Stencil& s) const;
};

/// Builds the BVP for a map. `goals` overrides the map's own goal cells when non-empty.
/// Throws InputError for a goal outside the map, a goal on an obstacle (or on an unknown cell
/// under UnknownPolicy::Obstacle), no goal at all, or invalid perturbation options.
Problem makeProblem(const OccupancyMap& map, std::span<const Cell> goals,
                    const ProblemOptions& options = {});

}  // namespace hbvp
