#pragma once
// What the binding files share: the objects Python holds (a solved field with its problem, a
// path) and the conversions between numpy's (row, col) and the library's (x, y) = (col, row).
// Input is checked and converted to these dtypes in hbvp/__init__.py; here it is trusted.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solve_options.hpp"
#include "hbvp/solve_report.hpp"

namespace hbvp::python {

namespace py = pybind11;

/// uint8 (H, W), C order: 0 free, 1 obstacle (what hbvp/__init__.py makes of any input).
using OccupancyArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
/// uint8 (H, W), C order: nav2's cost values (hbvp/costs.hpp).
using CostArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
/// int64 (K, 2): (row, col) cells.
using CellArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
/// float64 (N, 2): (row, col) points in cells.
using PointArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A map as read or as given by an array, and how its unknown cells are planned; Python's Map.
struct MapData {
  OccupancyMap map;
  UnknownPolicy unknown = UnknownPolicy::Obstacle;
};
using MapPtr = std::shared_ptr<MapData>;  // never changed once made (pybind11 holds no const)

/// The goal cells of a solve: `cells` (row, col), or the map's own goals when there are none.
/// Throws InputError, in (row, col) terms, for a goal outside the map or inside an obstacle (or
/// an unknown cell planned as one).
std::vector<Cell> goalCells(const MapData& map, const CellArray& cells);

/// A solved field and what it was solved on; Python's Solution. The field's numpy array is a
/// view of `field`'s buffer that keeps this object alive: no copy.
struct SolutionData {
  Problem problem;
  Field field;
  SolveReport report;
  MapPtr map;             // what it was solved on (unknown cells, geometry); may be null
  int level = 0;          // anytime: the pyramid level (0 = the map itself)
  int scale = 1;          // anytime: fine cells per cell side
  double ready_ms = 0.0;  // anytime: since the solve began; else the solve's time

  /// Clearance of every cell (path metrics), computed on first use.
  const Grid<double>& clearance();

 private:
  std::once_flag clearance_once_;
  Grid<double> clearance_;
};
using SolutionPtr = std::shared_ptr<SolutionData>;

/// A path in cells with its metrics; Python's Path.
struct PathData {
  std::vector<GridPoint> points;
  bool reached = false;
  std::string status;  // "reached", "unreachable", ..., or "start-on-obstacle"
  std::string reason;  // why not reached, else empty
  PathMetrics metrics;
  std::int64_t expanded = -1;  // A*: nodes expanded; -1 for streamlines
  double cost = -1.0;          // A*: what it minimised (SearchResult::cost); -1 for streamlines
};

MapPtr mapFrom(const OccupancyArray& occupancy);
std::vector<Cell> cellsFrom(const CellArray& cells);
GridPoint pointFrom(const std::pair<double, double>& row_col);
py::array_t<double> pointsArray(const std::vector<GridPoint>& points);
py::array_t<std::int64_t> cellsArray(const std::vector<Cell>& cells);
/// A copy of a grid as an (H, W) array.
template <class T>
py::array_t<T> gridArray(const Grid<T>& grid) {
  py::array_t<T> out({grid.height(), grid.width()});
  std::copy(grid.values().begin(), grid.values().end(), out.mutable_data());
  return out;
}
/// The grid's buffer handed to numpy without a copy: the array owns it.
py::array_t<double> adoptGrid(Grid<double>&& grid);

/// For SolverOptions::interrupt: polls Python's signal handlers (Ctrl-C) at most every 20 ms,
/// taking the GIL only to do so. A KeyboardInterrupt stays set for rethrow().
std::function<bool()> signalPoll();
/// After a solve with signalPoll(): raises the pending Python error (KeyboardInterrupt) if
/// the solve was interrupted.
void rethrowIfInterrupted(const SolveReport& report);

/// The field and report as Python objects (module registration, one per binding file).
void bindMaps(py::module_& m);
void bindSolve(py::module_& m);
void bindPaths(py::module_& m);
void bindReplan(py::module_& m);
void bindExplore(py::module_& m);

/// The problem of a solve on `map`: its unknown policy, the drift eps v (v as (d_row, d_col))
/// and the cost weight W (ProblemOptions::cost_weight).
ProblemOptions problemOptions(const MapData& map, double epsilon,
                              std::pair<double, double> direction_rc, double cost_weight);
/// SolverOptions from the Python arguments, validated, with Ctrl-C polled (signalPoll).
SolverOptions solverOptions(const std::string& method, bool paper, std::optional<double> tolerance,
                            std::optional<double> time_limit, std::optional<int> threads,
                            std::optional<int> max_iterations);

/// Traces the streamline from `start` on `s` (no GIL needed): a start on an obstacle gives an
/// unreached path with the reason; outside the map, InputError.
PathData tracePath(SolutionData& s, GridPoint start, double step);

}  // namespace hbvp::python
