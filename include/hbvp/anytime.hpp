#pragma once
// Anytime coarse-to-fine planning (paper, Sections III-IV and Fig. 4): the map is solved on a
// pyramid of grids, coarsest first; each level's field is handed to an observer as soon as it
// is ready, and a robot can follow the finest ready field while finer ones converge.
#include <functional>
#include <string>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"

namespace hbvp {

struct AnytimeOptions {
  int levels = 0;         // grids in the pyramid, finest included; 0 = until a side <= min_side
  int min_side = 16;      // cells: the coarsest grid's shorter side stays above this
  SolverOptions solver;   // used on every level
  void validate() const;  // throws InputError naming field, value and rule
};

/// One level of the pyramid, ready to plan on.
struct LevelField {
  int level = 0;    // 0 = the map itself; level k has cells 2^k fine cells wide
  int scale = 1;    // 2^level: fine cells per coarse cell side
  Problem problem;  // this level's problem, in its own cells
  Field field;      // this level's solved field
  SolveReport report;
  double ready_ms = 0.0;  // since solveAnytime started
};

using LevelObserver = std::function<void(const LevelField&)>;

/// The coarse problem whose cell (X, Y) covers fine cells [f X, f X + f) x [f Y, f Y + f).
/// Conservative, so that a coarse path is collision-free on the fine map: a coarse cell is an
/// obstacle if any fine cell under it is an obstacle or outside the map; a goal if it is not
/// an obstacle and any fine cell under it is a goal. Keeps eps and v (a per-cell v is sampled
/// at each block's first cell).
Problem coarsenProblem(const Problem& fine, int factor);

/// Fine cell coordinates <-> level coordinates (cell centres map to cell centres).
GridPoint toLevel(GridPoint fine, int scale);
GridPoint fromLevel(GridPoint coarse, int scale);

/// Solves the pyramid coarsest first, calling `observer` with each level as it becomes ready.
/// Returns the levels coarsest first; the last is the map itself.
std::vector<LevelField> solveAnytime(const Problem& fine, const AnytimeOptions& options = {},
                                     const LevelObserver& observer = {});

struct StitchOptions {
  double speed = 1.0;  // cells per ms: how far the simulated robot moves while levels converge
  StreamlineOptions streamline;
  void validate() const;
};

/// A piece of the robot's path followed on one level's field.
struct PathSegment {
  int level = 0;
  double start_ms = 0.0;
  double end_ms = 0.0;
  std::vector<GridPoint> points;  // fine cell coordinates
};

struct StitchedPath {
  std::vector<PathSegment> segments;  // in the order the robot follows them
  bool reached = false;
  std::string reason;  // why not reached, else empty
  /// All segments joined into one polyline (fine cell coordinates).
  std::vector<GridPoint> points() const;
};

/// The path of a robot that starts at `start` (fine cells) when the first level whose field
/// covers it is ready, follows the finest ready level's streamline at `speed`, and switches to
/// each finer level at the position it has reached when that level becomes ready. Coarse
/// segments stop at a coarse goal cell; the robot finishes on a finer level. Throws InputError
/// for a start outside the map or on an obstacle.
StitchedPath stitchPath(const std::vector<LevelField>& levels, GridPoint start,
                        const StitchOptions& options = {});

}  // namespace hbvp
