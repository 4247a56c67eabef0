// SolverOptions::threads: the default solve (fresh hbvp::solve, as the CLI runs it, and a
// Solver that keeps its memory), and the validity check, at each thread count, measured side by
// side in one process (the counts alternate within each repetition; medians), on every shared
// map and on generated families; and the machine's memory bandwidth (a triad) at each count,
// the ceiling for kernels that stream the levels through memory.
//   build/test/bench/bench_threads                   1 and 2 threads, everything
//   build/test/bench/bench_threads --threads 1,2,4,8,16 --repeat 7
//   build/test/bench/bench_threads --quick           shared maps of 1M cells or more, 1025^2 maps
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "../tests/shared_maps.hpp"
#include "bench_timing.hpp"
#include "hbvp/environment.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/solver.hpp"

namespace {

using namespace hbvp;

using bench::median;
using bench::timeMs;

struct Case {
  std::string name;
  std::function<OccupancyMap()> make;
};

std::vector<Case> cases(bool quick) {
  std::vector<Case> out;
  for (const testing::SharedMap& m : testing::sharedMaps()) {
    if (quick && m.name != "willow_garage" && m.name != "Milan_1_1024" && m.name != "large_mine" &&
        m.name != "small_mine") {
      continue;
    }
    out.push_back({m.name, [m] { return testing::loadSharedMap(m); }});
  }
  // At 2049^2 only the families the q-space FMG or an exact elimination takes: there the others
  // fall to the log-space solver (docs/map-families.md), whose band sweep runs on one thread
  // for tens of seconds.
  const std::vector<int> sizes = quick ? std::vector<int>{1025} : std::vector<int>{513, 1025, 2049};
  for (int n : sizes) {
    const std::string s = std::to_string(n);
    out.push_back({"paper random " + s,
                   [n] { return randomEnvironment({.width = n, .height = n, .seed = 1}); }});
    out.push_back({"maze 3 " + s, [n] {
                     return generateMaze({.width = n, .height = n, .seed = 1, .corridor = 3});
                   }});
    if (n > 1025) continue;
    out.push_back(
        {"cave " + s, [n] { return generateCave({.width = n, .height = n, .seed = 1}); }});
    out.push_back({"clutter 10% " + s, [n] {
                     return generateClutter({.width = n, .height = n, .seed = 1, .density = 0.1});
                   }});
    out.push_back(
        {"rooms " + s, [n] { return generateRooms({.width = n, .height = n, .seed = 1}); }});
    out.push_back({"warehouse " + s,
                   [n] { return generateWarehouse({.width = n, .height = n, .seed = 1}); }});
  }
  return out;
}

// Best of 5 triads a = b + s c over 3 x 64 MiB, split into one contiguous part per thread: GB/s.
double triadGbPerS(int threads) {
  const std::size_t n = std::size_t{8} << 20;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const double ms = timeMs([&] {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) {
        pool.emplace_back([&, t] {
          const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
          for (std::size_t i = lo; i < hi; ++i) a[i] = b[i] + 0.5 * c[i];
        });
      }
      for (std::thread& th : pool) th.join();
    });
    best = std::min(best, ms);
  }
  return 3.0 * 8.0 * static_cast<double>(n) / (best * 1e-3) / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hbvp: the default solve at each thread count"};
  std::vector<int> counts = {1, 2};
  int repeat = 5;
  bool quick = false;
  double slow_s = 3.0;
  app.add_option("--threads", counts, "Thread counts, first the baseline")->delimiter(',');
  app.add_option("--repeat", repeat, "Runs per count (median)")->check(CLI::PositiveNumber);
  app.add_option("--slow", slow_s, "Maps whose first solve takes longer: measured once (s)");
  app.add_flag("--quick", quick, "Shared maps of 1M cells or more and 1025^2 maps only");
  CLI11_PARSE(app, argc, argv);
  for (int t : counts) {
    if (t < 1) {
      std::fprintf(stderr, "bench_threads: error: --threads %d: counts must be >= 1\n", t);
      return 2;
    }
  }
  std::printf("hardware threads: %u\n\n", std::thread::hardware_concurrency());
  std::printf("| memory triad | GB/s | vs %d thread(s) |\n|---|---|---|\n", counts[0]);
  const double base_bw = triadGbPerS(counts[0]);
  for (int t : counts) {
    const double bw = t == counts[0] ? base_bw : triadGbPerS(t);
    std::printf("| %d threads | %.1f | %.2fx |\n", t, bw, bw / base_bw);
  }
  std::printf("\nmedians of %d, ms; speed-up = time at %d thread(s) / time at the count\n\n",
              repeat, counts[0]);
  std::printf(
      "| map | cells | path | count | fresh solve | speed-up | Solver reused | speed-up "
      "| validity check | speed-up |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases(quick)) {
    const OccupancyMap map = c.make();
    const Problem problem = makeProblem(map, map.goals);
    std::vector<std::vector<double>> fresh(counts.size()), reused(counts.size()),
        check(counts.size());
    std::vector<Solver> solvers;
    for (int t : counts) {
      SolverOptions o;
      o.threads = t;
      solvers.emplace_back(o);
    }
    Solution first;
    int reps = repeat;
    for (int r = 0; r < reps; ++r) {
      for (std::size_t k = 0; k < counts.size(); ++k) {
        SolverOptions o;
        o.threads = counts[k];
        Solution s;
        fresh[k].push_back(timeMs([&] { s = solve(problem, o); }));
        if (r == 0) solvers[k].solve(problem);  // the memory it keeps, first touched
        reused[k].push_back(timeMs([&] { solvers[k].solve(problem); }));
        check[k].push_back(timeMs([&] { checkValidity(problem, s.field, counts[k]); }));
        if (r == 0 && k == 0) {
          first = std::move(s);
          if (fresh[0][0] > slow_s * 1e3) reps = 1;
        } else if (r == 0 &&
                   std::memcmp(first.field.log_q.values().data(), s.field.log_q.values().data(),
                               s.field.log_q.values().size() * sizeof(double)) != 0) {
          std::fprintf(stderr, "bench_threads: %s: the field at %d threads differs\n",
                       c.name.c_str(), counts[k]);
          return 1;
        }
      }
    }
    const std::string path_name(toString(first.report.path));
    const char* path = path_name.c_str();
    for (std::size_t k = 0; k < counts.size(); ++k) {
      std::printf("| %s | %zu | %s | %d | %.1f | %.2fx | %.1f | %.2fx | %.1f | %.2fx |\n",
                  c.name.c_str(), map.cells.size(), path, counts[k], median(fresh[k]),
                  median(fresh[0]) / median(fresh[k]), median(reused[k]),
                  median(reused[0]) / median(reused[k]), median(check[k]),
                  median(check[0]) / median(check[k]));
    }
    std::fflush(stdout);
  }
  return 0;
}
