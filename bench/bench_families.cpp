// The default solver against the graph searches that also serve a robot, on generated map
// families and every shared map, one core: hbvp's field (fresh hbvp::solve, as the CLI runs
// it), a Dijkstra full field (the peer that also serves every start, as NavFn) and one A*
// query from the reachable cell farthest from the goal. Medians of --repeat runs, measured
// side by side in one process; the last table is the worst map of each family.
//   build/test/bench/bench_families                   all families and shared maps
//   build/test/bench/bench_families --quick           the smaller sizes, one seed
//   build/test/bench/bench_families --family cave     one family (cave, clutter, maze, rooms,
//                                                     warehouse, paper, shared)
//   build/test/bench/bench_families --pictures docs/images   one 257^2 picture of each family
//   build/test/bench/bench_families --max-size 1025   no generated map above 1025^2 (and
//                                                     --min-size N: none below N^2)
//   build/test/bench/bench_families --epsilon 1       eq. (1)'s perturbation eps, v = (1, 0)
//                                                     (the searches do not see it)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "../tests/shared_maps.hpp"
#include "bench_timing.hpp"
#include "hbvp/environment.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/writers.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/search.hpp"
#include "hbvp/solver.hpp"

namespace {

using namespace hbvp;

struct Case {
  std::string family, name;
  std::function<OccupancyMap()> make;
};

using bench::median;
using bench::timeMs;

std::vector<Case> cases(bool quick, int seeds, int min_size, int max_size,
                        const std::string& only) {
  std::vector<Case> out;
  auto want = [&](const char* f) { return only.empty() || only == f; };
  auto upTo = [&](std::vector<int> sizes) {
    std::erase_if(sizes, [&](int n) { return n < min_size || n > max_size; });
    return sizes;
  };
  const std::vector<int> big =
      upTo(quick ? std::vector<int>{513, 1025} : std::vector<int>{1025, 2049});
  const std::vector<int> all =
      upTo(quick ? std::vector<int>{513, 1025} : std::vector<int>{513, 1025, 2049});
  for (int s = 1; s <= seeds; ++s) {
    const auto seed = static_cast<std::uint64_t>(s);
    const std::string ss = "-s" + std::to_string(s);
    if (want("cave")) {
      for (int n : big) {
        out.push_back({"cave", "cave" + std::to_string(n) + ss,
                       [=] { return generateCave({.width = n, .height = n, .seed = seed}); }});
      }
    }
    if (want("clutter")) {
      for (int pct : {10, 20, 30, 40}) {
        for (int n : all) {
          out.push_back(
              {"clutter", "clutter" + std::to_string(pct) + "-" + std::to_string(n) + ss, [=] {
                 return generateClutter(
                     {.width = n, .height = n, .seed = seed, .density = pct / 100.0});
               }});
        }
      }
    }
    if (want("maze")) {
      for (int c : {1, 3, 5}) {
        for (int n : all) {
          out.push_back({"maze", "maze-w" + std::to_string(c) + "-" + std::to_string(n) + ss, [=] {
                           return generateMaze(
                               {.width = n, .height = n, .seed = seed, .corridor = c});
                         }});
        }
      }
    }
    if (want("rooms")) {
      // Walls 1 cell thick, and 3 (a building's walls at 5 cm a cell).
      for (int wall : {1, 3}) {
        const std::string kind = wall == 1 ? "rooms" : "rooms-w" + std::to_string(wall) + "-";
        for (int n : all) {
          out.push_back({"rooms", kind + std::to_string(n) + ss, [=] {
                           return generateRooms(
                               {.width = n, .height = n, .seed = seed, .wall = wall});
                         }});
        }
      }
    }
    if (want("warehouse")) {
      for (int n : all) {
        out.push_back({"warehouse", "warehouse" + std::to_string(n) + ss,
                       [=] { return generateWarehouse({.width = n, .height = n, .seed = seed}); }});
      }
    }
    if (want("paper")) {
      for (int n : upTo(quick ? std::vector<int>{513} : std::vector<int>{513, 1025})) {
        out.push_back({"paper", "random" + std::to_string(n) + ss,
                       [=] { return randomEnvironment({.width = n, .height = n, .seed = seed}); }});
      }
    }
  }
  if (want("shared")) {
    for (const testing::SharedMap& m : testing::sharedMaps()) {
      out.push_back({"shared", m.name, [m] { return testing::loadSharedMap(m); }});
    }
  }
  return out;
}

struct Row {
  std::string family, name, path;
  int width = 0, height = 0, cycles = 0;
  double hbvp_ms = 0, dijkstra_ms = 0, astar_ms = 0, valid = 0, residual = 0;
  bool converged = false;
  double vsDijkstra() const { return hbvp_ms / dijkstra_ms; }
  double vsAstar() const { return hbvp_ms / astar_ms; }
};

std::string whichPath(const SolveReport& r) {
  return std::string(toString(r.path));
}

// One 257^2 map of each family (seed 1), its field and the streamline from the reachable
// cell farthest from the goal, as DIR/family_NAME.png.
void writePictures(const std::string& dir) {
  const int n = 257;
  const std::vector<std::pair<std::string, OccupancyMap>> maps = {
      {"cave", generateCave({.width = n, .height = n})},
      {"clutter", generateClutter({.width = n, .height = n, .density = 0.2})},
      {"maze", generateMaze({.width = n, .height = n, .corridor = 3})},
      {"rooms", generateRooms({.width = n, .height = n})},
      {"warehouse", generateWarehouse({.width = n, .height = n})},
      {"paper", randomEnvironment({.width = n, .height = n})},
  };
  for (const auto& [name, map] : maps) {
    const Problem pb = makeProblem(map, {});
    const Solution sol = solve(pb);
    const Grid<double> dist = dijkstraField(pb);
    Cell far{};
    double best = -1.0;
    for (std::size_t i = 0; i < dist.size(); ++i) {
      const double d = dist.values()[i];
      if (std::isfinite(d) && d > best) best = d, far = dist.cellAt(i);
    }
    const StreamlineResult path = traceStreamline(pb, sol.field, centre(far));
    const std::vector<io::RenderPath> paths = {{path.points, 0xffffff}};
    const std::string file = dir + "/family_" + name + ".png";
    io::writeFieldPng(file, pb, sol.field, paths, {.scale = 2});
    std::printf("wrote %s\n", file.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hbvp default solver against Dijkstra and A* on map families"};
  bool quick = false;
  int seeds = 2, repeat = 3, min_size = 0, max_size = 2049;
  double limit_s = 60.0, epsilon = 0.0;
  std::string only;
  app.add_flag("--quick", quick, "smaller sizes, one seed");
  app.add_option("--seeds", seeds, "seeds per family")->check(CLI::Range(1, 100));
  app.add_option("--repeat", repeat, "runs per timing (median)")->check(CLI::Range(1, 100));
  app.add_option("--limit", limit_s, "time limit of one hbvp solve, seconds");
  app.add_option("--family", only, "one family only");
  std::string pictures;
  app.add_option("--pictures", pictures,
                 "write one picture of each family to this folder, and stop");
  app.add_option("--min-size", min_size, "skip generated maps smaller than this side, cells");
  app.add_option("--max-size", max_size, "skip generated maps larger than this side, cells");
  app.add_option("--epsilon", epsilon, "perturbation eps of eq. (1), direction (1, 0)")
      ->check(CLI::Range(0.0, 1.999));
  CLI11_PARSE(app, argc, argv);
  if (quick) seeds = 1;
  if (!pictures.empty()) {
    writePictures(pictures);
    return 0;
  }

  std::vector<Row> rows;
  ProblemOptions po;
  po.perturbation.epsilon = epsilon;
  if (epsilon > 0.0) std::printf("eps = %g, v = (1, 0)\n\n", epsilon);
  std::printf(
      "| family | map | size | path | cycles | hbvp ms | Dijkstra ms | A* ms | hbvp / Dijkstra | "
      "hbvp / A* | valid | rel. residual |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases(quick, seeds, min_size, max_size, only)) {
    Row row;
    row.family = c.family;
    row.name = c.name;
    try {
      const OccupancyMap map = c.make();
      const Problem pb = makeProblem(map, {}, po);
      row.width = pb.width(), row.height = pb.height();
      SolverOptions so;
      so.threads = 1;  // one core, as the searches (the default is every hardware thread)
      so.time_limit_s = limit_s;
      std::vector<double> th, td, ta;
      Solution sol;
      Grid<double> dist;
      for (int k = 0; k < repeat; ++k) {
        th.push_back(timeMs([&] { sol = solve(pb, so); }));
        td.push_back(timeMs([&] { dist = dijkstraField(pb); }));
      }
      Cell far{};
      double best = -1.0;
      for (std::size_t i = 0; i < dist.size(); ++i) {
        const double d = dist.values()[i];
        if (std::isfinite(d) && d > best) best = d, far = dist.cellAt(i);
      }
      for (int k = 0; k < repeat; ++k) ta.push_back(timeMs([&] { (void)astar(pb, far); }));
      row.hbvp_ms = median(th), row.dijkstra_ms = median(td), row.astar_ms = median(ta);
      row.path = whichPath(sol.report);
      row.cycles = sol.report.iterations;
      row.converged = sol.report.converged();
      row.residual = sol.report.max_relative_residual;
      row.valid = checkValidity(pb, sol.field).valid_fraction;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), e.what());
      continue;
    }
    std::printf(
        "| %s | %s | %dx%d | %s%s | %d | %.1f | %.1f | %.2f | %.2f | %.1f | %.4f | %.1e |\n",
        row.family.c_str(), row.name.c_str(), row.width, row.height, row.path.c_str(),
        row.converged ? "" : " (not converged)", row.cycles, row.hbvp_ms, row.dijkstra_ms,
        row.astar_ms, row.vsDijkstra(), row.vsAstar(), row.valid, row.residual);
    std::fflush(stdout);
    rows.push_back(row);
  }
  // The worst map of each family, by the ratio to Dijkstra.
  std::map<std::string, Row> worst;
  for (const Row& r : rows) {
    auto [it, fresh] = worst.emplace(r.family, r);
    if (!fresh && r.vsDijkstra() > it->second.vsDijkstra()) it->second = r;
  }
  std::printf("\nWorst map of each family (hbvp / Dijkstra):\n\n");
  std::printf(
      "| family | map | path | cycles | hbvp ms | Dijkstra ms | A* ms | hbvp / Dijkstra | hbvp / "
      "A* |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [family, r] : worst) {
    std::printf("| %s | %s | %s | %d | %.1f | %.1f | %.2f | %.2f | %.1f |\n", family.c_str(),
                r.name.c_str(), r.path.c_str(), r.cycles, r.hbvp_ms, r.dijkstra_ms, r.astar_ms,
                r.vsDijkstra(), r.vsAstar());
  }
  return 0;
}
