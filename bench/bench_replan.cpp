// Replanning cost: a warm re-solve after a local edit against a cold solve of the edited map,
// on the 1024-class shared maps (issue: local edit touching <= 1% of cells re-solves in <= 10%
// of a cold solve's time). Edits are obstacle squares dropped on free space, then removed:
// Replan near the map centre, ReplanScattered at random free cells. `moved` is the share of
// the reachable cells whose ln q the step moved by more than 0.01: a part of the field any
// re-solve has to recompute. (Not 1e-6: a default solve, to a relative residual of 1e-6,
// differs from one to 1e-11 by up to 4e-4 in ln q on Milan_1_1024 and 1e-3 on willow_garage,
// and by more than 1e-4 on most cells, so smaller moves are mostly the solver's own error.)
//   build/bench/bench_replan --benchmark_counters_tabular=true
// ReplanScattered's `local_bound` is each step's finest-level cycle time scaled by `moved`,
// against the cold solve: the ratio a re-solve would reach if its cycles touched only the cells
// that move and nothing else cost anything (docs/online-planning.md, "Why the target is
// blocked"); `rest` is the step's time outside those cycles, against the same cold solve.
// HBVP_BENCH_VERBOSE=1 also prints each scattered step (cycles, warm, times) to stderr.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "../tests/shared_maps.hpp"
#include "hbvp/replan.hpp"
#include "paper_common.hpp"

