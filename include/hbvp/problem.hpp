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

/// 1 / (1 + sigma) for the extra decay `kappa` of ln q per cell (hbvp::Problem::costs):
/// sigma = (cosh kappa - 1) / 2 makes q = exp(-kappa x) solve q (1 + sigma) = the mean of q's
/// four neighbours.
double absorptionFactor(double kappa);

constexpr Stencil scaled(const Stencil& s, double f) {
  return {s.left * f, s.right * f, s.up * f, s.down * f};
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
  /// W, the weight of the map's traversal costs c (0-252, hbvp/costs.hpp): a costly cell
  /// absorbs the field so that, across a region of cost c, ln q falls by W c / 252 more per
  /// cell (docs/costs.md). 0 ignores costs; in [0, 10]. Costs count relative to the cheapest
  /// free cell: a uniform cost layer is no preference, and gives the homogeneous field.
  double cost_weight = 1.0;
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
  /// none. With them each free cell absorbs: q_c (1 + sigma_c) = sum of eq. (2)'s w q_nb, with
  /// sigma = (cosh(W c / 252) - 1) / 2, so that a plane wave through cells of cost c loses
  /// W c / 252 of ln q per cell more than through free ones (docs/costs.md). The weights stay
  /// positive and sum to 1 / (1 + sigma) <= 1: the matrix stays an M-matrix, and descent on q
  /// still has no local minima.
  Grid<std::uint8_t> costs;
  double cost_weight = 0.0;
  bool weighted() const { return !costs.empty() && cost_weight > 0.0; }
  /// One stencil for every cell: no direction field, no costs.
  bool uniform() const { return direction_field.empty() && !weighted(); }
  /// The weights of eq. (2) at (x, y), times 1 / (1 + sigma) where there are costs.
  Stencil stencil(int x, int y) const {
    const Stencil s =
        stencilFor(epsilon, direction_field.empty() ? direction : direction_field(x, y));
    return weighted() ? scaled(s, absorptionFactor(cost_weight * costs(x, y) / 252.0)) : s;
  }
  /// Node type of c; outside the map is an obstacle.
  Node at(Cell c) const { return nodes.contains(c) ? nodes[c] : Node::Obstacle; }
  /// Throws InputError if eps is out of range, v is not unit, the field or the costs have the
  /// wrong size, or there is no goal.
  void validate() const;
};

/// Builds the BVP for a map. `goals` overrides the map's own goal cells when non-empty.
/// Throws InputError for a goal outside the map, a goal on an obstacle (or on an unknown cell
/// under UnknownPolicy::Obstacle), no goal at all, or invalid perturbation options.
Problem makeProblem(const OccupancyMap& map, std::span<const Cell> goals,
                    const ProblemOptions& options = {});

}  // namespace hbvp
