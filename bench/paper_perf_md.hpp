#pragma once
// docs/performance.md and the gnuplot input (time vs cells) of bench_paper.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "paper_format.hpp"
#include "paper_report.hpp"
#include "paper_report_data.hpp"

namespace hbvp::bench {

inline void bottleneck(std::ostream& o, const Report& r, const ConvergenceRow& c) {
  const double bw = r.stream.triad_gbs;
  const double cells = static_cast<double>(c.n) * c.n;
  const double cycle_floor_ms = kVCycleBytes * cells / (bw * 1e6);
  const double fmg_floor_ms = cycle_floor_ms * 4.0 / 3.0;
  o << "- **" << c.solver << ", " << c.n << "²**: " << c.reason << " after " << c.fine_iterations
    << " fine-level cycles, " << ms(c.time_ms) << " ms in all ("
    << fmt("%.3g", c.time_ms / fmg_floor_ms) << "x the FMG floor of " << ms(fmg_floor_ms)
    << " ms). ";
  if (c.fine_iterations <= 0 || c.fine_level_ms <= 0) {
    o << (c.reason == "diverging"
              ? "It diverged before its fine-level cycles. Bottleneck: the convergence factor.\n"
              : "No per-cycle data.\n");
    return;
  }
  const double per_cycle = c.fine_level_ms / c.fine_iterations;
  const double cycle_factor = per_cycle / cycle_floor_ms;
  const double implied = kVCycleBytes * cells / (per_cycle * 1e6);
  o << "One fine cycle takes " << ms(per_cycle) << " ms = " << fmt("%.3g", cycle_factor)
    << "x its bandwidth floor (it would stream 119 B/cell at " << fmt("%.3g", implied) << " GB/s, "
    << fmt("%.0f", 100.0 * implied / bw) << "% of the measured triad); the "
    << "cycle count costs another " << c.fine_iterations << "x against one V-cycle per level "
    << "(mean convergence factor " << fmt("%.3g", c.mean_factor) << " per cycle). ";
  std::string verdict;
  if (c.reason == "diverging")
    verdict = "the convergence factor: the V-cycle diverges";
  else if (c.fine_iterations >= cycle_factor)
    verdict = "the convergence factor (cycles needed) more than the cost of a cycle";
  else if (implied >= 0.5 * bw)
    verdict = "memory bandwidth: a cycle already streams at over half the triad bandwidth";
  else
    verdict =
        "latency / in-core work per cell: a cycle runs far below the bandwidth, so it is not "
        "waiting on DRAM throughput but on the dependency chains and branches of the sweeps";
  o << "Bottleneck: " << verdict << ".\n";
}

inline void writePerformanceMd(const std::filesystem::path& file, const Report& r) {
  std::ofstream o(file);
  o << "# Performance: where the solvers stand against the memory system\n\n";
  header(o, r);
  const double bw = r.stream.triad_gbs;
  o << "## Measured bandwidth (one core)\n\n"
    << "STREAM-like loops in the same binary (bench/paper_perf.hpp), " << r.stream.elements
    << " doubles per array (" << fmt("%.0f", r.stream.elements * 8.0 / 1048576)
    << " MiB each, beyond the caches), best of 5, STREAM byte counting (no write-allocate):\n\n"
    << "| kernel | GB/s |\n|---|---|\n"
    << "| copy `c[i] = a[i]` (16 B/element) | " << fmt("%.2f", r.stream.copy_gbs) << " |\n"
    << "| triad `a[i] = b[i] + s c[i]` (24 B/element) | " << fmt("%.2f", bw) << " |\n\n";
  o << "## ns per cell\n\n"
    << "Seed-1 paper environment of side n. Sweeps: a fixed number of sweeps (the tolerance is "
       "never met), the level's `LevelReport::time_ms` (the sweeps alone) / (sweeps x cells); a "
       "sweep streams at least u "
       "(read + write) and the free-node mask, 24 B/cell (red-black too: black row y - 1 is "
       "relaxed right after red row y, one pass over memory). The red-black sweep, the residual, "
       "the transfers and the norms run on vectors of 8, 4 or 2 nodes, compiled for AVX-512, AVX2 "
       "and the baseline, the widest the CPU has (src/kernels/simd.hpp). V-cycles: paper mode, 8 "
       "cycles "
       "on the "
       "finest level, its `LevelReport::time_ms` / (cycles x fine cells), the coarse levels "
       "included; the yardstick is a lower bound of ~119 B per fine cell for one V(1,1) cycle (a "
       "V(3,4) cycle does more sweeps, so the implied figure flatters it).\n\n"
    << "| n | kernel | ns / cell | bytes / cell (lower bound) | implied GB/s | % of triad | runs "
       "|\n|---|---|---|---|---|---|---|\n";
  for (const KernelRow& k : r.kernels) {
    o << "| " << k.n << "² | " << k.kernel << " | " << fmt("%.2f", k.ns_per_cell) << " | "
      << fmt("%.0f", k.bytes_per_cell) << " | " << fmt("%.2f", k.implied_gbs) << " | "
      << fmt("%.0f", 100.0 * k.implied_gbs / bw) << "% | " << k.iterations << " (" << k.reason
      << ") |\n";
  }
  o << "\n## The limit\n\n"
    << "The estimate of the traffic: one V(1,1) cycle streams at least ~119 bytes per fine cell; "
       "at "
       "~20 GB/s one FMG pass costs about 2.3 ms at 513² and 9 ms at 1025². With the triad "
       "bandwidth measured here ("
    << fmt("%.2f", bw)
    << " GB/s), one fine V-cycle costs at least 119 B x cells / bandwidth, and one FMG pass "
       "(one V-cycle per level; the levels add 1/4 + 1/16 + ... = 1/3) 4/3 of that:\n\n"
    << "| n | V-cycle floor (ms) | FMG floor (ms) |\n|---|---|---|\n";
  for (int n : {257, 513, 1025, 2049}) {
    const double c = kVCycleBytes * n * n / (bw * 1e6);
    o << "| " << n << "² | " << ms(c) << " | " << ms(c * 4.0 / 3.0) << " |\n";
  }
  o << "\n## Convergence to the tolerance\n\n"
    << "Paper mode: `UpdateMaxNorm <= 1e-3`; default: its own `RelativeResidual <= 1e-6`. "
       "Factor: geometric mean over the fine-level cycles of history[i] / history[i-1] (the "
       "stopping norm).\n\n"
    << "| n | solver | outcome | time (ms) | fine cycles | mean factor | last factor | fine level "
       "(ms) |\n|---|---|---|---|---|---|---|---|\n";
  for (const ConvergenceRow& c : r.convergence) {
    o << "| " << c.n << "² | " << c.solver << " | " << c.reason << " | " << ms(c.time_ms) << " | "
      << c.fine_iterations << " | " << fmt("%.3g", c.mean_factor) << " | "
      << fmt("%.3g", c.last_factor) << " | " << ms(c.fine_level_ms) << " |\n";
  }
  o << "\n## Bottleneck\n\n"
    << "Judged at the largest size measured: at 257² a level's arrays (about 0.5 MB each) stay "
       "in cache, while at 1025² each array is 8 MB and a level holds about seven of them, so "
       "a cycle streams from DRAM. "
    << "Time = (cycles) x (time per cycle). Against the FMG floor, the first factor is the "
       "convergence factor's share and the second splits into bandwidth (a cycle near the "
       "triad bandwidth) or latency / in-core work (a cycle far below it). Measured:\n\n";
  for (const ConvergenceRow& c : r.convergence) {
    if (c.n == r.convergence.back().n) bottleneck(o, r, c);
  }
  o << "\nEvery number above is regenerated by `bash scripts/bench.sh`; the raw values are in "
       "`docs/data/benchmarks.json` (`stream`, `kernels`, `convergence`).\n";
  o << "\nEverything here runs on one thread. The solve on several threads (the bandwidth of "
       "1 and 2 threads, each kernel's share, a scaling model): [threads.md](threads.md), "
       "`build/test/bench/bench_threads`.\n";
}

/// Data files and a gnuplot script for the log-log plot of time against cells.
inline void writePlot(const std::filesystem::path& work, const std::filesystem::path& png,
                      const Report& r) {
  std::ofstream gp(work / "bench_times.gp");
  gp << "set terminal pngcairo size 1100,750 font ',11'\n"
     << "set output '" << png.string() << "'\n"
     << "set logscale xy\nset grid\nset key left top\nset format xy '10^{%L}'\n"
     << "set xlabel 'cells (n x n)'\nset ylabel 'time (ms)'\n"
     << "set title 'Paper-like environments: median time per method (" << r.cpu << ")'\n"
     << "plot ";
  // One colour per method; the paper's points take the colour of the matching method.
  const std::map<std::string, std::string> colour = {
      {"hbvp_paper", "#7b2cbf"},    {"hbvp_paper_dilated", "#b07cd8"},
      {"sor", "#2a9d8f"},           {"gs", "#e76f51"},
      {"astar_longest", "#e9c46a"}, {"dijkstra", "#264653"},
      {"hbvp_default", "#d00000"},  {"loggs", "#6c757d"}};
  bool first = true;
  for (const MethodSpec& s : methodSpecs()) {
    const std::filesystem::path dat = work / ("times_" + s.id + ".dat");
    std::ofstream d(dat);
    int points = 0;
    for (int n : r.sizes) {
      const Cell3 c = aggregate(r.measurements, "paper", s.id, n);
      if (!c.overBudget() && std::isfinite(c.median_ms)) {
        d << static_cast<double>(n) * n << " " << c.median_ms << "\n";
        ++points;
      }
    }
    if (points == 0) continue;
    gp << (first ? "" : ", \\\n     ") << "'" << dat.string()
       << "' using 1:2 with linespoints lw 2 lc rgb '" << colour.at(s.id) << "' title '" << s.label
       << "'";
    first = false;
  }
  std::ofstream p(work / "times_paper.dat");
  for (const PaperRow& row : paperTable()) {
    p << static_cast<double>(row.n) * row.n << " " << row.hbvp * 1e3 << " " << row.sor * 1e3 << " "
      << row.gs * 1e3 << " " << row.astar * 1e3 << "\n";
  }
  const std::string pd = (work / "times_paper.dat").string();
  const char* names[4] = {"paper HBVP", "paper SOR", "paper GS", "paper A*"};
  const char* ids[4] = {"hbvp_paper", "sor", "gs", "astar_longest"};
  for (int i = 0; i < 4; ++i) {
    gp << ", \\\n     '" << pd << "' using 1:" << i + 2 << " with points pt " << 4 + 2 * i
       << " ps 1.5 lc rgb '" << colour.at(ids[i]) << "' title '" << names[i] << " (2011, Table I)'";
  }
  gp << "\n";
}

}  // namespace hbvp::bench