namespace {

using hbvp::Cell;
using hbvp::CellEdit;
using hbvp::EditKind;
using hbvp::bench::median;
using hbvp::bench::msSince;

/// The share of the cells reachable before or after whose ln q moved by more than `tol`
/// (a cell reachable on one side only counts as moved).
double movedFraction(const hbvp::Field& before, const hbvp::Field& after, double tol) {
  std::size_t reachable = 0, moved = 0;
  for (std::size_t i = 0; i < before.log_q.size(); ++i) {
    const double a = before.log_q.values()[i], b = after.log_q.values()[i];
    const bool fa = std::isfinite(a), fb = std::isfinite(b);
    if (!fa && !fb) continue;
    ++reachable;
    moved += fa != fb || std::abs(a - b) > tol;
  }
  return reachable == 0 ? 0.0 : static_cast<double>(moved) / static_cast<double>(reachable);
}

constexpr double kMoved = 0.01;  // in ln q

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
  double warm_ms = 0.0, cold_ms = 0.0, kept_ms = 0.0, moved = 0.0;
  int warm = 0, runs = 0;
  for (auto _ : state) {
    for (const CellEdit& e : {add, remove}) {
      const hbvp::Field before = planner.field();
      const hbvp::ReplanReport r = planner.apply(std::span<const CellEdit>(&e, 1));
      warm_ms += r.time_ms;
      warm += r.warm;
      moved += movedFraction(before, planner.field(), kMoved);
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
  state.counters["moved"] = moved / runs;
}

/// A free square of side `side` at a random cell reachable now (its top-left corner drawn
/// uniformly), at least `side` cells from every goal; side 0 if none was found.
CellEdit randomFreeSquare(const hbvp::Problem& pb, const hbvp::Field& field, int side,
                          std::mt19937& rng) {
  std::uniform_int_distribution<int> ux(0, pb.width() - side), uy(0, pb.height() - side);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const int x0 = ux(rng), y0 = uy(rng);
    bool ok = true;
    for (int y = y0 - side; y < y0 + 2 * side && ok; ++y) {
      for (int x = x0 - side; x < x0 + 2 * side && ok; ++x) {
        if (!pb.nodes.contains({x, y})) continue;
        const bool inside = x >= x0 && x < x0 + side && y >= y0 && y < y0 + side;
        ok = pb.nodes(x, y) != hbvp::Node::Goal &&
             (!inside || (pb.nodes(x, y) == hbvp::Node::Free && std::isfinite(field.log_q(x, y))));
      }
    }
    if (ok) return {EditKind::Obstacle, {x0, y0}, {x0 + side - 1, y0 + side - 1}};
  }
  return {EditKind::Obstacle, {0, 0}, {-1, -1}};
}

// Eight squares of 0.1% of the cells, each dropped at a random free cell and removed again
// (seed 7): the spread of the ratio over edit positions, which the central edit of Replan
// does not show. Per step, warm against a cold solve by a kept Solver (the same levels, no
// first-touch faults: the stricter yardstick).
void ReplanScattered(benchmark::State& state, const std::string& name) {
  const hbvp::OccupancyMap map = hbvp::testing::loadSharedMap(name);
  hbvp::Replanner planner(map, {});
  const int side = std::max(1, static_cast<int>(std::sqrt(0.001 * map.width() * map.height())));
  hbvp::Solver kept;
  benchmark::DoNotOptimize(kept.solve(planner.problem()));
  std::mt19937 rng(7);
  std::vector<double> ratios, moved, bounds, rests;
  double warm_ms = 0.0, kept_ms = 0.0, warm_cycles = 0.0, cold_cycles = 0.0;
  int warm = 0;
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) {
      const CellEdit add = randomFreeSquare(planner.problem(), planner.field(), side, rng);
      if (add.max.x < add.min.x) {
        state.SkipWithError("no free square of that size");
        return;
      }
      CellEdit remove = add;
      remove.kind = EditKind::Free;
      for (const CellEdit& e : {add, remove}) {
        const hbvp::Field before = planner.field();
        const hbvp::ReplanReport r = planner.apply(std::span<const CellEdit>(&e, 1));
        const auto t0 = std::chrono::steady_clock::now();
        const hbvp::Solution cold = kept.solve(planner.problem());
        const double ms = msSince(t0);
        ratios.push_back(r.time_ms / ms);
        moved.push_back(movedFraction(before, planner.field(), kMoved));
        // The finest level's cycles (per_level is coarsest first), against the rest of the step.
        const double cycles_ms = r.solve.per_level.empty() ? 0.0 : r.solve.per_level.back().time_ms;
        bounds.push_back(moved.back() * cycles_ms / ms);
        rests.push_back((r.time_ms - cycles_ms) / ms);
        if (std::getenv("HBVP_BENCH_VERBOSE") != nullptr) {
          std::fprintf(
              stderr,
              "%s (%d,%d): %d cycles, warm %d, %.1f ms (setup %.1f, fine cycles %.1f); cold %d "
              "cycles %.1f ms; moved %.3f\n",
              hbvp::toString(e.kind).data(), e.min.x, e.min.y, r.solve.iterations,
              static_cast<int>(r.warm), r.time_ms, r.solve.setup_ms, cycles_ms,
              cold.report.iterations, ms, moved.back());
        }
        warm_ms += r.time_ms;
        warm += r.warm;
        kept_ms += ms;
        warm_cycles += r.solve.iterations;
        cold_cycles += cold.report.iterations;
      }
    }
    state.SetIterationTime(warm_ms / 1000.0 / static_cast<double>(ratios.size()));
  }
  const auto n = static_cast<double>(ratios.size());
  state.counters["replan_ms"] = warm_ms / n;
  state.counters["cold_kept_ms"] = kept_ms / n;
  state.counters["ratio_kept"] = warm_ms / kept_ms;
  state.counters["ratio_median"] = median(ratios);
  state.counters["ratio_min"] = *std::min_element(ratios.begin(), ratios.end());
  state.counters["ratio_max"] = *std::max_element(ratios.begin(), ratios.end());
  state.counters["moved_median"] = median(moved);
  state.counters["moved_min"] = *std::min_element(moved.begin(), moved.end());
  state.counters["local_bound_median"] = median(bounds);
  state.counters["rest_median"] = median(rests);
  state.counters["warm_cycles"] = warm_cycles / n;
  state.counters["cold_cycles"] = cold_cycles / n;
  state.counters["warm"] = warm / n;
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
    benchmark::RegisterBenchmark((std::string("ReplanScattered/") + name).c_str(), ReplanScattered,
                                 std::string(name))
        ->Iterations(1)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
