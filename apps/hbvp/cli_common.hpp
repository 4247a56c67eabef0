#pragma once
// Shared pieces of the hbvp subcommands: option groups, argument parsing, the solve step and
// JSON conversion. The CLI is a thin layer: every decision of substance lives in the library.
#include <CLI/CLI.hpp>

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hbvp/costs.hpp"
#include "hbvp/field.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"
#include "json/report_json.hpp"

namespace hbvp::cli {

/// Options that say how to read a map and which cells are goals.
struct MapArgs {
  std::string file;
  std::vector<std::string> goals;  // "X,Y" cells
  std::optional<int> goal_value;
  std::string unknown = "obstacle";
  bool costmap = false;    // the map file is a costmap
  std::string costs_file;  // a cost layer over the map
  double cost_weight = ProblemOptions{}.cost_weight;
  InflationOptions inflation;
  void add(CLI::App& app, bool with_goals = true);
};

/// Options of the field computation.
struct SolveArgs {
  std::string method = "hbvp";  // a BVP method, or astar / dijkstra
  double epsilon = 0.0;
  std::string direction = "1,0";
  std::optional<double> tolerance;
  std::string criterion;  // "" = the method's default
  std::optional<int> max_iterations;
  std::optional<int> alpha1, alpha2;
  bool paper = false;
  double time_limit_s = 0.0;
  int threads = 0;  // 0: all hardware threads
  void add(CLI::App& app);
  bool isSearch() const { return method == "astar" || method == "dijkstra"; }
  SolverOptions solverOptions() const;
  PerturbationOptions perturbation() const;
};

struct Loaded {
  OccupancyMap map;
  Problem problem;
};
Loaded load(const MapArgs& map_args, const SolveArgs& solve_args);
/// The problem options the arguments say: unknown cells, the perturbation, the cost weight.
ProblemOptions problemOptions(const MapArgs& map_args, const PerturbationOptions& perturbation);
OccupancyMap loadMapOnly(const MapArgs& map_args);

/// A field from any method. For BVP methods, ln q; for dijkstra/astar, -distance (cells), a
/// descent value with the same orientation (higher is closer to the goal).
struct Computed {
  Field field;
  nlohmann::json solve;  // the "solve" JSON object
  double time_ms = 0.0;
};
/// Throws hbvp::Error (exit 1: "hbvp: error: ...") naming the method, why it stopped and its
/// residuals when `report` did not converge: a field that did not converge is never a plan.
void requireConverged(const SolveReport& report);
/// `solver` (optional): a Solver kept across calls on maps of one size (hbvp scen solves once
/// per goal: the levels are updated around the moved goal instead of rebuilt).
Computed computeField(const Problem& problem, const SolveArgs& args, Solver* solver = nullptr);

/// For output-file options: the file's directory must exist and be writable, and the path
/// must not be a directory. Checked when the arguments are parsed, so that a typo in an output
/// path is a usage error (exit 2) before the solve, not a failure after it.
CLI::Validator outputFile();

Cell parseCell(const std::string& text, const std::string& what);
GridPoint parseGridPoint(const std::string& text, const std::string& what);
/// "X,Y" as the user would type it (%g: 268,190.5).
std::string gridPointText(GridPoint p);
Vec2 parseVec2(const std::string& text, const std::string& what);

using json::cellJson;  // the JSON of the library's reports (src/json/report_json.hpp)
using json::pointJson;
using json::toJson;

/// Progress lines on stderr, only when stderr is a terminal.
/// fn(i, worker) for every i in [0, n), on up to `threads` threads (0: all hardware threads),
/// each i once; `worker` in [0, workerCount(n, threads)) names the thread, for state it keeps
/// across items. The caller keeps results by index, so the output does not depend on the count.
/// An exception is rethrown after every thread has stopped (the one of the lowest i).
void forEachIndex(std::size_t n, int threads, const std::function<void(std::size_t, int)>& fn);
/// The threads forEachIndex runs n items on.
int workerCount(std::size_t n, int threads);

class Progress {
 public:
  explicit Progress(std::string label);
  void update(long done, long total);
  ~Progress();

 private:
  std::string label_;
  bool enabled_;
  long last_percent_ = -1;
};

/// Writes JSON to stdout (pretty, one object).
void printJson(const nlohmann::json& j);

}  // namespace hbvp::cli

namespace hbvp::cli {

/// One planned path with its metrics, from a streamline or (method astar) from A*.
struct PlannedPath {
  GridPoint start;
  std::vector<GridPoint> points;
  bool reached = false;
  std::string reason;
  PathMetrics metrics;
};
/// Throws InputError when the start is outside the map or on an obstacle.
PlannedPath planPath(const Problem& problem, const Field& field, const Grid<double>& clearance,
                     GridPoint start, bool use_astar, std::optional<double> resolution_m);
nlohmann::json toJson(const PlannedPath& path, const OccupancyMap& map, bool with_points = true);

}  // namespace hbvp::cli
