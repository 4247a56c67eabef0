#include "hbvp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "hbvp/costs.hpp"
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
  if (!(cost_weight >= 0.0 && cost_weight <= kMaxCostWeight)) {
    throw InputError("problem.cost_weight = " + detail::formatNumber(cost_weight) +
                     ": must lie in [0, 10]");
  }
  if (weighted()) {
    for (std::uint8_t c : costs.values()) {
      if (c > kMaxCost) {
        throw InputError("problem.costs: a cost of " + std::to_string(c) +
                         ": costs lie in [0, 252] (253-255 are obstacles and unknown cells)");
      }
    }
  }
  // memchr: every solve validates its problem, and a loop over every node cost 0.1 ms at 513^2.
  static_assert(sizeof(Node) == 1);
  if (nodes.values().empty() ||
      std::memchr(nodes.data(), static_cast<int>(Node::Goal), nodes.values().size()) == nullptr) {
    throw InputError("problem: no goal cell");
  }
}

double absorptionFactor(double kappa) {
  return 1.0 / (1.0 + 0.5 * (std::cosh(kappa) - 1.0));
}

Problem makeProblem(const OccupancyMap& map, std::span<const Cell> goals,
                    const ProblemOptions& options) {
  options.perturbation.validate();
  if (!(options.cost_weight >= 0.0 && options.cost_weight <= kMaxCostWeight)) {
    throw InputError("cost_weight = " + detail::formatNumber(options.cost_weight) +
                     ": must lie in [0, 10] (0 ignores costs)");
  }
  if (!map.costs.empty() &&
      (map.costs.width() != map.width() || map.costs.height() != map.height())) {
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
    // Costs are preferences: relative to the cheapest free or goal cell, so that a uniform
    // layer changes nothing. Where none is left, the problem stays uniform (the same bits).
    std::uint8_t lowest = kMaxCost;
    for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
      if (pb.nodes.values()[i] != Node::Obstacle) {
        lowest = std::min(lowest, std::min(map.costs.values()[i], kMaxCost));
      }
    }
    bool any = false;
    pb.costs = Grid<std::uint8_t>(map.width(), map.height(), 0);
    for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
      if (pb.nodes.values()[i] == Node::Obstacle) continue;
      const std::uint8_t c = std::min(map.costs.values()[i], kMaxCost);
      pb.costs.values()[i] = static_cast<std::uint8_t>(c - lowest);
      any = any || c > lowest;
    }
    if (any) {
      pb.cost_weight = options.cost_weight;
    } else {
      pb.costs = {};
    }
  }
  return pb;
}

}  // namespace hbvp
