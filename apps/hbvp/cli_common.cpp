#include "cli_common.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <mutex>
#include <thread>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/search.hpp"

namespace hbvp::cli {
namespace {

std::vector<std::string> splitComma(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return parts;
}

double parseNumber(const std::string& s, const std::string& what, const std::string& whole) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v)) {
    throw InputError(what + " '" + whole + "': expected two numbers X,Y");
  }
  return v;
}

}  // namespace

std::string gridPointText(GridPoint p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g,%g", p.x, p.y);
  return buf;
}

CLI::Validator outputFile() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (fs::is_directory(path, ec)) return "'" + path + "' is a directory, not a file";
        fs::path dir = fs::path(path).parent_path();
        if (dir.empty()) dir = ".";
        if (!fs::is_directory(dir, ec)) return "directory '" + dir.string() + "' does not exist";
        if (access(dir.c_str(), W_OK | X_OK) != 0) {
          return "directory '" + dir.string() + "' is not writable";
        }
        return "";
      },
      "FILE", "writable output file");
}

void MapArgs::add(CLI::App& app, bool with_goals) {
  app.add_option("map", file, "Map file: Moving AI .map, ROS map_server .yaml, or .png/.pgm")
      ->required();
  if (with_goals) {
    app.add_option("--goal", goals,
                   "Goal cell X,Y (column,row; repeatable). Default: the map's "
                   "goal pixels (--goal-value)");
  }
  app.add_option("--goal-value", goal_value,
                 "Image maps: pixels whose 8-bit grey value is exactly V are goal cells")
      ->check(CLI::Range(0, 255));
  app.add_option("--unknown", unknown, "How unknown cells are planned: obstacle or free")
      ->check(CLI::IsMember({"obstacle", "free"}))
      ->capture_default_str();
  app.add_flag("--costmap", costmap,
               "Read MAP as a nav2 costmap: 8-bit cost values (0-252 cost, 253 inscribed, 254 "
               "lethal, 255 unknown) in a PGM/PNG or a map_server YAML with mode: raw");
  app.add_option("--costs", costs_file,
                 "A cost layer of the map's size (a costmap file) laid over it");
  app.add_option("--cost-weight", cost_weight,
                 "Weight W of the traversal costs: across cells of cost c, ln q falls by W c / 252 "
                 "more per cell (0 ignores costs), in [0, 10]")
      ->capture_default_str();
  app.add_option("--inflation-radius", inflation.inflation_radius,
                 "Inflate obstacles this far, as nav2's inflation layer (metres, or cells "
                 "without a resolution); 0: none");
  app.add_option("--cost-scaling-factor", inflation.cost_scaling_factor,
                 "Inflation: cost 252 exp(-F (d - r)) beyond the inscribed radius")
      ->capture_default_str();
  app.add_option("--inscribed-radius", inflation.inscribed_radius,
                 "Inflation: cells this close to an obstacle get cost 253 (blocked)");
}

void SolveArgs::add(CLI::App& app) {
  app.add_option("--method", method, "hbvp (default), sor, gs, gs-rb, loggs, astar, dijkstra")
      ->check(CLI::IsMember({"hbvp", "sor", "gs", "gs-rb", "loggs", "astar", "dijkstra"}))
      ->capture_default_str();
  app.add_option("--epsilon", epsilon, "Perturbation strength eps of eq. (1), in [0, 2)")
      ->capture_default_str();
  app.add_option("--direction", direction, "Perturbation direction VX,VY (normalised)")
      ->capture_default_str();
  app.add_option("--tolerance", tolerance,
                 "Stopping tolerance (default: 1e-6 relative residual for hbvp/loggs, 1e-3 "
                 "update max-norm for gs/sor and --paper)");
  app.add_option("--criterion", criterion, "Stopping rule: residual (relative) or update (paper)")
      ->check(CLI::IsMember({"residual", "update"}));
  app.add_option("--max-iterations", max_iterations, "Limit on sweeps (GS/SOR) or V-cycles");
  app.add_option("--alpha1", alpha1, "HBVP pre-smoothing sweeps (paper: 3)");
  app.add_option("--alpha2", alpha2, "HBVP post-smoothing sweeps (paper: 4)");
  app.add_flag("--paper", paper, "HBVP exactly as the paper's Algorithms 1-2 (reproduction mode)");
  app.add_option("--time-limit", time_limit_s, "Stop a solve after this many seconds (0: none)");
  app.add_option("--threads", threads,
                 "Threads of the solve and of the per-start work (0: all hardware threads); "
                 "the field is the same bits for any count")
      ->capture_default_str();
}

