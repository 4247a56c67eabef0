// Replanning cost: a warm re-solve after a local edit against a cold solve of the edited map,
// on the 1024-class shared maps (issue: local edit touching <= 1% of cells re-solves in <= 10%
// of a cold solve's time). Edits are obstacle squares dropped on free space, then removed.
//   build/bench/bench_replan --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "../tests/shared_maps.hpp"
#include "hbvp/replan.hpp"

namespace {

using hbvp::Cell;
using hbvp::CellEdit;
using hbvp::EditKind;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The free square of side `side` nearest the map centre (scanning outwards), or side 0.
CellEdit squareOnFreeSpace(const hbvp::Problem& pb, int side) {
  const int cx = pb.width() / 2, cy = pb.height() / 2;
  for (int r = 0; r < std::max(pb.width(), pb.height()); r += 4) {
    for (int dy = -r; dy <= r; dy += 4) {
      for (int dx = -r; dx <= r; dx += 4) {
        const int x0 = cx + dx, y0 = cy + dy;
        if (x0 < 0 || y0 < 0 || x0 + side > pb.width() || y0 + side > pb.height()) continue;
        bool free = true;
        for (int y = y0; y < y0 + side && free; ++y)
          for (int x = x0; x < x0 + side && free; ++x) free = pb.nodes(x, y) == hbvp::Node::Free;
        if (free) return {EditKind::Obstacle, {x0, y0}, {x0 + side - 1, y0 + side - 1}};
      }
    }
  }
  return {EditKind::Obstacle, {0, 0}, {-1, -1}};
}

void Replan(benchmark::State& state, const std::string& name) {
  const double fraction = static_cast<double>(state.range(0)) / 1000.0;  // of all cells
  const hbvp::OccupancyMap map = hbvp::testing::loadSharedMap(name);
  hbvp::Replanner planner(map, {});
  const int side = std::max(1, static_cast<int>(std::sqrt(fraction * map.width() * map.height())));
  const CellEdit add = squareOnFreeSpace(planner.problem(), side);
  if (add.max.x < add.min.x) {
    state.SkipWithError("no free square of that size");
    return;
  }
  CellEdit remove = add;
  remove.kind = EditKind::Free;
  // A cold solve both ways: hbvp::solve() (fresh memory, the yardstick) and a Solver
  // kept across solves, as the Replanner keeps its own (same levels, no first-touch faults).
  hbvp::Solver kept;
  benchmark::DoNotOptimize(kept.solve(planner.problem()));
  double warm_ms = 0.0, cold_ms = 0.0, kept_ms = 0.0;
  int warm = 0, runs = 0;
  for (auto _ : state) {
    for (const CellEdit& e : {add, remove}) {
      const hbvp::ReplanReport r = planner.apply(std::span<const CellEdit>(&e, 1));
      warm_ms += r.time_ms;
      warm += r.warm;
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(hbvp::solve(planner.problem()));
      cold_ms += msSince(t0);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(kept.solve(planner.problem()));
      kept_ms += msSince(t1);
      ++runs;
    }
    state.SetIterationTime(warm_ms / 1000.0 / runs);
  }
  state.counters["edit_cells"] = static_cast<double>(side) * side;
  state.counters["edit_fraction"] = static_cast<double>(side) * side / (map.width() * map.height());
  state.counters["replan_ms"] = warm_ms / runs;
  state.counters["cold_ms"] = cold_ms / runs;
  state.counters["cold_kept_ms"] = kept_ms / runs;
  state.counters["ratio"] = warm_ms / cold_ms;
  state.counters["ratio_kept"] = warm_ms / kept_ms;
  state.counters["warm"] = static_cast<double>(warm) / runs;
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"Milan_1_1024", "willow_garage"}) {
    // Edit size in thousandths of the map's cells: 0.1%, 1%, 5%.
    benchmark::RegisterBenchmark((std::string("Replan/") + name).c_str(), Replan, std::string(name))
        ->Arg(1)
        ->Arg(10)
        ->Arg(50)
        ->Iterations(1)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
