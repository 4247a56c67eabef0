// bench_paper: reproduces Table I and the path-quality study (Sec. IV) of the HBVP paper and
// measures where the solvers stand against the memory system. A plain executable (its own
// main); scripts/bench.sh builds and runs it, then renders the plot with gnuplot.
//
//   bench_paper --docs DIR --work DIR [--quick] [--budget S] [--map-budget S] [--envs N]
//               [--max-size N] [--no-maps] [--paper-limit S]     (--help: CLI11's summary)
//
// Writes DIR/benchmarks.md, DIR/performance.md, DIR/data/benchmarks.json,
// DIR/images/path_quality_*.png, and WORK/bench_times.dat + WORK/bench_times.gp (the plot).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "hbvp/environment.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "paper_format.hpp"
#include "paper_methods.hpp"
#include "paper_perf.hpp"
#include "paper_perf_md.hpp"
#include "paper_quality.hpp"
#include "paper_report.hpp"

namespace fs = std::filesystem;
using namespace hbvp;
using namespace hbvp::bench;

namespace {

struct Args {
  fs::path docs = "docs", work = "build/bench/paper";
  bool quick = false, maps = true;
  double budget_s = 2.0, map_budget_s = -1.0;
  int envs = 10, max_size = 2049;
  double paper_limit_s = 0.0;  // > 0: past this, each further size gets one environment
};

Args parse(int argc, char** argv) {
  Args a;
  std::string docs = a.docs.string(), work = a.work.string();
  bool no_maps = false;
  CLI::App app{"Table I and the path-quality study of the HBVP paper, on this code"};
  app.add_option("--docs", docs, "directory for benchmarks.md, performance.md, data/, images/")
      ->capture_default_str();
  app.add_option("--work", work, "directory for the plot's data and gnuplot script")
      ->capture_default_str();
  app.add_flag("--quick", a.quick, "smoke test: 3 environments, up to 257^2, short budgets");
  app.add_flag("--no-maps", no_maps, "skip the shared maps");
  app.add_option("--budget", a.budget_s, "seconds per GS/SOR run before '> budget'")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--map-budget", a.map_budget_s, "the same on the shared maps (default: --budget)")
      ->check(CLI::PositiveNumber);
  app.add_option("--envs", a.envs, "environments per size")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--max-size", a.max_size, "largest side of the paper-like environments (cells)")
      ->check(CLI::Range(9, 65537))
      ->capture_default_str();
  app.add_option("--paper-limit", a.paper_limit_s,
                 "seconds of the paper suite after which each size gets one environment (0: none)")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::exit(app.exit(e));
  } catch (const CLI::ParseError& e) {
    throw InputError(e.what());  // one line, exit 2 (main)
  }
  a.docs = docs;
  a.work = work;
  a.maps = !no_maps;
  if (a.quick) {
    a.envs = std::min(a.envs, 3);
    a.max_size = std::min(a.max_size, 257);
    a.budget_s = std::min(a.budget_s, 0.5);
  }
  if (a.map_budget_s < 0) a.map_budget_s = a.budget_s;
  return a;
}

int repsFor(std::int64_t cells, bool quick) {
  if (quick) return cells <= 17 * 17 ? 3 : 1;
  if (cells <= 129 * 129) return 5;
  if (cells <= 513 * 513) return 3;
  return 1;
}

std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct SharedMap {
  std::string name, kind, goal_rule;
  OccupancyMap map;
  std::optional<LongestQuery> query;
};

// Moving AI: goal and start of the scen file's longest row. Epic: goal pixels (255). ROS: the
// free cell nearest the world origin (0, 0), where map_server maps start their SLAM run.
std::vector<SharedMap> loadSharedMaps() {
  const fs::path root = fs::path(HBVP_SHARED_DIR) / "maps";
  std::vector<SharedMap> out;
  if (!fs::is_directory(root)) {
    std::fprintf(stderr, "bench_paper: no shared maps at %s; skipping them\n", root.c_str());
    return out;
  }
  std::vector<fs::path> files;
  for (const char* dir : {"movingai", "epic"}) {
    for (const auto& e : fs::directory_iterator(root / dir)) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    if (f.extension() == ".map") {
      SharedMap m{f.filename().string(), "movingai", "longest scen row", io::readMovingAiMap(f),
                  std::nullopt};
      const auto rows = io::readScenario(f.string() + ".scen");
      const auto it = std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
        return a.optimal_length < b.optimal_length;
      });
      m.map.goals = {it->goal};
      m.query = LongestQuery{it->start, it->optimal_length, true};
      out.push_back(std::move(m));
    } else if (f.extension() == ".png") {
      io::MapReadOptions ro;
      ro.goal_value = 255;
      out.push_back({f.filename().string(), "epic", "goal pixels (255)", io::readImageMap(f, ro),
                     std::nullopt});
    }
  }
  for (const char* yaml : {"ros/nav2_warehouse/warehouse.yaml", "ros/turtlebot3_world/map.yaml"}) {
    SharedMap m{fs::path(yaml).parent_path().filename().string(), "ros",
                "free cell nearest world (0,0)", io::readRosMap(root / yaml), std::nullopt};
    const GridPoint o = toGrid(*m.map.geometry, m.map.height(), Point{0.0, 0.0});
    Cell best{0, 0};
    double bd = 1e300;
    for (std::size_t i = 0; i < m.map.cells.size(); ++i) {
      if (m.map.cells.values()[i] != Occupancy::Free) continue;
      const Cell c = m.map.cells.cellAt(i);
      const double d = std::hypot(c.x - o.x, c.y - o.y);
      if (d < bd) bd = d, best = c;
    }
    m.map.goals = {best};
    m.goal_rule += " = (" + std::to_string(best.x) + "," + std::to_string(best.y) + ")";
    out.push_back(std::move(m));
  }
  return out;
}

