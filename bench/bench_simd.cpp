// The vector kernels at each width this CPU runs (src/kernels/simd.hpp: 8 lanes with AVX-512,
// 4 with AVX2, 2 with SSE2), side by side in one process: every round solves once at each
// width in turn, so the widths share the machine's state (the VM's speed drifts between
// processes and over minutes). Counters: the median per width, ms_8, ms_4, ms_2 (ns per cell
// for the sweeps), and its ratio to the widest width's, ratio_4 and ratio_2. Every width gives
// the same field (test_simd_widths); these are the speeds of the machines that run each.
//
//   build/bench/bench/bench_simd
#include <benchmark/benchmark.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "../tests/shared_maps.hpp"
#include "../tests/solve_support.hpp"
#include "hbvp/solver.hpp"
#include "kernels/simd.hpp"
#include "paper_common.hpp"

namespace {

using namespace hbvp;
namespace simd = hbvp::detail::simd;

constexpr int kRounds = 7;

// kRounds rounds of `run` at every width (the value it returns: a time), then the counters.
// The benchmark's own time is the widest width's.
void compareWidths(benchmark::State& state, const std::function<double()>& run) {
  const std::vector<int> ws = simd::runnableLanes();
  for (auto _ : state) {
    std::vector<std::vector<double>> t(ws.size());
    for (int round = 0; round < kRounds; ++round) {
      for (std::size_t k = 0; k < ws.size(); ++k) {
        simd::setLanes(ws[k]);
        t[k].push_back(run());
      }
    }
    simd::setLanes(simd::widestLanes());
    const double widest = bench::median(t[0]);
    state.SetIterationTime(widest * 1e-3);
    for (std::size_t k = 0; k < ws.size(); ++k) {
      const double m = bench::median(t[k]);
      state.counters["ms_" + std::to_string(ws[k])] = m;
      if (k > 0) state.counters["ratio_" + std::to_string(ws[k])] = m / widest;
    }
  }
}

// The bench_solve random maps: blocks of side 1..4 covering 10%, goal at the centre, seed 1.
Problem randomProblem(int n) {
  return testing::problemOf(testing::randomBlockMap(n, n, 0.10, 4, 1));
}

// The 513^2 target's solve: paper mode with Galerkin levels to the paper's 1e-3, fresh each time.
void PaperSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem pb = randomProblem(n);
  SolverOptions o;
  o.threads = 1;  // one core (the default is every hardware thread)
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = 1e-3;
  o.method = Method::HbvpPaper;
  o.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Galerkin;
  o.paper.coarsest_cells = 16;
  compareWidths(state, [&] { return solve(pb, o).report.time_ms; });
}

// Red-black sweeps on the finest level alone (ns per cell per sweep; the counters say ms_ but
// hold ns per cell here).
void RedBlackSweep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem pb = randomProblem(n);
  SolverOptions o;
  o.threads = 1;
  o.method = Method::GsRedBlack;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = 1e-300;  // never met: exactly max_iterations sweeps
  o.max_iterations = 20;
  compareWidths(state, [&] {
    const double ms = solve(pb, o).report.per_level.back().time_ms;
    return ms * 1e6 / (static_cast<double>(o.max_iterations) * n * n);
  });
}

// The default solver (eps = 0, relative residual 1e-6) on a shared map.
void DefaultSolve(benchmark::State& state, const std::string& name) {
  const Problem pb = makeProblem(testing::loadSharedMap(name), {});
  compareWidths(state, [&] { return solve(pb).report.time_ms; });
}

const bool registered = [] {
  benchmark::RegisterBenchmark("PaperSolve", PaperSolve)
      ->Arg(257)
      ->Arg(513)
      ->Arg(1025)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  benchmark::RegisterBenchmark("RedBlackSweep", RedBlackSweep)
      ->Arg(513)
      ->Arg(1025)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  for (const char* name :
       {"umass", "Berlin_0_512", "random512-10-0", "Milan_1_1024", "willow_garage", "large_maze"}) {
    benchmark::RegisterBenchmark(
        ("DefaultSolve/" + std::string(name)).c_str(),
        [name = std::string(name)](benchmark::State& st) { DefaultSolve(st, name); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
