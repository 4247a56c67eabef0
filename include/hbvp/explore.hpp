#pragma once
// Exploration (paper, Section V: the BVP planner "for mapping and exploration"): the goals are
// the frontier, free cells next to unknown space, and one field leads every known cell to the
// frontier; descent from the robot ends where the map should grow.
#include <cstddef>
#include <optional>
#include <vector>

#include "hbvp/occupancy_map.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"

namespace hbvp {

struct FrontierOptions {
  /// Clusters (8-connected) of fewer frontier cells than this are left out: a gap of a cell or
  /// two in a wall's scan is noise, not a place to explore. >= 1.
  int min_cluster_size = 5;
  void validate() const;  // throws InputError naming field, value and rule
};

/// One cluster of frontier cells, in row-major order.
struct Frontier {
  std::vector<Cell> cells;
};

/// The frontier of a map: free cells with an unknown 4-neighbour, in 8-connected clusters of at
/// least `min_cluster_size` cells, ordered by their first cell (row-major).
std::vector<Frontier> findFrontiers(const OccupancyMap& map, const FrontierOptions& options = {});

struct ExploreOptions {
  FrontierOptions frontier;
  /// The BVP's options; unknown cells are always obstacles here (the robot has not seen them),
  /// whatever `problem.unknown` says. Costs and the perturbation apply as for planning.
  ProblemOptions problem;
  SolverOptions solver;
  StreamlineOptions streamline;
  void validate() const;
};

struct Exploration {
  std::vector<Frontier> frontiers;  // the goals of the field, every cell of every cluster
  Problem problem;
  Solution solution;
  StreamlineResult path;  // from the start, ending at the frontier when reached
  /// Where the path ended: the frontier cell nearest its end and the index of its cluster in
  /// `frontiers`; empty when the path did not reach one.
  std::optional<Cell> target;
  std::optional<std::size_t> cluster;
};

/// Solves one field with every frontier cell a goal and descends it from `start` (cells,
/// sub-cell allowed). Throws InputError for bad options, a start outside the map or not on a
/// free cell, and for a map with no frontier (nothing left to explore); hbvp::Error when the
/// solve did not converge (a field that did not converge is never a plan). A start cut off
/// from every frontier gives an unreached path.
Exploration explore(const OccupancyMap& map, GridPoint start, const ExploreOptions& options = {});

}  // namespace hbvp
