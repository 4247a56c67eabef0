#pragma once
// Path quality (Sec. IV-B): HBVP streamlines against A*, raw and line-of-sight smoothed, and
// the resolution study of Fig. 3 / Fig. 4 (the same environment at 17, 33, 65 and 129 cells).
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "hbvp/environment.hpp"
#include "hbvp/io/writers.hpp"
#include "hbvp/path.hpp"
#include "paper_methods.hpp"

namespace hbvp::bench {

struct PathRow {
  std::string suite, map;
  int size = 0;
  std::string kind;  // hbvp_paper, hbvp_default, astar; "+los" when smoothed
  std::string status;
  bool reached = false;
  double length_ratio = 0.0;  // length / octile optimum (any-angle paths may go below 1)
  PathMetrics metrics;
};

inline std::vector<GridPoint> toPoints(const std::vector<Cell>& cells) {
  std::vector<GridPoint> p;
  p.reserve(cells.size());
  for (const Cell c : cells) p.push_back(centre(c));
  return p;
}

/// Cells visited by a polyline, consecutive repeats dropped (input to smoothLineOfSight).
inline std::vector<Cell> visitedCells(const std::vector<GridPoint>& points) {
  std::vector<Cell> cells;
  for (const GridPoint p : points) {
    const Cell c = cellOf(p);
    if (cells.empty() || cells.back() != c) cells.push_back(c);
  }
  return cells;
}

/// The polyline with every segment cut into pieces of at most `step` cells.
inline std::vector<GridPoint> densify(const std::vector<GridPoint>& pts, double step = 0.25) {
  std::vector<GridPoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i > 0) {
      const GridPoint a = pts[i - 1], b = pts[i];
      const int k = static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step));
      for (int j = 1; j < k; ++j) {
        const double t = static_cast<double>(j) / k;
        out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
      }
    }
    out.push_back(pts[i]);
  }
  return out;
}

/// measurePath samples clearance at the vertices only; a smoothed path has few vertices and
/// long segments, so clearance is taken on the densified polyline (every 0.25 cell, which
/// also makes the mean an arc-length mean). Length, turning and curvature use the vertices.
inline PathMetrics measure(const std::vector<GridPoint>& pts, const Grid<double>& clearance) {
  PathMetrics m = measurePath(pts, clearance);
  const PathMetrics d = measurePath(densify(pts), clearance);
  m.min_clearance_cells = d.min_clearance_cells;
  m.mean_clearance_cells = d.mean_clearance_cells;
  return m;
}

inline void addRows(std::vector<PathRow>& rows, const PathRow& base,
                    const std::vector<GridPoint>& raw, const std::vector<Cell>& cells,
                    const Problem& pb, const Grid<double>& clearance, double optimal) {
  PathRow r = base;
  r.metrics = measure(raw, clearance);
  r.length_ratio = optimal > 0 ? r.metrics.length_cells / optimal : 0.0;
  rows.push_back(r);
  if (!r.reached) return;
  PathRow s = base;
  s.kind += "+los";
  const std::vector<GridPoint> smooth = smoothLineOfSight(pb, cells);
  s.metrics = measure(smooth, clearance);
  s.length_ratio = optimal > 0 ? s.metrics.length_cells / optimal : 0.0;
  rows.push_back(s);
}

/// HBVP (paper mode and default) streamlines and A* from the longest query's start.
inline std::vector<PathRow> pathQuality(const std::string& suite, const std::string& map, int size,
                                        const Problem& pb, const CaseResult& cr) {
  std::vector<PathRow> rows;
  if (!cr.query.valid) return rows;
  const Grid<double> clearance = clearanceMap(pb);
  const double opt = cr.query.optimal;
  auto stream = [&](const std::optional<Field>& f, const std::string& kind) {
    PathRow base{suite, map, size, kind, "no field", false, 0.0, {}};
    if (!f) return;
    try {
      const StreamlineResult s = traceStreamline(pb, *f, centre(cr.query.start));
      base.status = std::string(toString(s.status));
      base.reached = s.reached();
      addRows(rows, base, s.points, visitedCells(s.points), pb, clearance, opt);
    } catch (const std::exception& e) {
      base.status = e.what();
      rows.push_back(base);
    }
  };
  stream(cr.paper_field, "hbvp_paper");
  stream(cr.default_field, "hbvp_default");
  PathRow a{suite,          map, size, "astar", cr.astar.found ? "found" : "not-found",
            cr.astar.found, 0.0, {}};
  addRows(rows, a, toPoints(cr.astar.cells), cr.astar.cells, pb, clearance, opt);
  return rows;
}

