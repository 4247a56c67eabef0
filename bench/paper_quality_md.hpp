#pragma once
// The path-quality section of docs/benchmarks.md (Sec. IV-B, Fig. 3 and Fig. 4).
#include <ostream>
#include <string>
#include <vector>

#include "paper_format.hpp"
#include "paper_report_data.hpp"

namespace hbvp::bench {

inline const std::vector<std::string>& pathKinds() {
  static const std::vector<std::string> k = {"hbvp_paper",       "hbvp_paper+los", "hbvp_default",
                                             "hbvp_default+los", "astar",          "astar+los"};
  return k;
}

/// One table row: medians over the reached paths of a group.
inline void pathRow(std::ostream& o, const std::string& label, const std::vector<PathRow>& rows,
                    const std::string& kind, bool raw_kind) {
  std::vector<double> len, minc, meanc, turn;
  int total = 0, reached = 0;
  std::string status;
  for (const PathRow& r : rows) {
    if (r.kind != kind) continue;
    ++total;
    if (!r.reached) {
      if (status.empty()) status = r.status;
      continue;
    }
    ++reached;
    len.push_back(r.length_ratio);
    minc.push_back(r.metrics.min_clearance_cells);
    meanc.push_back(r.metrics.mean_clearance_cells);
    turn.push_back(r.metrics.turning_rad);
  }
  if (total == 0) return;
  o << "| " << label << " | " << kind << " | "
    << (raw_kind ? std::to_string(reached) + "/" + std::to_string(total) : std::string("")) << " | "
    << (reached ? fmt("%.3f", median(len)) : "") << " | "
    << (reached ? fmt("%.2f", median(minc)) : "") << " | "
    << (reached ? fmt("%.2f", median(meanc)) : "") << " | "
    << (reached ? fmt("%.2f", median(turn)) : "") << " | " << (status.empty() ? "" : status)
    << " |\n";
}

inline void writePathQualityMd(std::ostream& o, const Report& r) {
  o << "## Path quality (Sec. IV-B)\n\n"
    << "From the start of the longest A* query of each map (above), to the goal:\n"
    << "- `hbvp_paper`, `hbvp_default`: streamlines (`hbvp::traceStreamline`, RK2, step 0.5 "
       "cell) on the field of HBVP in paper mode and of the default solver; `astar`: the A* cell "
       "path; `+los`: the same path after `hbvp::smoothLineOfSight` (streamlines: on the cells "
       "they visit).\n"
    << "- length / optimal: optimal = the octile shortest length (Dijkstra / scen file); "
       "any-angle paths (streamlines, smoothed) can be shorter than the octile optimum, so "
       "values below 1 are expected. Clearance: distance (cells) from path points to the nearest "
       "obstacle cell centre (`hbvp::clearanceMap`, sampled bilinearly), min and mean along "
       "the path resampled every 0.25 cell. "
       "Turning: sum of |heading change| (rad). Paper-like rows: medians over the reached paths "
       "of the environments of a size.\n\n"
    << "| map | path | reached | length / optimal | min clearance | mean clearance | turning "
       "(rad) | first failure |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (int n : r.sizes) {
    std::vector<PathRow> rows;
    for (const PathRow& p : r.paths)
      if (p.suite == "paper" && p.size == n) rows.push_back(p);
    if (rows.empty()) continue;
    for (const std::string& k : pathKinds())
      pathRow(o, std::to_string(n) + "² (x" + std::to_string(r.envs) + ")", rows, k,
              k.find('+') == std::string::npos);
  }
  for (const MapInfo& mi : r.maps) {
    std::vector<PathRow> rows;
    for (const PathRow& p : r.paths)
      if (p.suite == "map" && p.map == mi.name) rows.push_back(p);
    for (const std::string& k : pathKinds())
      pathRow(o, mi.name, rows, k, k.find('+') == std::string::npos);
  }

  o << "\n## Resolution study (Fig. 3 and Fig. 4)\n\n"
    << "Three environments (seeds 1, 2, 3) made at 129 x 129 cells and halved to 65, 33 and "
       "17: a coarse cell sits on fine cell 2i and is an obstacle when most of the fine cells "
       "of its 3 x 3 footprint are (majority vote); the goal moves to its coarse cell. Each level "
       "is solved on its own with "
       "the default solver and traced from the cell nearest the (scaled) start of the longest "
       "query. The solver has no per-level observer yet, so these downsampled maps stand in for "
       "the levels of the hierarchy. Length and deviation are in cells of the 129-cell map; "
       "deviation = the largest distance from a point of the level's path to the finest path; "
       "in fine obstacles: the share of the level path's points that fall in obstacle cells of "
       "the 129-cell map (a coarse map cannot see small gaps and thin blocks).\n\n"
    << "| environment | level | solve | solve ms | path | length / finest | max deviation "
       "(cells) | in fine obstacles |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const LevelPath& l : r.levels) {
    o << "| " << l.env << " | " << l.size << "² | " << l.solve_reason << " | " << ms(l.solve_ms)
      << " | " << l.status << " | " << fmt("%.3f", l.length_ratio_to_finest) << " | "
      << fmt("%.1f", l.max_deviation) << " | " << pct(100.0 * l.in_obstacle) << " |\n";
  }
  o << "\nFig. 3 (rows: environments; columns: 17, 33, 65, 129 cells; white: the streamline):\n\n";
  for (const std::string env : {"seed1", "seed2", "seed3"}) {
    for (int n : {17, 33, 65, 129}) {
      o << "![" << env << " " << n << "](images/path_quality_fig3_" << env << "_" << n << ".png) ";
    }
    o << "\n\n";
  }
  o << "Fig. 4 (the paths of the 17 (orange), 33 (green), 65 (blue) and 129 (white) cell "
       "levels on the 129-cell field):\n\n";
  for (const std::string env : {"seed1", "seed2", "seed3"})
    o << "![" << env << "](images/path_quality_fig4_" << env << ".png) ";
  o << "\n";
}

}  // namespace hbvp::bench