nlohmann::json toJson(const Measurement& m) {
  return {{"suite", m.suite},
          {"map", m.map},
          {"size", m.size},
          {"width", m.width},
          {"height", m.height},
          {"free_cells", m.free_cells},
          {"method", m.method},
          {"times_ms", m.times_ms},
          {"median_ms", std::isfinite(m.median_ms) ? nlohmann::json(m.median_ms) : nullptr},
          {"over_budget", m.over_budget},
          {"skipped", m.skipped},
          {"reason", m.reason},
          {"iterations", m.iterations},
          {"residual", std::isfinite(m.residual) ? nlohmann::json(m.residual) : nullptr},
          {"max_rel_residual",
           std::isfinite(m.max_rel_residual) ? nlohmann::json(m.max_rel_residual) : nullptr},
          {"solver_time_ms", m.solver_time_ms},
          {"error", m.error},
          {"note", m.note}};
}

nlohmann::json toJson(const PathRow& r) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"suite", r.suite},
          {"map", r.map},
          {"size", r.size},
          {"kind", r.kind},
          {"status", r.status},
          {"reached", r.reached},
          {"length_ratio", num(r.length_ratio)},
          {"length_cells", num(r.metrics.length_cells)},
          {"min_clearance_cells", num(r.metrics.min_clearance_cells)},
          {"mean_clearance_cells", num(r.metrics.mean_clearance_cells)},
          {"turning_rad", num(r.metrics.turning_rad)},
          {"max_curvature", num(r.metrics.max_curvature)},
          {"points", r.metrics.points}};
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  fs::create_directories(args.docs / "data");
  fs::create_directories(args.docs / "images");
  fs::create_directories(args.work);
  Report rep;
  rep.quick = args.quick;
  rep.budget_s = args.budget_s;
  rep.map_budget_s = args.map_budget_s;
  rep.envs = args.envs;
  rep.cpu = readFirstLine("/proc/cpuinfo", "model name");
  rep.load_start = loadavg();
  {
    const std::time_t now = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    rep.date = buf;
  }
  const auto t_all = Clock::now();

  // Paper-like environments: sizes 2^k + 1, `envs` seeds each.
  std::set<std::string> skip;
  for (int n : {9, 17, 33, 65, 129, 257, 513, 1025, 2049}) {
    if (n > args.max_size) break;
    rep.sizes.push_back(n);
    RunConfig cfg;
    cfg.budget_s = args.budget_s;
    cfg.reps = repsFor(std::int64_t{n} * n, args.quick);
    std::map<std::string, int> over;
    const auto t_size = Clock::now();
    int run = 0;
    for (int e = 0; e < args.envs; ++e) {
      // Time guard (--paper-limit): keep at least one environment per size.
      if (e > 0 && args.paper_limit_s > 0 && msSince(t_all) * 1e-3 > args.paper_limit_s) break;
      ++run;
      EnvironmentOptions eo;
      eo.width = eo.height = n;
      eo.seed = static_cast<std::uint64_t>(1000 * n + e);
      const Problem pb = makeProblem(randomEnvironment(eo), {});
      const std::string name = "n" + std::to_string(n) + "_seed" + std::to_string(eo.seed);
      CaseResult cr = runCase("paper", name, n, pb, cfg, skip);
      for (const Measurement& m : cr.measurements) {
        if (m.over_budget && !m.skipped && ++over[m.method] * 2 > args.envs) skip.insert(m.method);
      }
      if (n >= 33 && n <= 257) {
        for (PathRow& r : pathQuality("paper", name, n, pb, cr)) rep.paths.push_back(r);
      }
      for (Measurement& m : cr.measurements) rep.measurements.push_back(std::move(m));
    }
    rep.envs_run[n] = run;
    std::fprintf(stderr, "bench_paper: %d^2 done in %.1f s\n", n, msSince(t_size) * 1e-3);
  }

  // Shared maps.
  if (args.maps) {
    for (SharedMap& sm : loadSharedMaps()) {
      const auto t_map = Clock::now();
      const Problem pb = makeProblem(sm.map, {});
      RunConfig cfg;
      cfg.budget_s = args.map_budget_s;
      cfg.reps = repsFor(std::int64_t{pb.width()} * pb.height(), args.quick);
      cfg.default_reps = args.quick ? 1 : kMapDefaultReps;
      CaseResult cr = runCase("map", sm.name, 0, pb, cfg, {}, sm.query);
      for (PathRow& r : pathQuality("map", sm.name, 0, pb, cr)) rep.paths.push_back(r);
      for (Measurement& m : cr.measurements) rep.measurements.push_back(std::move(m));
      rep.maps.push_back({sm.name, sm.kind, sm.goal_rule});
      std::fprintf(stderr, "bench_paper: %s done in %.1f s\n", sm.name.c_str(),
                   msSince(t_map) * 1e-3);
    }
  }

  // Fig. 3 / Fig. 4.
  for (std::uint64_t seed : {1, 2, 3}) {
    for (LevelPath& lp : resolutionStudy(args.docs / "images", seed, 30.0))
      rep.levels.push_back(lp);
  }

  // Performance: STREAM, kernels, convergence.
  rep.stream = measureStream(args.quick ? (std::size_t{1} << 21) : (std::size_t{1} << 23), 5);
  for (int n : {257, 513, 1025}) {
    if (args.quick && n > 257) break;
    for (KernelRow& k : measureKernels(n)) rep.kernels.push_back(k);
    SolverOptions paper = paperHbvpOptions(30.0);
    rep.convergence.push_back(convergence(n, "HBVP paper mode, injected masks", paper));
    paper.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Dilated;
    rep.convergence.push_back(convergence(n, "HBVP paper mode, dilated masks", paper));
    SolverOptions def;
    def.threads = 1;  // one core (the default is every hardware thread)
    def.time_limit_s = 30.0;
    rep.convergence.push_back(convergence(n, "hbvp default (robust)", def));
  }
  rep.load_end = loadavg();
  rep.cores = std::max(1u, std::thread::hardware_concurrency());
  rep.loaded = std::max(std::stod(rep.load_start), std::stod(rep.load_end)) > rep.cores;
  rep.total_s = msSince(t_all) * 1e-3;

  nlohmann::json j;
  j["cpu"] = rep.cpu;
  j["date"] = rep.date;
  j["quick"] = rep.quick;
  j["budget_s"] = rep.budget_s;
  j["map_budget_s"] = rep.map_budget_s;
  j["loadavg_start"] = rep.load_start;
  j["loadavg_end"] = rep.load_end;
  j["cores"] = rep.cores;
  j["loaded"] = rep.loaded;
  j["generator"] = {{"obstacle_fraction", 0.2},
                    {"min_block", 2},
                    {"max_block", "max(3, n/12)"},
                    {"seed", "1000 * n + i, i = 0..envs-1"}};
  for (const Measurement& m : rep.measurements) j["measurements"].push_back(toJson(m));
  for (const PathRow& r : rep.paths) j["paths"].push_back(toJson(r));
  for (const LevelPath& l : rep.levels) {
    j["levels"].push_back({{"env", l.env},
                           {"size", l.size},
                           {"status", l.status},
                           {"length_ratio_to_finest", l.length_ratio_to_finest},
                           {"max_deviation_cells", l.max_deviation},
                           {"solve_ms", l.solve_ms},
                           {"solve_reason", l.solve_reason},
                           {"in_fine_obstacle_fraction", l.in_obstacle}});
  }
  j["stream"] = {{"elements", rep.stream.elements},
                 {"copy_gbs", rep.stream.copy_gbs},
                 {"triad_gbs", rep.stream.triad_gbs}};
  for (const KernelRow& k : rep.kernels) {
    j["kernels"].push_back({{"n", k.n},
                            {"kernel", k.kernel},
                            {"ns_per_cell", k.ns_per_cell},
                            {"bytes_per_cell", k.bytes_per_cell},
                            {"implied_gbs", k.implied_gbs},
                            {"iterations", k.iterations},
                            {"reason", k.reason}});
  }
  for (const ConvergenceRow& c : rep.convergence) {
    j["convergence"].push_back({{"n", c.n},
                                {"solver", c.solver},
                                {"time_ms", c.time_ms},
                                {"fine_iterations", c.fine_iterations},
                                {"mean_factor", c.mean_factor},
                                {"last_factor", c.last_factor},
                                {"fine_level_ms", c.fine_level_ms},
                                {"reason", c.reason}});
  }
  std::ofstream(args.docs / "data" / "benchmarks.json") << j.dump(1) << "\n";
  writeBenchmarksMd(args.docs / "benchmarks.md", rep);
  writePerformanceMd(args.docs / "performance.md", rep);
  writePlot(args.work, args.docs / "images" / "bench_times.png", rep);
  std::fprintf(stderr, "bench_paper: all done in %.1f s\n", rep.total_s);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_paper: error: " << e.what() << "\n";
  return 2;
}