SolverOptions SolveArgs::solverOptions() const {
  SolverOptions o;
  o.method = parseMethod(method);
  if (paper && o.method == Method::Hbvp) o.method = Method::HbvpPaper;  // --paper
  const bool linear = o.method == Method::Gs || o.method == Method::GsRedBlack ||
                      o.method == Method::Sor || o.method == Method::HbvpPaper;
  if (linear) {
    o.criterion = StopCriterion::UpdateMaxNorm;
    o.tolerance = 1e-3;
  }
  if (criterion == "residual") o.criterion = StopCriterion::RelativeResidual;
  if (criterion == "update") o.criterion = StopCriterion::UpdateMaxNorm;
  if (tolerance) o.tolerance = *tolerance;
  if (max_iterations) o.max_iterations = *max_iterations;
  // alpha_1 and alpha_2 of whichever multigrid runs.
  if (alpha1) (o.method == Method::HbvpPaper ? o.paper.pre_smooth : o.hbvp.pre_smooth) = *alpha1;
  if (alpha2) (o.method == Method::HbvpPaper ? o.paper.post_smooth : o.hbvp.post_smooth) = *alpha2;
  o.time_limit_s = time_limit_s;
  o.threads = threads;
  o.validate();
  return o;
}

PerturbationOptions SolveArgs::perturbation() const {
  PerturbationOptions p;
  p.epsilon = epsilon;
  p.direction = parseVec2(direction, "--direction");
  p.validate();
  return p;
}

OccupancyMap loadMapOnly(const MapArgs& a) {
  a.inflation.validate();  // option errors before file I/O
  io::MapReadOptions ro;
  ro.goal_value = a.goal_value;
  OccupancyMap map = a.costmap ? io::readCostmap(a.file) : io::readMap(a.file, ro);
  if (!a.costs_file.empty()) layCosts(map, io::readCostLayer(a.costs_file));
  inflate(map, a.inflation);
  return map;
}

ProblemOptions problemOptions(const MapArgs& a, const PerturbationOptions& perturbation) {
  ProblemOptions po;
  po.unknown = a.unknown == "free" ? UnknownPolicy::Free : UnknownPolicy::Obstacle;
  po.perturbation = perturbation;
  po.cost_weight = a.cost_weight;
  return po;
}

Loaded load(const MapArgs& a, const SolveArgs& s) {
  Loaded out;
  const PerturbationOptions perturbation = s.perturbation();  // option errors before file I/O
  out.map = loadMapOnly(a);
  std::vector<Cell> goals;
  for (const std::string& g : a.goals) goals.push_back(parseCell(g, "--goal"));
  out.problem = makeProblem(out.map, goals, problemOptions(a, perturbation));
  return out;
}

void requireConverged(const SolveReport& r) {
  if (r.converged()) return;
  char numbers[160];
  std::snprintf(numbers, sizeof numbers,
                " after %d %s: stopping norm %.3g (%s), max relative residual %.3g", r.iterations,
                r.method == Method::Hbvp || r.method == Method::HbvpPaper ? "cycles" : "sweeps",
                r.residual, std::string(toString(r.criterion)).c_str(), r.max_relative_residual);
  throw Error(std::string(toString(r.method)) + " did not converge (" +
              std::string(toString(r.reason)) + ")" + numbers + "; no plan");
}

