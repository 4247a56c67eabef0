// hbvp explore MAP --start X,Y: one field whose goals are the frontier (free cells next to
// unknown ones), and the path it leads from the start to the frontier.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hbvp/error.hpp"
#include "hbvp/explore.hpp"
#include "hbvp/io/writers.hpp"

namespace hbvp::cli {
namespace {

struct ExploreArgs {
  MapArgs map;
  SolveArgs solve;
  std::string start;
  int min_cluster = FrontierOptions{}.min_cluster_size;
  std::string png_out;
  bool json = false;
};

int runExplore(const ExploreArgs& a) {
  const GridPoint start = parseGridPoint(a.start, "--start");
  if (a.solve.isSearch()) {
    throw InputError("explore needs a BVP method (hbvp, sor, gs, gs-rb, loggs)");
  }
  if (a.map.unknown != "obstacle") {
    throw InputError("--unknown " + a.map.unknown +
                     ": explore plans unknown cells as obstacles (they are what it explores)");
  }
  ExploreOptions eo;
  eo.frontier.min_cluster_size = a.min_cluster;
  eo.problem = problemOptions(a.map, a.solve.perturbation());
  eo.solver = a.solve.solverOptions();
  eo.validate();  // option errors before the map is read
  const OccupancyMap map = loadMapOnly(a.map);
  const Exploration e = explore(map, start, eo);

  const Grid<double> clearance = clearanceMap(e.problem);
  const std::optional<double> res =
      map.geometry ? std::optional<double>(map.geometry->resolution) : std::nullopt;
  PlannedPath path;
  path.start = start;
  path.points = e.path.points;
  path.reached = e.path.reached();
  path.reason = e.path.reason;
  path.metrics = measurePath(path.points, clearance, res);
  std::size_t frontier_cells = 0;
  for (const Frontier& f : e.frontiers) frontier_cells += f.cells.size();

  if (!a.png_out.empty()) {
    const std::vector<io::RenderPath> drawn{{path.points, io::pathColour(0)}};
    io::writeFieldPng(a.png_out, map, e.problem, e.solution.field, drawn);
  }
  if (a.json) {
    nlohmann::json j = {
        {"map", {{"file", a.map.file}, {"width", map.width()}, {"height", map.height()}}},
        {"solve", toJson(e.solution.report)},
        {"paths", nlohmann::json::array({toJson(path, map)})},
        {"clusters", e.frontiers.size()},
        {"frontier_cells", frontier_cells}};
    if (e.target) {
      j["frontier"] = json::cellJson(*e.target);
      j["cluster_size"] = e.frontiers[*e.cluster].cells.size();
    } else {
      j["frontier"] = nullptr;
      j["cluster_size"] = 0;
    }
    printJson(j);
  } else {
    std::printf("map %s: %d x %d cells, %zu frontier clusters (%zu cells)\n", a.map.file.c_str(),
                map.width(), map.height(), e.frontiers.size(), frontier_cells);
    std::printf("solve: %s\n", e.solution.report.brief().c_str());
    if (e.target) {
      std::printf(
          "path from (%g, %g): reached the frontier at (%d, %d), a cluster of %zu cells, "
          "%.1f cells long\n",
          start.x, start.y, e.target->x, e.target->y, e.frontiers[*e.cluster].cells.size(),
          path.metrics.length_cells);
    } else {
      std::printf("path from (%g, %g): NOT reached: %s\n", start.x, start.y, path.reason.c_str());
    }
    if (!a.png_out.empty()) std::printf("wrote %s\n", a.png_out.c_str());
  }
  return e.target ? 0 : 1;
}

}  // namespace

void addExploreCommand(CLI::App& parent, Action& run) {
  auto args = std::make_shared<ExploreArgs>();
  CLI::App* cmd = parent.add_subcommand(
      "explore", "Lead the robot from its start to the nearest frontier of unknown space");
  args->map.add(*cmd, false);
  args->solve.add(*cmd);
  cmd->add_option("--start", args->start, "Start X,Y in cells, sub-cell allowed")->required();
  cmd->add_option("--min-frontier", args->min_cluster,
                  "Frontier clusters (8-connected) of fewer cells are left out")
      ->capture_default_str();
  cmd->add_option("--png", args->png_out, "Write a PNG of the field with the path")
      ->check(outputFile());
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->callback([args, &run] { run = [args] { return runExplore(*args); }; });
}

}  // namespace hbvp::cli
