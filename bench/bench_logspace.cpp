// Every shared map: time, valid fraction and max relative residual of the default solver
// (hbvp) against loggs, sor and gs. One core. Run e.g.
//   HBVP_BENCH_LIMIT_S=3 build/bench/bench/bench_logspace --benchmark_counters_tabular=true
// hbvp at eps = 0 runs kHbvpRepetitions fresh solve() calls and reports their median (the
// `_median` row) and, as `first_ms`, the first of them, which first-touches fresh memory; a
// robot re-planning at a fixed rate makes the later ones. The other rows are one solve each
// (--benchmark_repetitions=N for more). loggs, sor and gs run under a time limit
// (HBVP_BENCH_LIMIT_S, default 5 s): at the limit their field is what they reached, which the
// counters show.
// hbvp/eps0/tol1e-3 is the default solver stopped at a max relative residual of 1e-3, the
// accuracy the numerical-completeness issue asks of the field (the default is 1e-6).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "../tests/shared_maps.hpp"
#include "../tests/test_logspace_util.hpp"
#include "hbvp/error.hpp"
#include "hbvp/solver.hpp"

namespace {

using namespace hbvp;

double limitSeconds() {
  const char* v = std::getenv("HBVP_BENCH_LIMIT_S");
  return v ? std::atof(v) : 5.0;
}

constexpr int kHbvpRepetitions = 5;

// The first solve of each benchmark in the process, kept across its repetitions.
double firstSolveMs(const std::string& name, double ms) {
  static std::map<std::string, double> first;
  return first.emplace(name, ms).first->second;
}

const OccupancyMap& mapNamed(const testing::SharedMap& sm) {
  static std::map<std::string, std::unique_ptr<OccupancyMap>> cache;
  auto& slot = cache[sm.name];
  if (!slot) slot = std::make_unique<OccupancyMap>(testing::loadSharedMap(sm));
  return *slot;
}

void solveMap(benchmark::State& state, testing::SharedMap sm, Method method, double eps,
              double tolerance) {
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  po.perturbation.direction = {1.0, 0.0};
  const Problem pb = makeProblem(mapNamed(sm), {}, po);
  SolverOptions so;
  so.threads = 1;  // one core (the default is every hardware thread)
  so.method = method;
  if (method != Method::Hbvp) so.time_limit_s = limitSeconds();
  if (tolerance > 0.0) so.tolerance = tolerance;
  Solution sol;
  try {
    for (auto _ : state) {
      sol = solve(pb, so);
      benchmark::DoNotOptimize(sol.field.log_q.data());
    }
  } catch (const Error& e) {
    state.SkipWithError(e.what());
    return;
  }
  state.counters["solve_ms"] = sol.report.time_ms;
  state.counters["first_ms"] =
      firstSolveMs(sm.name + "/" + std::string(toString(method)) + "/" + std::to_string(eps) + "/" +
                       std::to_string(tolerance),
                   sol.report.time_ms);
  state.counters["valid"] = testutil::validFraction(pb, sol.field);
  state.counters["max_rel_res"] = maxRelativeResidual(pb, sol.field);
  state.counters["converged"] = sol.report.converged() ? 1.0 : 0.0;
  state.counters["iterations"] = sol.report.iterations;
  state.counters["levels"] = sol.report.levels;
}

const bool registered = [] {
  for (const testing::SharedMap& sm : testing::sharedMaps()) {
    for (const Method m : {Method::Hbvp, Method::LogGs, Method::Sor, Method::Gs}) {
      auto* b =
          benchmark::RegisterBenchmark((sm.name + "/" + std::string(toString(m)) + "/eps0").c_str(),
                                       solveMap, sm, m, 0.0, 0.0)
              ->Unit(benchmark::kMillisecond)
              ->Iterations(1)
              ->UseRealTime();
      if (m == Method::Hbvp) b->Repetitions(kHbvpRepetitions)->ReportAggregatesOnly(true);
    }
    benchmark::RegisterBenchmark((sm.name + "/hbvp/eps0/tol1e-3").c_str(), solveMap, sm,
                                 Method::Hbvp, 0.0, 1e-3)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime()
        ->Repetitions(kHbvpRepetitions)
        ->ReportAggregatesOnly(true);
    benchmark::RegisterBenchmark((sm.name + "/hbvp/eps1").c_str(), solveMap, sm, Method::Hbvp, 1.0,
                                 0.0)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
