// The path-quality study of traversal costs (docs/costs.md): on inflated maps, the default
// solver's streamlines at several cost weights W against NavFn's cost model (A* with 50 + 0.8 c
// per cell) and against plain A*. Per map and W: the solve (path, time, valid fraction), and
// over the same starts the medians of the path's length, its NavFn cost (both as ratios to
// the cost-aware A*'s) and its minimum clearance, and the worst clearance.
//
//   bench_costs [--starts N] [--weights 0,0.5,1,2,4]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "../tests/shared_maps.hpp"
#include "bench_timing.hpp"
#include "hbvp/costs.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/search.hpp"
#include "hbvp/solver.hpp"

namespace {

using namespace hbvp;

struct Case {
  std::string name;
  OccupancyMap map;
  InflationOptions inflation;
};

// nav2's defaults for a robot of radius 0.22 m (inflation 0.55 m, F = 3 / m); the generated
// maps, without a resolution, in cells, for a point robot (their doors are one cell wide).
std::vector<Case> cases() {
  std::vector<Case> out;
  const InflationOptions metres{
      .inflation_radius = 0.55, .cost_scaling_factor = 3.0, .inscribed_radius = 0.22};
  const InflationOptions cells{
      .inflation_radius = 8.0, .cost_scaling_factor = 0.3, .inscribed_radius = 0.0};
  for (const char* name : {"turtlebot3_world", "nav2_warehouse"}) {
    out.push_back({name, testing::loadSharedMap(name), metres});
  }
  out.push_back({"rooms513-s1", generateRooms({.width = 513, .height = 513, .seed = 1}), cells});
  out.push_back(
      {"warehouse513-s1", generateWarehouse({.width = 513, .height = 513, .seed = 1}), cells});
  out.push_back({"cave513-s1", generateCave({.width = 513, .height = 513, .seed = 1}), cells});
  return out;
}

// A free cell of cost 0, outside the inflation.
bool clear(const OccupancyMap& map, Cell c) {
  return map.cells[c] == Occupancy::Free && (map.costs.empty() || map.costs[c] == 0);
}

// The clear cell nearest `c` (inflation may have covered the map's own goal).
Cell nearestClear(const OccupancyMap& map, Cell c) {
  Cell best{-1, -1};
  double d = 1e300;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const double e = std::hypot(x - c.x, y - c.y);
      if (clear(map, {x, y}) && e < d) d = e, best = {x, y};
    }
  }
  return best;
}

// NavFn's cost of a polyline in free steps (hbvp/search.hpp): each segment's length times
// 1 + 0.016 c of the cell under its midpoint.
double navfnCost(const OccupancyMap& map, const std::vector<GridPoint>& pts) {
  double cost = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double len = std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
    const int x = static_cast<int>(std::lround(0.5 * (pts[i].x + pts[i - 1].x)));
    const int y = static_cast<int>(std::lround(0.5 * (pts[i].y + pts[i - 1].y)));
    const double c = map.costs.empty() ? 0.0 : map.costs(x, y);
    cost += len * (1.0 + 0.016 * c);
  }
  return cost;
}

std::vector<GridPoint> cellsToPoints(const std::vector<Cell>& cells) {
  std::vector<GridPoint> p;
  for (Cell c : cells) p.push_back({static_cast<double>(c.x), static_cast<double>(c.y)});
  return p;
}

struct Quality {
  double length_ratio, cost_ratio, min_clearance;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Traversal costs: the default solver's paths against NavFn's cost model"};
  int starts = 20;
  std::vector<double> weights{0.0, 0.5, 1.0, 2.0, 4.0};
  app.add_option("--starts", starts, "Random reachable starts per map")->capture_default_str();
  app.add_option("--weights", weights, "Cost weights W")->delimiter(',');
  CLI11_PARSE(app, argc, argv);

