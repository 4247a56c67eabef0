// Linear solvers: ns per cell per GS sweep (lexicographic, red-black) and per V-cycle, HBVP
// time versus GS time to the same update-norm tolerance, and the paper-mode convergence factor
// per V-cycle on the shared Moving AI maps. Times, fed to Google Benchmark as manual time:
// ToTolerance and SharedMap the whole solve (SolveReport::time_ms: setup, cycles, output);
// Sweep and VCycle the finest level's sweeps or cycles alone (LevelReport::time_ms).
//
//   build/bench/bench_solve --benchmark_filter=Sweep
//   build/bench/bench_solve --benchmark_filter=VCycle
//   build/bench/bench_solve --benchmark_filter=ToTolerance
//   build/bench/bench_solve --benchmark_filter=SharedMap
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../tests/shared_maps.hpp"
#include "../tests/solve_support.hpp"
#include "hbvp/solver.hpp"
#include "paper_common.hpp"

namespace {

using namespace hbvp;
using Mask = PaperMultigridOptions::CoarseMask;

// The random-obstacle maps of the bench: square blocks of side 1..4 covering 10% of the map,
// goal at the centre, seed 1.
const Problem& randomProblem(int n) {
  static std::vector<std::pair<int, Problem>> cache;
  for (auto& [size, pb] : cache) {
    if (size == n) return pb;
  }
  cache.emplace_back(n, testing::problemOf(testing::randomBlockMap(n, n, 0.10, 4, 1)));
  return cache.back().second;
}

SolverOptions paperOptions(Mask mask) {
  SolverOptions o;
  o.threads = 1;  // one core (the default is every hardware thread)
  o.method = Method::HbvpPaper;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.paper.coarse_mask = mask;
  o.paper.coarsest_cells = 16;
  return o;
}

void Sweep(benchmark::State& state, Method method) {
  const int n = static_cast<int>(state.range(0));
  const Problem& pb = randomProblem(n);
  SolverOptions o;
  o.threads = 1;
  o.method = method;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = 1e-300;  // never met: run exactly max_iterations sweeps
  o.max_iterations = 20;
  double ns = 0.0;
  int runs = 0;
  for (auto _ : state) {
    const Solution s = solve(pb, o);
    const double sweeps_ms = s.report.per_level.back().time_ms;  // without setup and output
    state.SetIterationTime(sweeps_ms * 1e-3);
    ns += sweeps_ms * 1e6 / (static_cast<double>(o.max_iterations) * n * n);
    ++runs;
  }
  state.counters["ns_per_cell_sweep"] = ns / std::max(1, runs);
}

// One V-cycle of Algorithm 1 lines 7-12 on the finest level (alpha1 = 3, alpha2 = 4), with all
// coarse levels below it (Galerkin levels: 2 sweeps before and after, coarse_sweeps): the
// finest level's time divided by its cycles.
void VCycle(benchmark::State& state, Mask mask) {
  const int n = static_cast<int>(state.range(0));
  const Problem& pb = randomProblem(n);
  SolverOptions o = paperOptions(mask);
  o.tolerance = 1e-300;
  o.paper.max_cycles = 10;
  double ns = 0.0;
  int runs = 0;
  for (auto _ : state) {
    const Solution s = solve(pb, o);
    const LevelReport& fine = s.report.per_level.back();
    const double t = fine.time_ms * 1e-3 / std::max(1, fine.iterations);
    state.SetIterationTime(t);
    ns += t * 1e9 / (static_cast<double>(n) * n);
    ++runs;
    state.counters["fine_cycles"] = fine.iterations;
    state.counters["diverged"] = s.report.reason == StopReason::Diverging;
  }
  state.counters["ns_per_cell_vcycle"] = ns / std::max(1, runs);
}

// Google Benchmark's time column is the mean of the repetitions; the first of a fresh solve
// may also pay for first-touched memory. So the median (median_ms) and the first (first_ms) too.
void timeCounters(benchmark::State& state, const std::vector<double>& ms) {
  state.counters["median_ms"] = bench::median(ms);
  state.counters["first_ms"] = ms.empty() ? 0.0 : ms.front();
}

// Paper HBVP and GS-RB to the same update-norm tolerance (the paper's 1e-3); capped at 2 s
// (time_limit counter = 1: report "> 2 s").
void ToTolerance(benchmark::State& state, Method method, Mask mask) {
  const int n = static_cast<int>(state.range(0));
  const Problem& pb = randomProblem(n);
  SolverOptions o = paperOptions(mask);
  o.method = method;
  o.tolerance = 1e-3;
  o.time_limit_s = 2.0;
  std::vector<double> ms;
  for (auto _ : state) {
    const Solution s = solve(pb, o);
    state.SetIterationTime(s.report.time_ms * 1e-3);
    ms.push_back(s.report.time_ms);
    state.counters["iterations"] = s.report.iterations;
    state.counters["converged"] = s.report.converged();
    state.counters["time_limit"] = s.report.reason == StopReason::TimeLimit;
    state.counters["max_rel_residual"] = s.report.max_relative_residual;
  }
  timeCounters(state, ms);
}

// The same with one hbvp::Solver kept across the repetitions: its levels are rebuilt in
// memory already touched (after the first repetition, which is not timed).
void ToToleranceKept(benchmark::State& state, Mask mask) {
  const int n = static_cast<int>(state.range(0));
  const Problem& pb = randomProblem(n);
  SolverOptions o = paperOptions(mask);
  o.tolerance = 1e-3;
  o.time_limit_s = 2.0;
  Solver solver(o);
  benchmark::DoNotOptimize(solver.solve(pb));
  std::vector<double> ms;
  for (auto _ : state) {
    const Solution s = solver.solve(pb);
    state.SetIterationTime(s.report.time_ms * 1e-3);
    ms.push_back(s.report.time_ms);
    state.counters["iterations"] = s.report.iterations;
    state.counters["converged"] = s.report.converged();
    state.counters["setup_ms"] = s.report.setup_ms;
  }
  timeCounters(state, ms);
}

// A kept Solver solving `problems` in turn, each built outside the timed solve (the first timed
// solve follows an untimed one of the last problem). The problems may differ in how many
// cycles the criterion takes: `cycles_mean` is the mean over the solves.
void keptSolverRotation(benchmark::State& state, Mask mask, const std::vector<Problem>& problems) {
  SolverOptions o = paperOptions(mask);
  o.tolerance = 1e-3;
  o.time_limit_s = 2.0;
  Solver solver(o);
  benchmark::DoNotOptimize(solver.solve(problems.back()));
  std::size_t k = 0;
  std::vector<double> ms;
  int cycles = 0, converged = 0;
  for (auto _ : state) {
    const Solution s = solver.solve(problems[k++ % problems.size()]);
    state.SetIterationTime(s.report.time_ms * 1e-3);
    ms.push_back(s.report.time_ms);
    cycles += s.report.iterations;
    converged += s.report.converged() ? 1 : 0;
    state.counters["setup_ms"] = s.report.setup_ms;
  }
  state.counters["cycles_mean"] = static_cast<double>(cycles) / static_cast<double>(ms.size());
  state.counters["converged"] = converged == static_cast<int>(ms.size());
  timeCounters(state, ms);
}

// A kept Solver following a moving goal: each solve moves the goal one cell along a row, so
// the Solver updates its coarse levels around the two cells that changed. The use the
// kept-Solver figures stand for: a robot replanning to a moving target on its map.
void ToToleranceKeptMovingGoal(benchmark::State& state, Mask mask) {
  const int n = static_cast<int>(state.range(0));
  OccupancyMap map = testing::randomBlockMap(n, n, 0.10, 4, 1);
  std::vector<Problem> problems;
  const Cell start = map.goals.at(0);
  for (int dx = 0; static_cast<int>(problems.size()) < 8 && start.x + dx < n; ++dx) {
    const Cell g{start.x + dx, start.y};
    if (map.cells[g] == Occupancy::Obstacle) continue;
    map.goals = {g};
    problems.push_back(testing::problemOf(map));
  }
  keptSolverRotation(state, mask, problems);
}

// A kept Solver given a different map at every solve: the random maps of seeds 1-8, so each
// solve changes cells all over the map and rebuilds every level, in the memory of the last
// one. The use this stands for: a robot re-planning on a map that its mapper keeps updating.
void ToToleranceKeptNewMap(benchmark::State& state, Mask mask) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Problem> problems;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    problems.push_back(testing::problemOf(testing::randomBlockMap(n, n, 0.10, 4, seed)));
  }
  keptSolverRotation(state, mask, problems);
}

