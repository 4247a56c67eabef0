// hbvp plan MAP: solve the field once, extract a path from every --start, write outputs.
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/writers.hpp"

namespace hbvp::cli {
namespace {

struct PlanArgs {
  MapArgs map;
  SolveArgs solve;
  std::vector<std::string> starts;
  std::string field_out, png_out, csv_out;
  bool arrows = false;
  bool json = false;
};

// Distinct colours for paths, cycling.
constexpr std::uint32_t kPathColours[] = {0xff3030, 0xffffff, 0x30ff30, 0xffa000, 0x00e0ff};

int runPlan(const PlanArgs& a) {
  std::vector<GridPoint> starts;
  for (const std::string& s : a.starts) starts.push_back(parseGridPoint(s, "--start"));
  const Loaded in = load(a.map, a.solve);
  // Reject bad starts before the (possibly long) solve.
  for (GridPoint s : starts) {
    const Cell c = cellOf(s);
    const std::string where = "--start " + std::to_string(s.x) + "," + std::to_string(s.y);
    if (!in.problem.nodes.contains(c)) throw InputError(where + " is outside the map");
    if (in.problem.nodes[c] == Node::Obstacle) throw InputError(where + " is on an obstacle");
  }
  const Computed computed = computeField(in.problem, a.solve);
  const Grid<double> clearance = clearanceMap(in.problem);
  const std::optional<double> res =
      in.map.geometry ? std::optional<double>(in.map.geometry->resolution) : std::nullopt;
  std::vector<PlannedPath> paths;
  for (GridPoint s : starts) {
    paths.push_back(
        planPath(in.problem, computed.field, clearance, s, a.solve.method == "astar", res));
  }

  if (!a.field_out.empty()) io::writeNpy(a.field_out, computed.field.log_q);
  if (!a.png_out.empty()) {
    std::vector<io::RenderPath> drawn;
    for (std::size_t i = 0; i < paths.size(); ++i) {
      drawn.push_back({paths[i].points, kPathColours[i % std::size(kPathColours)]});
    }
    io::RenderOptions ro;
    ro.arrows = a.arrows;
    io::writeFieldPng(a.png_out, in.map, in.problem, computed.field, drawn, ro);
  }
  if (!a.csv_out.empty()) {
    std::vector<std::vector<GridPoint>> polylines;
    for (const PlannedPath& p : paths) polylines.push_back(p.points);
    io::writePathsCsv(a.csv_out, polylines, in.map.geometry, in.map.height());
  }

  bool all_reached = true;
  for (const PlannedPath& p : paths) all_reached = all_reached && p.reached;
  if (a.json) {
    nlohmann::json j = {
        {"map", {{"file", a.map.file}, {"width", in.map.width()}, {"height", in.map.height()}}},
        {"solve", computed.solve}};
    nlohmann::json jp = nlohmann::json::array();
    for (const PlannedPath& p : paths) jp.push_back(toJson(p, in.map));
    j["paths"] = std::move(jp);
    printJson(j);
  } else {
    const nlohmann::json& s = computed.solve;
    std::printf("map %s: %d x %d cells\n", a.map.file.c_str(), in.map.width(), in.map.height());
    std::printf("solve: %s, %d levels, %d iterations, residual %.3g, %.2f ms, %s\n",
                s["method"].get<std::string>().c_str(), s["levels"].get<int>(),
                s["iterations"].get<int>(), s["residual"].get<double>(), computed.time_ms,
                s["reason"].get<std::string>().c_str());
    for (const PlannedPath& p : paths) {
      if (p.reached) {
        std::printf(
            "path from (%g, %g): reached, %.1f cells, min clearance %.2f cells, "
            "turning %.2f rad\n",
            p.start.x, p.start.y, p.metrics.length_cells, p.metrics.min_clearance_cells,
            p.metrics.turning_rad);
      } else {
        std::printf("path from (%g, %g): NOT reached: %s\n", p.start.x, p.start.y,
                    p.reason.c_str());
      }
    }
    for (const std::string* f : {&a.field_out, &a.png_out, &a.csv_out}) {
      if (!f->empty()) std::printf("wrote %s\n", f->c_str());
    }
  }
  return all_reached ? 0 : 1;
}

}  // namespace

void addPlanCommand(CLI::App& parent, Action& run) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = parent.add_subcommand(
      "plan", "Solve the potential field and extract paths from the given starts");
  args->map.add(*cmd);
  args->solve.add(*cmd);
  cmd->add_option("--start", args->starts, "Start X,Y in cells, sub-cell allowed (repeatable)");
  cmd->add_option("--field", args->field_out, "Write ln q as float64 .npy, shape (height, width)");
  cmd->add_option("--png", args->png_out, "Write a PNG of the field with the paths");
  cmd->add_option("--csv", args->csv_out, "Write the paths as CSV");
  cmd->add_flag("--arrows", args->arrows, "Draw descent arrows in the PNG");
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->callback([args, &run] { run = [args] { return runPlan(*args); }; });
}

}  // namespace hbvp::cli