  std::printf(
      "| map | W | path | solve ms | valid | length / A*(costs) | NavFn cost / A*(costs) "
      "| min clearance (median, worst) | mean clearance (median) | A*(costs) min "
      "clearance | plain A* min clearance |\n|---|---|---|---|---|---|---|---|---|---|---|"
      "\n");
  for (Case& cs : cases()) {
    const Cell goal =
        cs.map.goals.empty() ? Cell{cs.map.width() / 2, cs.map.height() / 2} : cs.map.goals.front();
    // Clearance from the map's own obstacles, before inflation.
    const Grid<double> clearance =
        clearanceMap(makeProblem(cs.map, std::vector<Cell>{goal}, ProblemOptions{}));
    inflate(cs.map, cs.inflation);
    const Cell g = nearestClear(cs.map, goal);
    const double unit = cs.map.geometry ? cs.map.geometry->resolution : 1.0;
    // The same starts for every W: reachable cells outside the inflation, drawn with a fixed
    // seed, so that a path's clearance is its own and not its start's.
    ProblemOptions plain;
    plain.cost_weight = 0.0;
    const Problem p0 = makeProblem(cs.map, std::vector<Cell>{g}, plain);
    const Grid<std::uint8_t> reach = reachableFromGoals(p0);
    std::vector<Cell> pool;
    for (std::size_t i = 0; i < reach.size(); ++i) {
      if (reach.values()[i] != 0 && clear(cs.map, p0.nodes.cellAt(i))) {
        pool.push_back(p0.nodes.cellAt(i));
      }
    }
    std::mt19937 rng(7);
    std::vector<Cell> from;
    for (int i = 0; i < starts && !pool.empty(); ++i) {
      from.push_back(pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)]);
    }
    // The baselines: A* with NavFn's costs (W does not enter it) and plain A*.
    ProblemOptions costed;
    const Problem pc = makeProblem(cs.map, std::vector<Cell>{g}, costed);
    std::vector<SearchResult> navfn, astar_plain;
    std::vector<double> navfn_clear, plain_clear;
    for (Cell s : from) {
      navfn.push_back(astar(pc, s));
      astar_plain.push_back(astar(p0, s));
      navfn_clear.push_back(
          measurePath(cellsToPoints(navfn.back().cells), clearance).min_clearance_cells * unit);
      plain_clear.push_back(
          measurePath(cellsToPoints(astar_plain.back().cells), clearance).min_clearance_cells *
          unit);
    }
    for (double w : weights) {
      ProblemOptions po;
      po.cost_weight = w;
      const Problem pb = makeProblem(cs.map, std::vector<Cell>{g}, po);
      SolverOptions so;
      so.threads = 1;
      Solution sol;
      const double ms = bench::timeMs([&] { sol = solve(pb, so); });
      const ValidityReport v = checkValidity(pb, sol.field, 1);
      std::vector<double> lr, cr, mc, mean;
      for (std::size_t i = 0; i < from.size(); ++i) {
        if (!navfn[i].found) continue;
        const StreamlineResult r =
            traceStreamline(pb, sol.field, {double(from[i].x), double(from[i].y)});
        if (!r.reached()) continue;
        const PathMetrics m = measurePath(r.points, clearance);
        lr.push_back(m.length_cells / std::max(navfn[i].length, 1.0));
        cr.push_back(navfnCost(cs.map, r.points) / std::max(navfn[i].cost, 1.0));
        mc.push_back(m.min_clearance_cells * unit);
        mean.push_back(m.mean_clearance_cells * unit);
      }
      const double worst = mc.empty() ? 0.0 : *std::min_element(mc.begin(), mc.end());
      std::printf(
          "| %s | %g | %s | %.1f | %.4f | %.3f | %.3f | %.3f, %.3f | %.3f | %.3f | %.3f |\n",
          cs.name.c_str(), w, std::string(toString(sol.report.path)).c_str(), ms, v.valid_fraction,
          bench::median(lr), bench::median(cr), bench::median(mc), worst, bench::median(mean),
          bench::median(navfn_clear), bench::median(plain_clear));
      std::fflush(stdout);
    }
  }
  std::printf(
      "\nClearances from the map's own obstacles, in metres on the ROS maps and cells on "
      "the generated ones; medians over %d starts outside the inflation.\n",
      starts);
  return 0;
}