// Paper-mode convergence factor per V-cycle on a shared map (goal: the scen file's longest
// row). Reports the factor of the last cycle and the worst factor after the first cycle.
void SharedMap(benchmark::State& state, const char* name, Mask mask) {
  const Problem pb = makeProblem(testing::loadSharedMap(name), {});
  SolverOptions o = paperOptions(mask);
  o.tolerance = 1e-10;
  o.paper.max_cycles = 30;
  for (auto _ : state) {
    const Solution s = solve(pb, o);
    state.SetIterationTime(s.report.time_ms * 1e-3);
    const std::vector<double>& h = s.report.history;
    double worst = 0.0, last = 0.0;
    for (std::size_t i = 1; i < h.size(); ++i) {
      const double f = h[i] / h[i - 1];
      if (i > 1) worst = std::max(worst, f);
      last = f;
    }
    state.counters["levels"] = s.report.levels;
    state.counters["fine_cycles"] = s.report.iterations;
    state.counters["factor_last"] = last;
    state.counters["factor_worst"] = worst;
    state.counters["diverged"] = s.report.reason == StopReason::Diverging;
    state.counters["converged"] = s.report.converged();
  }
}

// Fixed repetitions: a run that diverges at once reports ~0 s and would otherwise be repeated
// until Google Benchmark's minimum time is reached.
void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(257)->Arg(513)->Arg(1025)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);
}

