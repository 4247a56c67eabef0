// hbvp scen MAP SCEN: run a Moving AI scenario, one solve per distinct goal.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"

namespace hbvp::cli {
namespace {

struct ScenArgs {
  MapArgs map;
  SolveArgs solve;
  std::string scen;
  int limit = 0;
  bool json = false;
};

int runScen(const ScenArgs& a) {
  const PerturbationOptions perturbation = a.solve.perturbation();
  if (!a.solve.isSearch()) a.solve.solverOptions();  // validate options before I/O
  const OccupancyMap map = loadMapOnly(a.map);
  std::vector<io::ScenarioRow> rows = io::readScenario(a.scen);
  if (a.limit > 0 && static_cast<std::size_t>(a.limit) < rows.size()) rows.resize(a.limit);
  for (const io::ScenarioRow& r : rows) {
    if (r.map_width != map.width() || r.map_height != map.height()) {
      throw InputError(a.scen + ": row for map " + r.map + " is " + std::to_string(r.map_width) +
                       "x" + std::to_string(r.map_height) + ", but the map is " +
                       std::to_string(map.width()) + "x" + std::to_string(map.height()));
    }
  }
  // Group rows by goal: one field serves every start with the same goal.
  std::map<Cell, std::vector<std::size_t>> by_goal;
  for (std::size_t i = 0; i < rows.size(); ++i) by_goal[rows[i].goal].push_back(i);

  const ProblemOptions po = problemOptions(a.map, perturbation);
  const auto t0 = std::chrono::steady_clock::now();
  // The goals are independent: one per thread (each thread's solves on one core), each thread
  // with its own Solver, which reuses its levels from one goal to the next. Results are kept by
  // row and summed in row order, so the output is the same for any thread count.
  std::vector<std::pair<Cell, const std::vector<std::size_t>*>> goals;
  for (const auto& [goal, members] : by_goal) goals.emplace_back(goal, &members);
  const int workers = workerCount(goals.size(), a.solve.threads);
  SolverOptions so;
  if (!a.solve.isSearch()) {
    so = a.solve.solverOptions();
    if (workers > 1) so.threads = 1;
  }
  std::vector<std::optional<Solver>> solvers(static_cast<std::size_t>(workers));
  // Path metrics: the clearance does not depend on the goal.
  const Grid<double> clearance =
      goals.empty() ? Grid<double>{}
                    : clearanceMap(makeProblem(map, std::span<const Cell>(&goals[0].first, 1), po));
  std::vector<std::optional<double>> ratio_of(rows.size());  // set where reached
  std::vector<double> solve_ms_of(goals.size(), 0.0);
  std::mutex progress_mutex;
  long done = 0;
  Progress progress("scen");
  forEachIndex(goals.size(), a.solve.threads, [&](std::size_t g, int worker) {
    const Problem problem = makeProblem(map, std::span<const Cell>(&goals[g].first, 1), po);
    std::optional<Solver>& solver = solvers[static_cast<std::size_t>(worker)];
    if (!a.solve.isSearch() && !solver) solver.emplace(so);
    const Computed computed = computeField(problem, a.solve, solver ? &*solver : nullptr);
    solve_ms_of[g] = computed.time_ms;
    for (std::size_t i : *goals[g].second) {
      const io::ScenarioRow& r = rows[i];
      const PlannedPath p = planPath(problem, computed.field, clearance, centre(r.start),
                                     a.solve.method == "astar", std::nullopt);
      if (p.reached) {
        ratio_of[i] = r.optimal_length > 0 ? p.metrics.length_cells / r.optimal_length : 1.0;
      }
    }
    const std::lock_guard<std::mutex> lock(progress_mutex);
    done += static_cast<long>(goals[g].second->size());
    progress.update(done, static_cast<long>(rows.size()));
  });
  long reached = 0;
  double ratio_sum = 0.0, ratio_max = 0.0, solve_ms = 0.0;
  for (const std::optional<double>& ratio : ratio_of) {
    if (!ratio) continue;
    ++reached;
    ratio_sum += *ratio;
    ratio_max = std::max(ratio_max, *ratio);
  }
  for (const double ms : solve_ms_of) solve_ms += ms;
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const long n = static_cast<long>(rows.size());
  const double success = n ? static_cast<double>(reached) / n : 1.0;
  const double mean_ratio = reached ? ratio_sum / reached : 0.0;
  if (a.json) {
    printJson({{"map", a.map.file},
               {"scen", a.scen},
               {"method", a.solve.method},
               {"rows", n},
               {"reached", reached},
               {"success_rate", success},
               {"mean_length_ratio", mean_ratio},
               {"max_length_ratio", ratio_max},
               {"solves", by_goal.size()},
               {"solve_time_ms", solve_ms},
               {"time_ms", total_ms}});
  } else {
    std::printf(
        "%s: %ld of %ld rows reached (%.2f%%), length/optimal mean %.4f max %.4f, "
        "%zu solves, %.1f ms\n",
        a.scen.c_str(), reached, n, 100.0 * success, mean_ratio, ratio_max, by_goal.size(),
        total_ms);
  }
  return 0;
}

}  // namespace

void addScenCommand(CLI::App& parent, Action& run) {
  auto args = std::make_shared<ScenArgs>();
  CLI::App* cmd = parent.add_subcommand("scen", "Run the rows of a Moving AI scenario file");
  args->map.add(*cmd, /*with_goals=*/false);
  cmd->add_option("scen", args->scen, "Moving AI .scen file")->required();
  args->solve.add(*cmd);
  cmd->add_option("--limit", args->limit, "Run only the first N rows")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->callback([args, &run] { run = [args] { return runScen(*args); }; });
}

}  // namespace hbvp::cli