Computed computeField(const Problem& problem, const SolveArgs& args, Solver* solver) {
  Computed c;
  if (args.isSearch()) {
    const auto t0 = std::chrono::steady_clock::now();
    const Grid<double> dist = dijkstraField(problem, Connectivity::Eight);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    c.field.log_q = Grid<double>(dist.width(), dist.height());
    for (std::size_t i = 0; i < dist.size(); ++i) {
      const double d = dist.values()[i];
      c.field.log_q.values()[i] = std::isfinite(d) ? -d : -std::numeric_limits<double>::infinity();
    }
    c.time_ms = ms;
    c.solve = {{"method", "dijkstra"}, {"levels", 1},   {"iterations", 1},
               {"residual", 0.0},      {"time_ms", ms}, {"converged", true},
               {"reason", "converged"}};
    return c;
  }
  Solution sol = solver != nullptr ? solver->solve(problem) : solve(problem, args.solverOptions());
  requireConverged(sol.report);
  c.field = std::move(sol.field);
  c.solve = toJson(sol.report);
  c.time_ms = sol.report.time_ms;
  return c;
}

Cell parseCell(const std::string& text, const std::string& what) {
  const GridPoint p = parseGridPoint(text, what);
  if (p.x != std::floor(p.x) || p.y != std::floor(p.y) || std::abs(p.x) > 1e9 ||
      std::abs(p.y) > 1e9) {
    throw InputError(what + " '" + text + "': expected integer cell coordinates X,Y");
  }
  return {static_cast<int>(p.x), static_cast<int>(p.y)};
}

GridPoint parseGridPoint(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = splitComma(text);
  if (parts.size() != 2) throw InputError(what + " '" + text + "': expected two numbers X,Y");
  return {parseNumber(parts[0], what, text), parseNumber(parts[1], what, text)};
}

Vec2 parseVec2(const std::string& text, const std::string& what) {
  const GridPoint p = parseGridPoint(text, what);
  return {p.x, p.y};
}

void printJson(const nlohmann::json& j) {
  // NaN/inf are not JSON; nlohmann writes them as null, which is what we want for "unknown".
  std::cout << j.dump(2) << '\n';
}

int workerCount(std::size_t n, int threads) {
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int t = threads <= 0 ? hw : threads;
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(std::max(t, 1)), std::max<std::size_t>(n, 1)));
}

void forEachIndex(std::size_t n, int threads, const std::function<void(std::size_t, int)>& fn) {
  const int workers = workerCount(n, threads);
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::size_t failed_at = n;
  std::exception_ptr error;
  auto work = [&](int worker) {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        fn(i, worker);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (i < failed_at) {
          failed_at = i;
          error = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < workers; ++k) pool.emplace_back(work, k);
  work(0);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

Progress::Progress(std::string label) : label_(std::move(label)), enabled_(isatty(2) != 0) {}

void Progress::update(long done, long total) {
  if (!enabled_ || total <= 0) return;
  const long pct = done * 100 / total;
  if (pct == last_percent_) return;
  last_percent_ = pct;
  std::fprintf(stderr, "\r%s: %ld/%ld (%ld%%)", label_.c_str(), done, total, pct);
  std::fflush(stderr);
}

Progress::~Progress() {
  if (enabled_ && last_percent_ >= 0) std::fprintf(stderr, "\n");
}

}  // namespace hbvp::cli

namespace hbvp::cli {

PlannedPath planPath(const Problem& problem, const Field& field, const Grid<double>& clearance,
                     GridPoint start, bool use_astar, std::optional<double> resolution_m) {
  PlannedPath out;
  out.start = start;
  const Cell sc = cellOf(start);
  const std::string where = "start (" + gridPointText(start) + ")";
  if (!problem.nodes.contains(sc)) throw InputError(where + " is outside the map");
  if (problem.nodes[sc] == Node::Obstacle) throw InputError(where + " is on an obstacle");
  if (use_astar) {
    const SearchResult r = astar(problem, sc, Connectivity::Eight);
    out.reached = r.found;
    if (!r.found) out.reason = "no path: the start is cut off from every goal";
    for (Cell c : r.cells) out.points.push_back(centre(c));
  } else {
    StreamlineResult r = traceStreamline(problem, field, start);
    out.reached = r.reached();
    out.reason = r.reason;
    out.points = std::move(r.points);
  }
  out.metrics = measurePath(out.points, clearance, resolution_m);
  return out;
}

nlohmann::json toJson(const PlannedPath& p, const OccupancyMap& map, bool with_points) {
  return json::pathJson(p.start, p.points, p.reached, p.reason, p.metrics, map, with_points);
}

}  // namespace hbvp::cli
