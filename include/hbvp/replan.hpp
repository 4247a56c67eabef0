#pragma once
// Replanning when the map changes (paper, Section IV-A: "any changes in the environment can be
// mapped into the grids and the potential field is quickly recomputed"): edit cells, then
// re-solve warm-started from the current field, to the same stopping rule as a cold solve.
#include <chrono>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hbvp/occupancy_map.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"

namespace hbvp {

enum class EditKind {
  Free,      // the cells become free (and stop being goals)
  Obstacle,  // the cells become obstacles (and stop being goals)
  Unknown,   // the cells become unknown (planned by the UnknownPolicy; stop being goals)
  Goal,      // the cells become free goal cells
};
std::string_view toString(EditKind k);

/// Sets every cell of the inclusive rectangle [min, max] (cells) to `kind`.
struct CellEdit {
  EditKind kind = EditKind::Obstacle;
  Cell min;
  Cell max;
};

struct ReplanReport {
  std::int64_t cells_changed = 0;  // cells whose BVP node type changed
  bool warm = false;               // re-solved from the previous field
  SolveReport solve;
  double time_ms = 0.0;  // wall time of the step: edits, problem update, re-solve
};

/// Holds a map, its goals and the current field; one field serves every start.
class Replanner {
 public:
  /// Solves the initial map cold. `goals` empty: the map's own goal cells.
  Replanner(OccupancyMap map, std::span<const Cell> goals, ProblemOptions problem_options = {},
            SolverOptions solver_options = {});

  const OccupancyMap& map() const { return map_; }
  const std::vector<Cell>& goals() const { return goals_; }
  const Problem& problem() const { return problem_; }
  const Field& field() const { return solution_.field; }
  const SolveReport& lastReport() const { return solution_.report; }

  /// Applies one step of edits, then re-solves warm. All edits are checked first: on an
  /// InputError (an edit outside the map, min > max, no goal left) nothing changes.
  ReplanReport apply(std::span<const CellEdit> edits);
  /// Replaces the goal cells (a moving goal) and re-solves warm.
  ReplanReport moveGoals(std::span<const Cell> goals);

  /// The streamline from `start` on the current field.
  StreamlineResult path(GridPoint start, const StreamlineOptions& options = {}) const;

 private:
  ReplanReport resolve(const Problem& next, std::vector<Cell> next_goals, OccupancyMap next_map,
                       std::chrono::steady_clock::time_point t0);

  OccupancyMap map_;
  std::vector<Cell> goals_;
  ProblemOptions problem_options_;
  Solver solver_;  // keeps its levels between steps
  Problem problem_;
  Solution solution_;
};

}  // namespace hbvp
