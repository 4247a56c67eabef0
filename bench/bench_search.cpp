// Search and path-extraction timings on the shared Moving AI maps:
//  - AStarLongest:   A* (8-connected octile) for each map's longest scen row
//  - DijkstraField:  full Dijkstra field from that row's goal (navfn-like)
//  - Streamline:     streamline extraction for that row on the Dijkstra descent field
//  - Validity, Clearance: checkValidity and the distance transform on the full map
// Run: build/bench/bench_search [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "../tests/shared_maps.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/path.hpp"
#include "hbvp/search.hpp"

namespace {

using namespace hbvp;

struct Case {
  Problem problem;
  hbvp::io::ScenarioRow longest;
  Field descent;  // l = -0.05 * Dijkstra distance
};

const Case& load(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Case>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Case>();
    const std::string file = hbvp::testing::sharedMapPath(hbvp::testing::sharedMap(name).file);
    const OccupancyMap map = hbvp::io::readMovingAiMap(file);
    const auto rows = hbvp::io::readScenario(file + ".scen");
    slot->longest = *std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return a.optimal_length < b.optimal_length;
    });
    const Cell g = slot->longest.goal;
    slot->problem = makeProblem(map, std::span<const Cell>(&g, 1));
    const Grid<double> d = dijkstraField(slot->problem);
    slot->descent.log_q = Grid<double>(d.width(), d.height());
    for (std::size_t i = 0; i < d.size(); ++i) {
      slot->descent.log_q.values()[i] = std::isinf(d.values()[i])
                                            ? -std::numeric_limits<double>::infinity()
                                            : -0.05 * d.values()[i];
    }
  }
  return *slot;
}

void AStarLongest(benchmark::State& state, std::string name) {
  const Case& c = load(name);
  SearchResult r;
  for (auto _ : state) {
    r = astar(c.problem, c.longest.start, c.longest.goal);
    benchmark::DoNotOptimize(r.length);
  }
  state.counters["length"] = r.length;
  state.counters["optimal"] = c.longest.optimal_length;
  state.counters["expanded"] = static_cast<double>(r.expanded);
}

void DijkstraFull(benchmark::State& state, std::string name) {
  const Case& c = load(name);
  for (auto _ : state) benchmark::DoNotOptimize(dijkstraField(c.problem).data());
  state.counters["cells"] = static_cast<double>(c.problem.nodes.size());
}

void Streamline(benchmark::State& state, std::string name) {
  const Case& c = load(name);
  StreamlineResult r;
  for (auto _ : state) {
    r = traceStreamline(c.problem, c.descent, centre(c.longest.start));
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["points"] = static_cast<double>(r.points.size());
  state.counters["reached"] = r.reached() ? 1.0 : 0.0;
  state.counters["length"] = measurePath(r.points, clearanceMap(c.problem)).length_cells;
}

void Validity(benchmark::State& state, std::string name) {
  const Case& c = load(name);
  for (auto _ : state) benchmark::DoNotOptimize(checkValidity(c.problem, c.descent).valid_cells);
}

void Clearance(benchmark::State& state, std::string name) {
  const Case& c = load(name);
  for (auto _ : state) benchmark::DoNotOptimize(clearanceMap(c.problem).data());
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string& m : hbvp::testing::sharedMapNames({hbvp::testing::MapKind::MovingAi})) {
    benchmark::RegisterBenchmark(("AStarLongest/" + m).c_str(), AStarLongest, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DijkstraField/" + m).c_str(), DijkstraFull, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Streamline/" + m).c_str(), Streamline, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Validity/" + m).c_str(), Validity, m)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Clearance/" + m).c_str(), Clearance, m)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
