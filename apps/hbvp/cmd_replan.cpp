// hbvp replan MAP --changes FILE: apply edit steps one by one, re-solving warm after each.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/change_file.hpp"
#include "hbvp/replan.hpp"

namespace hbvp::cli {
namespace {

struct ReplanArgs {
  MapArgs map;
  SolveArgs solve;
  std::string changes;
  std::vector<std::string> starts;
  bool verify = false;
  bool json = false;
};

/// Max |l_warm - l_cold| over cells where both are finite, and whether the -inf sets agree.
nlohmann::json compareWithCold(const Replanner& r, const SolverOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Solution cold = solve(r.problem(), o);
  const double cold_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  double worst = 0.0;
  bool same_support = true;
  for (std::size_t i = 0; i < cold.field.log_q.size(); ++i) {
    const double a = r.field().log_q.values()[i], b = cold.field.log_q.values()[i];
    if (std::isfinite(a) != std::isfinite(b)) same_support = false;
    if (std::isfinite(a) && std::isfinite(b)) worst = std::max(worst, std::abs(a - b));
  }
  return {{"cold_time_ms", cold_ms},
          {"max_abs_diff_log_q", worst},
          {"same_cut_off_cells", same_support}};
}

int runReplan(const ReplanArgs& a) {
  std::vector<GridPoint> starts;
  for (const std::string& s : a.starts) starts.push_back(parseGridPoint(s, "--start"));
  if (a.solve.isSearch()) throw InputError("replan needs a BVP method, not " + a.solve.method);
  const SolverOptions so = a.solve.solverOptions();
  const Loaded in = load(a.map, a.solve);  // validates the goals
  const std::vector<io::EditStep> steps = io::readChanges(a.changes);
  std::vector<Cell> goals;
  for (std::size_t i = 0; i < in.problem.nodes.size(); ++i) {
    if (in.problem.nodes.values()[i] == Node::Goal) goals.push_back(in.problem.nodes.cellAt(i));
  }
  Replanner planner(in.map, goals, problemOptions(a.map, a.solve.perturbation()), so);

  auto stepJson = [&](const SolveReport& report) {
    requireConverged(report);  // a step whose re-solve failed is not a plan
    const ValidityReport v = checkValidity(planner.problem(), planner.field(), a.solve.threads);
    nlohmann::json j = {{"solve", toJson(report)},
                        {"reachable_cells", v.reachable_cells},
                        {"valid_cells", v.valid_cells},
                        {"valid_fraction", v.valid_fraction}};
    nlohmann::json paths = nlohmann::json::array();
    for (GridPoint s : starts) {
      const Cell c = cellOf(s);
      if (!planner.problem().nodes.contains(c) || planner.problem().nodes[c] == Node::Obstacle) {
        paths.push_back({{"start", pointJson(s)},
                         {"reached", false},
                         {"reason", "the start cell is now an obstacle"}});
        continue;
      }
      const StreamlineResult r = planner.path(s);
      paths.push_back({{"start", pointJson(s)},
                       {"reached", r.reached()},
                       {"reason", r.reason},
                       {"points", r.points.size()}});
    }
    j["paths"] = std::move(paths);
    if (a.verify) j["cold"] = compareWithCold(planner, so);
    return j;
  };

  nlohmann::json out = {{"map", a.map.file}, {"changes", a.changes}};
  out["initial"] = stepJson(planner.lastReport());
  nlohmann::json js = nlohmann::json::array();
  Progress progress("replan");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const ReplanReport r = planner.apply(steps[k]);
    nlohmann::json j = stepJson(r.solve);
    j["step"] = k + 1;
    j["edits"] = steps[k].size();
    j["cells_changed"] = r.cells_changed;
    j["warm"] = r.warm;
    j["time_ms"] = r.time_ms;
    js.push_back(std::move(j));
    progress.update(static_cast<long>(k + 1), static_cast<long>(steps.size()));
  }
  out["steps"] = std::move(js);
  if (a.json) {
    printJson(out);
  } else {
    const auto& i0 = out["initial"];
    std::printf("initial: solve %.2f ms, %lld of %lld reachable cells valid\n",
                i0["solve"]["time_ms"].get<double>(), i0["valid_cells"].get<long long>(),
                i0["reachable_cells"].get<long long>());
    for (const auto& s : out["steps"]) {
      std::printf("step %d: %lld cells changed, %s re-solve %.2f ms, %lld of %lld valid",
                  s["step"].get<int>(), s["cells_changed"].get<long long>(),
                  s["warm"].get<bool>() ? "warm" : "cold", s["time_ms"].get<double>(),
                  s["valid_cells"].get<long long>(), s["reachable_cells"].get<long long>());
      if (s.contains("cold")) {
        std::printf(", cold %.2f ms, max |dl| %.2g", s["cold"]["cold_time_ms"].get<double>(),
                    s["cold"]["max_abs_diff_log_q"].get<double>());
      }
      std::printf("\n");
      for (const auto& p : s["paths"]) {
        if (!p["reached"].get<bool>()) {
          std::printf("  path from (%g, %g): NOT reached: %s\n", p["start"][0].get<double>(),
                      p["start"][1].get<double>(), p["reason"].get<std::string>().c_str());
        }
      }
    }
  }
  return 0;  // the per-step figures are the answer, as for check
}

}  // namespace

void addReplanCommand(CLI::App& parent, Action& run) {
  auto args = std::make_shared<ReplanArgs>();
  CLI::App* cmd = parent.add_subcommand(
      "replan",
      "Apply edit steps to the map, re-solving warm after each (see docs/online-planning.md)");
  args->map.add(*cmd);
  args->solve.add(*cmd);
  cmd->add_option("--changes", args->changes, "Change file: one edit step per line")->required();
  cmd->add_option("--start", args->starts, "Start X,Y whose path is checked after each step");
  cmd->add_flag("--verify", args->verify,
                "Also solve each step cold and report the difference from the warm field");
  cmd->add_flag("--json", args->json, "Print a JSON object");
  cmd->callback([args, &run] { run = [args] { return runReplan(*args); }; });
}

}  // namespace hbvp::cli
