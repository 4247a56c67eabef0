#include "hbvp/problem.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "hbvp/error.hpp"
#include "util/format.hpp"

namespace hbvp {
void PerturbationOptions::validate() const {
  if (!std::isfinite(epsilon) || epsilon < 0.0 || epsilon >= 2.0) {
    throw InputError("perturbation.epsilon = " + detail::formatNumber(epsilon) +
                     ": must lie in [0, 2) so that every stencil weight stays positive");
  }
  if (!std::isfinite(direction.x) || !std::isfinite(direction.y)) {
    throw InputError("perturbation.direction = (" + detail::formatNumber(direction.x) + ", " +
                     detail::formatNumber(direction.y) + "): must be finite");
  }
  if (norm(direction) == 0.0) {
    throw InputError("perturbation.direction = (0, 0): must be a non-zero vector");
  }
}

void Problem::validate() const {
  PerturbationOptions{epsilon, direction}.validate();
  if (std::abs(norm(direction) - 1.0) > 1e-9) {
    throw InputError("problem.direction: must be a unit vector, |v| = " +
                     detail::formatNumber(norm(direction)));
  }
  if (!direction_field.empty()) {
    if (direction_field.width() != width() || direction_field.height() != height()) {
      throw InputError("problem.direction_field: size must match the map");
    }
    for (const Vec2& v : direction_field.values()) {
      if (!(std::abs(norm(v) - 1.0) <= 1e-9)) {
        throw InputError(
            "problem.direction_field: every vector must be a unit vector, found |v| = " +
            detail::formatNumber(norm(v)));
      }
    }
  }
  if (!costs.empty() && (costs.width() != width() || costs.height() != height())) {
    throw InputError("problem.costs: size must match the map");
  }
  if (!(cost_weight >= 0.0 && cost_weight <= 100.0)) {
    throw InputError("problem.cost_weight = " + detail::formatNumber(cost_weight) +
                     ": must lie in [0, 100]");
  }
  // memchr: every solve validates its problem, and a loop over every node cost 0.1 ms at 513^2.
  static_assert(sizeof(Node) == 1);
  if (nodes.values().empty() ||
      std::memchr(nodes.data(), static_cast<int>(Node::Goal), nodes.values().size()) == nullptr) {
    throw InputError("problem: no goal cell");
  }
}

double Problem::conductance(int x, int y) const {
  if (!weighted()) return 1.0;
  return std::exp(-cost_weight * static_cast<double>(costs(x, y)) / 252.0);
}

// div(k grad p) in the form of eq. (2): each face's conductance, the harmonic mean of its two
// cells' (a face to an obstacle or the map's edge takes the cell's own), times the face's
// weight 4 w of eq. (2), normalised. Uniform k gives eq. (2) back; every weight stays positive
// for eps < 2, so the discrete maximum principle, and with it descent without local minima,
// holds for any costs.
Stencil Problem::weightedStencil(int x, int y, const Stencil& s) const {
  // EXPERIMENT: absorption sigma = W c / 252 / 16: q_c (1 + sigma) = sum w q_nb
  const double sigma = cost_weight * static_cast<double>(costs(x, y)) / 252.0 / 16.0;
  const double f = 1.0 / (1.0 + sigma);
  return {s.left * f, s.right * f, s.up * f, s.down * f};
}

Problem makeProblem(const OccupancyMap& map, std::span<const Cell> goals,
                    const ProblemOptions& options) {
  options.perturbation.validate();
  if (!(options.cost_weight >= 0.0 && options.cost_weight <= 100.0)) {
    throw InputError("cost_weight = " + detail::formatNumber(options.cost_weight) +
                     ": must lie in [0, 100] (0 ignores costs)");
  }
  if (!map.costs.empty() && (map.costs.width() != map.width() || map.costs.height() != map.height())) {
    throw InputError("map.costs: " + std::to_string(map.costs.width()) + "x" +
                     std::to_string(map.costs.height()) + " for a " + std::to_string(map.width()) +
                     "x" + std::to_string(map.height()) + " map");
  }
  Problem pb;
  pb.epsilon = options.perturbation.epsilon;
  const Vec2 v = options.perturbation.direction;
  pb.direction = {v.x / norm(v), v.y / norm(v)};
  pb.nodes = Grid<Node>(map.width(), map.height(), Node::Free);
  const bool unknown_blocks = options.unknown == UnknownPolicy::Obstacle;
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    const Occupancy o = map.cells.values()[i];
    const bool blocked = o == Occupancy::Obstacle || (o == Occupancy::Unknown && unknown_blocks);
    pb.nodes.values()[i] = blocked ? Node::Obstacle : Node::Free;
  }
  const std::span<const Cell> chosen = goals.empty() ? std::span<const Cell>(map.goals) : goals;
  if (chosen.empty()) {
    throw InputError("no goal: give one with --goal X,Y or mark goal pixels with --goal-value");
  }
  for (Cell g : chosen) {
    const std::string where = "goal (" + std::to_string(g.x) + "," + std::to_string(g.y) + ")";
    if (!map.cells.contains(g)) {
      throw InputError(where + " is outside the " + std::to_string(map.width()) + "x" +
                       std::to_string(map.height()) + " map");
    }
    if (pb.nodes[g] == Node::Obstacle) {
      throw InputError(where + (map.cells[g] == Occupancy::Unknown
                                    ? " is on an unknown cell (treated as obstacle; see --unknown)"
                                    : " is on an obstacle"));
    }
    pb.nodes[g] = Node::Goal;
  }
  if (!map.costs.empty() && options.cost_weight > 0.0) {
    pb.costs = map.costs;
    pb.cost_weight = options.cost_weight;
  }
  return pb;
}

}  // namespace hbvp
