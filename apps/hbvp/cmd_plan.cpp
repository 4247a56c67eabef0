// hbvp plan MAP: solve the field once, extract a path from every --start, write outputs.
#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hbvp/anytime.hpp"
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
  bool anytime = false;
  double speed = 1.0;  // cells per ms, for --anytime
};

// Segment colours per level for --anytime (level 0, the finest, first), as in Fig. 4.
constexpr std::uint32_t kLevelColours[] = {0xffffff, 0x3080ff, 0x30ff30,
                                           0xffa000, 0xff30ff, 0x00e0ff};

double polylineLength(const std::vector<GridPoint>& pts) {
  double len = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    len += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
  return len;
}

// Distinct colours for paths, cycling.

nlohmann::json stitchedJson(const StitchedPath& sp, const PlannedPath& finest,
                            const Grid<double>& clearance, std::optional<double> res) {
  const PathMetrics m = measurePath(sp.points(), clearance, res);
  nlohmann::json segs = nlohmann::json::array();
  for (const PathSegment& seg : sp.segments) {
    nlohmann::json pts = nlohmann::json::array();
    for (GridPoint q : seg.points) pts.push_back(pointJson(q));
    segs.push_back({{"level", seg.level},
                    {"start_ms", seg.start_ms},
                    {"end_ms", seg.end_ms},
                    {"length_cells", polylineLength(seg.points)},
                    {"points", std::move(pts)}});
  }
  const double finest_len = finest.metrics.length_cells;
  return {{"reached", sp.reached},
          {"reason", sp.reason},
          {"length_cells", m.length_cells},
          {"min_clearance_cells", m.min_clearance_cells},
          {"mean_clearance_cells", m.mean_clearance_cells},
          {"turning_rad", m.turning_rad},
          {"length_ratio_to_finest", finest_len > 0 ? m.length_cells / finest_len : 1.0},
          {"segments", std::move(segs)}};
}

