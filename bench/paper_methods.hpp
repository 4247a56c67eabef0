#pragma once
// The methods of Table I (and the project's own) run on one problem, each timed by wall clock
// around the library call, repeated, median kept. GS, SOR and LogGs run under a time budget.
#include <algorithm>
#include <exception>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "paper_common.hpp"

namespace hbvp::bench {

struct MethodSpec {
  std::string id;
  std::string label;
  bool budgeted;  // stopped by the budget and shown as "> budget" past it
};

inline const std::vector<MethodSpec>& methodSpecs() {
  static const std::vector<MethodSpec> specs = {
      {"hbvp_paper", "HBVP (paper mode, injected coarse masks)", false},
      {"hbvp_paper_dilated", "HBVP (paper mode, dilated coarse masks)", false},
      {"sor", "BVP-SOR", true},
      {"gs", "BVP-GS (lexicographic)", true},
      {"astar_longest", "A* (longest query)", false},
      {"dijkstra", "Dijkstra full field", false},
      {"hbvp_default", "hbvp default (robust) solver", false},
      {"loggs", "log-space GS (Wray et al.)", true},
  };
  return specs;
}

/// Repetitions of hbvp_default on each shared map (RunConfig::default_reps; --quick: 1). Its
/// first solve in the process first-touches fresh memory, the noisiest figure on the VM
/// (large_maze 160-460 ms within minutes).
inline constexpr int kMapDefaultReps = 3;

struct RunConfig {
  double budget_s = 2.0;  // GS, SOR, LogGs
  int reps = 3;
  /// hbvp_default runs at least this often (the shared maps: its median is then of solve()
  /// calls that reuse memory, as a running planner's do, and the first is reported apart).
  int default_reps = 0;
  /// Safety cap on the non-budgeted solvers, so a broken build cannot hang the bench.
  double cap_s = 30.0;
};

/// What the path-quality study reuses from the timing runs.
struct CaseResult {
  std::vector<Measurement> measurements;
  Grid<double> dist;  // Dijkstra field from the goals
  LongestQuery query;
  SearchResult astar;
  std::optional<Field> paper_field, default_field;
  bool default_converged = false;
};

inline Measurement blank(const std::string& suite, const std::string& map, int size,
                         const Problem& pb, std::int64_t free_cells, const std::string& id) {
  Measurement m;
  m.suite = suite;
  m.map = map;
  m.size = size;
  m.width = pb.width();
  m.height = pb.height();
  m.free_cells = free_cells;
  m.method = id;
  return m;
}

/// solve() `reps` times (once if the first run hits the budget); keeps the last field.
inline void timeSolve(Measurement& m, const Problem& pb, const SolverOptions& o, int reps,
                      std::optional<Field>* keep) {
  try {
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      Solution s = solve(pb, o);
      m.times_ms.push_back(msSince(t0));
      m.reason = std::string(toString(s.report.reason));
      m.iterations = s.report.iterations;
      m.residual = s.report.residual;
      m.max_rel_residual = s.report.max_relative_residual;
      m.solver_time_ms = s.report.time_ms;
      m.note = s.report.note;
      m.over_budget = s.report.reason == StopReason::TimeLimit;
      if (keep && r + 1 == reps) *keep = std::move(s.field);
      if (m.over_budget) {
        if (keep) *keep = std::move(s.field);
        break;
      }
    }
    m.median_ms = median(m.times_ms);
  } catch (const std::exception& e) {
    m.error = e.what();
  }
}

/// Runs every method on `pb`. `query` overrides the longest query (Moving AI: the scen file's
/// longest row); `skip` holds budgeted method ids already over budget at a smaller size.
inline CaseResult runCase(const std::string& suite, const std::string& map, int size,
                          const Problem& pb, const RunConfig& cfg,
                          const std::set<std::string>& skip,
                          std::optional<LongestQuery> query = std::nullopt) {
  CaseResult out;
  std::int64_t free_cells = 0;
  for (const Node n : pb.nodes.values()) free_cells += n == Node::Free;
  out.dist = dijkstraField(pb);
  out.query = query ? *query : farthestStart(out.dist);

  for (const MethodSpec& spec : methodSpecs()) {
    Measurement m = blank(suite, map, size, pb, free_cells, spec.id);
    if (skip.count(spec.id)) {
      m.skipped = m.over_budget = true;
      m.reason = "skipped";
      out.measurements.push_back(std::move(m));
      continue;
    }
    const double budget = cfg.budget_s;
    if (spec.id == "hbvp_paper") {
      timeSolve(m, pb, paperHbvpOptions(cfg.cap_s), cfg.reps, &out.paper_field);
    } else if (spec.id == "hbvp_paper_dilated") {
      SolverOptions o = paperHbvpOptions(cfg.cap_s);
      o.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Dilated;
      timeSolve(m, pb, o, cfg.reps, nullptr);
    } else if (spec.id == "sor") {
      timeSolve(m, pb, stationaryOptions(Method::Sor, budget), cfg.reps, nullptr);
    } else if (spec.id == "gs") {
      timeSolve(m, pb, stationaryOptions(Method::Gs, budget), cfg.reps, nullptr);
    } else if (spec.id == "hbvp_default") {
      SolverOptions o;  // the library defaults (RelativeResidual 1e-6), plus the safety cap
      o.threads = 1;    // on one core, as every method here
      o.time_limit_s = cfg.cap_s;
      timeSolve(m, pb, o, std::max(cfg.reps, cfg.default_reps), &out.default_field);
      out.default_converged = m.reason == "converged";
    } else if (spec.id == "loggs") {
      SolverOptions o;  // the robust solver's criterion, under the GS budget
      o.threads = 1;
      o.method = Method::LogGs;
      o.time_limit_s = budget;
      timeSolve(m, pb, o, cfg.reps, nullptr);
    } else if (spec.id == "astar_longest") {
      if (!out.query.valid) {
        m.error = "no reachable start";
      } else {
        for (int r = 0; r < cfg.reps; ++r) {
          const auto t0 = Clock::now();
          out.astar = astar(pb, out.query.start);
          m.times_ms.push_back(msSince(t0));
        }
        m.reason = out.astar.found ? "found" : "not-found";
        m.iterations = static_cast<int>(out.astar.expanded);
        m.residual = out.astar.length;
        m.note = "start (" + std::to_string(out.query.start.x) + "," +
                 std::to_string(out.query.start.y) + "), length " +
                 std::to_string(out.astar.length) + " cells, expanded = iterations";
        m.median_ms = median(m.times_ms);
      }
    } else if (spec.id == "dijkstra") {
      for (int r = 0; r < cfg.reps; ++r) {
        const auto t0 = Clock::now();
        const Grid<double> d = dijkstraField(pb);
        m.times_ms.push_back(msSince(t0));
        if (d.size() != pb.nodes.size()) m.error = "size mismatch";
      }
      m.reason = "done";
      m.median_ms = median(m.times_ms);
    }
    out.measurements.push_back(std::move(m));
  }
  return out;
}

}  // namespace hbvp::bench
