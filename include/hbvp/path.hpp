#pragma once
// Paths on a solved field: streamlines (gradient descent on ln q), path metrics, validity.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/geometry.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"

namespace hbvp {

enum class PathStatus {
  Reached,      // ended within `goal_radius` of a goal cell
  Unreachable,  // the start is cut off from every goal (ln q = -inf there)
  FlatField,    // the gradient vanished (no descent direction)
  Oscillating,  // the path kept revisiting the same place without progress
  StepLimit,    // max_steps used up
};
std::string_view toString(PathStatus s);

/// Step rule (docs/paths.md): RK2 midpoint on the unit ascent direction of ln q, fixed step
/// length; a step that would leave free space is halved up to 3 times, then replaced by the
/// discrete steepest-ascent move between cell centres.
struct StreamlineOptions {
  double step = 0.5;              // cells, RK step length, in (0, 1]
  int max_steps = 200000;         // hard bound on steps; never loops forever
  double goal_radius = 1.0;       // cells: stop within this distance of a goal cell centre
  double flat_tolerance = 1e-12;  // |grad ln q| (1/cell) below this counts as flat
  int stall_window = 200;         // steps without a new best ln q before reporting Oscillating
  void validate() const;          // throws InputError naming field, value and rule
};

struct StreamlineResult {
  std::vector<GridPoint> points;  // cell coordinates, start first; never NaN
  PathStatus status = PathStatus::StepLimit;
  std::string reason;  // human-readable, empty when reached
  bool reached() const { return status == PathStatus::Reached; }
};

/// Gradient descent on p (ascent on ln q) from `start`, sub-cell allowed. Never enters an
/// obstacle cell nor cuts a blocked corner. Throws InputError if start is outside the map or on
/// an obstacle.
StreamlineResult traceStreamline(const Problem& problem, const Field& field, GridPoint start,
                                 const StreamlineOptions& options = {});

/// A cell-unit polyline in world metres (hbvp::toWorld applied to every point).
std::vector<Point> polylineToWorld(const MapGeometry& geometry, int map_height,
                                   std::span<const GridPoint> points);

/// Euclidean distance (cells) from each cell centre to the nearest obstacle cell centre
/// (outside the map counts as obstacle). 0 on obstacles.
Grid<double> clearanceMap(const Problem& problem);

struct PathMetrics {
  double length_cells = 0.0;
  std::optional<double> length_m;  // where the map has a resolution
  double min_clearance_cells = 0.0;
  double mean_clearance_cells = 0.0;
  double turning_rad = 0.0;    // sum of |heading change|
  double max_curvature = 0.0;  // 1/cells
  std::int64_t points = 0;
};
PathMetrics measurePath(std::span<const GridPoint> points, const Grid<double>& clearance,
                        std::optional<double> resolution_m = std::nullopt);

/// Discrete validity (issue: "Paths from every cell"): a free cell is valid when steepest
/// descent over its 8 neighbours (no corner cutting, strictly decreasing potential) reaches a
/// goal. `value` is the descent value: lower is closer to the goal (pass -ln q, or a distance).
struct ValidityReport {
  std::int64_t reachable_cells = 0;  // free cells 4-connected to a goal
  std::int64_t valid_cells = 0;
  double valid_fraction = 1.0;
  std::vector<Cell> invalid_examples;  // up to 20
};
/// `threads`: 0 = all hardware threads; the report is the same for every count.
ValidityReport checkValidity(const Problem& problem, const Grid<double>& value, int threads = 0);
/// Same, on a BVP field (descent value -ln q).
ValidityReport checkValidity(const Problem& problem, const Field& field, int threads = 0);

}  // namespace hbvp