BENCHMARK_CAPTURE(Sweep, gs_lex, Method::Gs)->Apply(sizes);
BENCHMARK_CAPTURE(Sweep, gs_red_black, Method::GsRedBlack)->Apply(sizes);
BENCHMARK_CAPTURE(VCycle, dilated, Mask::Dilated)->Apply(sizes);
BENCHMARK_CAPTURE(VCycle, galerkin, Mask::Galerkin)->Apply(sizes);
BENCHMARK_CAPTURE(ToTolerance, hbvp_paper_dilated, Method::HbvpPaper, Mask::Dilated)->Apply(sizes);
BENCHMARK_CAPTURE(ToTolerance, hbvp_galerkin, Method::HbvpPaper, Mask::Galerkin)->Apply(sizes);
BENCHMARK_CAPTURE(ToToleranceKept, hbvp_galerkin_kept_solver, Mask::Galerkin)->Apply(sizes);
BENCHMARK_CAPTURE(ToToleranceKept, hbvp_paper_dilated_kept_solver, Mask::Dilated)->Apply(sizes);
BENCHMARK_CAPTURE(ToToleranceKeptMovingGoal, hbvp_galerkin_moving_goal, Mask::Galerkin)
    ->Apply(sizes)
    ->Iterations(8);
BENCHMARK_CAPTURE(ToToleranceKeptNewMap, hbvp_galerkin_new_map, Mask::Galerkin)
    ->Apply(sizes)
    ->Iterations(8);
BENCHMARK_CAPTURE(ToTolerance, hbvp_paper_injection, Method::HbvpPaper, Mask::Injection)
    ->Apply(sizes);
BENCHMARK_CAPTURE(ToTolerance, gs_red_black, Method::GsRedBlack, Mask::Dilated)
    ->Apply(sizes)
    ->Iterations(1);

// Every shared map, with both coarse-mask representations.
const bool kSharedMapsRegistered = [] {
  for (const testing::SharedMap& m : testing::sharedMaps()) {
    for (const auto& [tag, mask] :
         {std::pair{"injection", Mask::Injection}, std::pair{"dilated", Mask::Dilated},
          std::pair{"galerkin", Mask::Galerkin}}) {
      benchmark::RegisterBenchmark(
          ("SharedMap/" + m.name + "/" + tag).c_str(),
          [name = m.name, mask = mask](benchmark::State& st) { SharedMap(st, name.c_str(), mask); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