int runPlan(const PlanArgs& a) {
  std::vector<GridPoint> starts;
  for (const std::string& s : a.starts) starts.push_back(parseGridPoint(s, "--start"));
  const Loaded in = load(a.map, a.solve);
  // Reject bad starts before the (possibly long) solve.
  for (GridPoint s : starts) {
    const Cell c = cellOf(s);
    const std::string where = "--start " + gridPointText(s);
    if (!in.problem.nodes.contains(c)) throw InputError(where + " is outside the map");
    if (in.problem.nodes[c] == Node::Obstacle) throw InputError(where + " is on an obstacle");
  }
  if (a.anytime && a.solve.isSearch()) {
    throw InputError("--anytime needs a BVP method (hbvp, sor, gs, gs-rb, loggs)");
  }
  StitchOptions stitch;
  stitch.speed = a.speed;
  if (a.anytime) stitch.validate();
  Computed computed;
  std::vector<LevelField> levels;
  if (a.anytime) {
    AnytimeOptions ao;
    ao.solver = a.solve.solverOptions();
    levels = solveAnytime(in.problem, ao);
    requireConverged(levels.back().report);  // the finest level's field is the plan
    computed.field = levels.back().field;
    computed.solve = toJson(levels.back().report);
    computed.time_ms = levels.back().ready_ms;
  } else {
    computed = computeField(in.problem, a.solve);
  }
  // Path metrics only: an exact distance transform of the map (about 20 ms on 1.7 M cells).
  const Grid<double> clearance = starts.empty() ? Grid<double>{} : clearanceMap(in.problem);
  const std::optional<double> res =
      in.map.geometry ? std::optional<double>(in.map.geometry->resolution) : std::nullopt;
  // The starts are independent: one per thread, kept in their order.
  std::vector<PlannedPath> paths(starts.size());
  forEachIndex(starts.size(), a.solve.threads, [&](std::size_t i, int) {
    paths[i] =
        planPath(in.problem, computed.field, clearance, starts[i], a.solve.method == "astar", res);
  });
  std::vector<StitchedPath> stitched;
  for (GridPoint s : starts) {
    if (a.anytime) stitched.push_back(stitchPath(levels, s, stitch));
  }

  if (!a.field_out.empty()) io::writeNpy(a.field_out, computed.field.log_q);
  if (!a.png_out.empty()) {
    std::vector<io::RenderPath> drawn;
    if (a.anytime) {
      for (const StitchedPath& sp : stitched) {
        for (const PathSegment& seg : sp.segments) {
          const std::size_t c = static_cast<std::size_t>(seg.level) % std::size(kLevelColours);
          drawn.push_back({seg.points, kLevelColours[c]});
        }
      }
    } else {
      for (std::size_t i = 0; i < paths.size(); ++i) {
        drawn.push_back({paths[i].points, io::pathColour(i)});
      }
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
  for (const StitchedPath& sp : stitched) all_reached = all_reached && sp.reached;
  if (a.json) {
    nlohmann::json j = {
        {"map", {{"file", a.map.file}, {"width", in.map.width()}, {"height", in.map.height()}}},
        {"solve", computed.solve}};
    nlohmann::json jp = nlohmann::json::array();
    for (std::size_t i = 0; i < paths.size(); ++i) {
      nlohmann::json pj = toJson(paths[i], in.map);
      if (a.anytime) pj["stitched"] = stitchedJson(stitched[i], paths[i], clearance, res);
      jp.push_back(std::move(pj));
    }
    j["paths"] = std::move(jp);
    if (a.anytime) {
      nlohmann::json lj = nlohmann::json::array();
      for (const LevelField& L : levels) {
        lj.push_back({{"level", L.level},
                      {"width", L.problem.width()},
                      {"height", L.problem.height()},
                      {"ready_ms", L.ready_ms},
                      {"converged", L.report.converged()}});
      }
      j["levels"] = std::move(lj);
      j["anytime"] = {{"coarsest_ready_ms", levels.front().ready_ms},
                      {"finest_ready_ms", levels.back().ready_ms},
                      {"speed_cells_per_ms", a.speed}};
    }
    printJson(j);
  } else {
    const nlohmann::json& s = computed.solve;
    std::printf("map %s: %d x %d cells\n", a.map.file.c_str(), in.map.width(), in.map.height());
    std::printf("solve: %s, %d levels, %d iterations, residual %.3g, %.2f ms, %s\n",
                s["method"].get<std::string>().c_str(), s["levels"].get<int>(),
                s["iterations"].get<int>(), s["residual"].get<double>(), computed.time_ms,
                s["reason"].get<std::string>().c_str());
    if (a.solve.method == "hbvp" && !a.solve.paper && s.contains("path")) {
      const std::string path_name = s["path"].get<std::string>();
      const char* path = path_name.c_str();
      const long long local = s.value("local_relaxations", 0LL);
      if (local > 0) {
        std::printf("solve path: %s, its last cells relaxed one by one (%lld updates)\n", path,
                    local);
      } else {
        std::printf("solve path: %s\n", path);
      }
    }
    if (const std::string note = s.value("note", std::string()); !note.empty()) {
      std::printf("note: %s\n", note.c_str());
    }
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
    if (a.anytime) {
      std::printf("anytime: %zu levels, coarsest %dx%d ready at %.2f ms, finest at %.2f ms\n",
                  levels.size(), levels.front().problem.width(), levels.front().problem.height(),
                  levels.front().ready_ms, levels.back().ready_ms);
      for (std::size_t i = 0; i < stitched.size(); ++i) {
        std::printf("stitched path from (%g, %g): %s, %.1f cells in %zu segments (finest %.1f)\n",
                    paths[i].start.x, paths[i].start.y,
                    stitched[i].reached ? "reached" : stitched[i].reason.c_str(),
                    polylineLength(stitched[i].points()), stitched[i].segments.size(),
                    paths[i].metrics.length_cells);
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
  cmd->add_option("--field", args->field_out, "Write ln q as float64 .npy, shape (height, width)")
      ->check(outputFile());
  cmd->add_option("--png", args->png_out, "Write a PNG of the field with the paths")
      ->check(outputFile());
  cmd->add_option("--csv", args->csv_out, "Write the paths as CSV")->check(outputFile());
  cmd->add_flag("--arrows", args->arrows, "Draw descent arrows in the PNG");
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->add_flag("--anytime", args->anytime,
                "Solve coarse-to-fine and stitch each path from the levels as they become ready");
  cmd->add_option("--speed", args->speed, "Simulated robot speed for --anytime, cells per ms")
      ->capture_default_str();
  cmd->callback([args, &run] { run = [args] { return runPlan(*args); }; });
}

}  // namespace hbvp::cli
