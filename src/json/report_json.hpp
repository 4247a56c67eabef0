#pragma once
// The library's reports as JSON, for the thin layers on top (the CLI and the Python bindings),
// so that both give the same objects: `hbvp plan --json`'s "solve" is Python's
// Solution.report.to_dict(). Internal to the build: not installed.
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "hbvp/geometry.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/path.hpp"
#include "hbvp/solve_report.hpp"

namespace hbvp::json {

/// The "solve" object: method, path, attempts, residuals, times, threads, box, per level.
nlohmann::json toJson(const SolveReport& report);
/// The figures of `hbvp check`: reachable_cells, valid_cells, valid_fraction and
/// invalid_examples (as [x, y] cells).
nlohmann::json toJson(const ValidityReport& report);
/// One planned path as `hbvp plan --json` prints it: start, reached, reason, the metrics, and
/// with `with_points` its points ([x, y] cells, and world_points where the map has geometry).
nlohmann::json pathJson(GridPoint start, std::span<const GridPoint> points, bool reached,
                        const std::string& reason, const PathMetrics& metrics,
                        const OccupancyMap& map, bool with_points = true);
nlohmann::json cellJson(Cell c);        // [x, y]
nlohmann::json pointJson(GridPoint p);  // [x, y]

}  // namespace hbvp::json