/// One level of the resolution study: its path drawn in finest-level cell units.
struct LevelPath {
  std::string env;
  int size = 0;
  std::string status;
  double length_ratio_to_finest = 0.0;  // level path length / finest path length
  double max_deviation = 0.0;           // cells of the finest level, from the finest level's path
  double solve_ms = 0.0;
  std::string solve_reason;
  double in_obstacle = 0.0;  // fraction of the level path's points inside fine obstacle cells
};

inline double maxDeviation(const std::vector<GridPoint>& a, const std::vector<GridPoint>& b) {
  double worst = 0.0;
  for (const GridPoint p : a) {
    double best = std::numeric_limits<double>::infinity();
    for (const GridPoint q : b) best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
    worst = std::max(worst, best);
  }
  return worst;
}

/// Fig. 3: environment `seed` made at 129 cells and halved to 65, 33, 17 (paper_common.hpp
/// halve()), each solved by the default solver and traced from the same start; one PNG per
/// level. Fig. 4: every level's path scaled onto the 129-cell field, one PNG.
inline std::vector<LevelPath> resolutionStudy(const std::filesystem::path& images,
                                              std::uint64_t seed, double cap_s) {
  EnvironmentOptions eo;
  eo.width = eo.height = 129;
  eo.seed = seed;
  std::vector<OccupancyMap> maps{randomEnvironment(eo)};
  while (maps.size() < 4) maps.push_back(halve(maps.back()));
  const std::string env = "seed" + std::to_string(seed);

  const Problem fine_pb = makeProblem(maps[0], {});
  const LongestQuery q = farthestStart(dijkstraField(fine_pb));
  std::vector<LevelPath> out;
  std::vector<std::vector<GridPoint>> scaled(maps.size());
  Field fine_field;
  for (std::size_t k = 0; k < maps.size(); ++k) {
    const double f = static_cast<double>(1 << k);
    const Problem pb = makeProblem(maps[k], {});
    SolverOptions o;
    o.threads = 1;  // one core (the default is every hardware thread)
    o.time_limit_s = cap_s;
    const auto t0 = Clock::now();
    const Solution s = solve(pb, o);
    LevelPath lp{
        env, pb.width(), "", 0.0, 0.0, msSince(t0), std::string(toString(s.report.reason))};
    const Cell start = nearestReachable(dijkstraField(pb), {q.start.x / f, q.start.y / f});
    const StreamlineResult sl = traceStreamline(pb, s.field, centre(start));
    lp.status = std::string(toString(sl.status));
    for (const GridPoint p : sl.points) scaled[k].push_back({p.x * f, p.y * f});
    io::RenderOptions ro;
    ro.scale = std::max(1, 516 / pb.width());
    const io::RenderPath rp{sl.points, 0xffffff};
    io::writeFieldPng(
        images / ("path_quality_fig3_" + env + "_" + std::to_string(pb.width()) + ".png"), pb,
        s.field, {&rp, 1}, ro);
    if (k == 0) fine_field = s.field;
    out.push_back(lp);
  }
  const double fine_len = measurePath(scaled[0], clearanceMap(fine_pb)).length_cells;
  const Grid<double> fine_clear = clearanceMap(fine_pb);
  for (std::size_t k = 0; k < maps.size(); ++k) {
    out[k].length_ratio_to_finest =
        fine_len > 0 ? measurePath(scaled[k], fine_clear).length_cells / fine_len : 0.0;
    out[k].max_deviation = maxDeviation(scaled[k], scaled[0]);
    int inside = 0;
    for (const GridPoint p : scaled[k]) inside += fine_pb.at(cellOf(p)) == Node::Obstacle;
    out[k].in_obstacle = scaled[k].empty() ? 0.0 : static_cast<double>(inside) / scaled[k].size();
  }
  // Colours as Fig. 4 (coarse to fine); black is taken by obstacles, so the finest is white.
  const std::uint32_t colours[4] = {0xffffff, 0x3399ff, 0x00dd00, 0xff8800};
  std::vector<io::RenderPath> paths;
  for (std::size_t k = maps.size(); k-- > 0;) paths.push_back({scaled[k], colours[k]});
  io::RenderOptions ro;
  ro.scale = 4;
  io::writeFieldPng(images / ("path_quality_fig4_" + env + ".png"), fine_pb, fine_field, paths, ro);
  return out;
}

}  // namespace hbvp::bench
