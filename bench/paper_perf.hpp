#pragma once
// Where the solvers stand against the memory system: a STREAM-like copy/triad on one core,
// ns per cell per sweep / V-cycle, and the convergence of the V-cycles (docs/performance.md).
#include <cstddef>
#include <string>
#include <vector>

#include "hbvp/environment.hpp"
#include "paper_common.hpp"

namespace hbvp::bench {

struct StreamResult {
  std::size_t elements = 0;
  double copy_gbs = 0.0;   // 16 bytes per element (STREAM counting: no write-allocate)
  double triad_gbs = 0.0;  // 24 bytes per element
};

/// Best of `reps` passes over arrays of `n` doubles each (3 arrays), single thread.
inline StreamResult measureStream(std::size_t n, int reps) {
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.0);
  double best_copy = 1e300, best_triad = 1e300;
  const double s = 3.0;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    double* __restrict cp = c.data();
    const double* __restrict ap = a.data();
    for (std::size_t i = 0; i < n; ++i) cp[i] = ap[i];
    best_copy = std::min(best_copy, msSince(t0));
    t0 = Clock::now();
    double* __restrict at = a.data();
    const double* __restrict bp = b.data();
    const double* __restrict cq = c.data();
    for (std::size_t i = 0; i < n; ++i) at[i] = bp[i] + s * cq[i];
    best_triad = std::min(best_triad, msSince(t0));
  }
  // Keep the results observable so the loops are not removed.
  volatile double sink = a[n / 2] + c[n / 3];
  (void)sink;
  StreamResult out;
  out.elements = n;
  out.copy_gbs = 16.0 * static_cast<double>(n) / (best_copy * 1e6);
  out.triad_gbs = 24.0 * static_cast<double>(n) / (best_triad * 1e6);
  return out;
}

struct KernelRow {
  int n = 0;
  std::string kernel;
  double ns_per_cell = 0.0;     // per sweep or per fine-level V-cycle
  double bytes_per_cell = 0.0;  // lower bound of the traffic of one sweep / cycle
  double implied_gbs = 0.0;     // bytes_per_cell / ns_per_cell
  int iterations = 0;
  std::string reason;
};

/// Traffic lower bounds: a sweep reads and writes u and reads the free-node mask (3 x 8 B); a
/// V(1,1) cycle streams >= ~119 B per fine cell (the estimate, kept as the yardstick).
inline constexpr double kSweepBytes = 24.0;
inline constexpr double kVCycleBytes = 119.0;

inline Problem perfProblem(int n) {
  EnvironmentOptions eo;
  eo.width = eo.height = n;
  eo.seed = 1;
  return makeProblem(randomEnvironment(eo), {});
}

/// Fixed-count sweeps of GS / GS-RB / SOR and fixed-count paper-mode V-cycles on the seed-1
/// paper environment of side n.
inline std::vector<KernelRow> measureKernels(int n) {
  const Problem pb = perfProblem(n);
  const double cells = static_cast<double>(n) * n;
  std::vector<KernelRow> rows;
  const struct {
    Method m;
    const char* name;
  } sweeps[] = {{Method::Gs, "GS sweep (lexicographic)"},
                {Method::GsRedBlack, "GS sweep (red-black)"},
                {Method::Sor, "SOR sweep"}};
  for (const auto& sw : sweeps) {
    SolverOptions o = stationaryOptions(sw.m, 0.0);
    o.tolerance = 1e-300;  // never met: exactly max_iterations sweeps
    o.max_iterations = n >= 1025 ? 10 : 30;
    const Solution s = solve(pb, o);
    // Red-black relaxes black row y - 1 right after red row y (kernel::fusedRedBlack), so it
    // streams u and the mask once per sweep, as the lexicographic sweep does.
    const double bytes = kSweepBytes;
    KernelRow r{n,
                sw.name,
                s.report.per_level.back().time_ms * 1e6 / (s.report.iterations * cells),
                bytes,
                0.0,
                s.report.iterations,
                std::string(toString(s.report.reason))};
    r.implied_gbs = r.bytes_per_cell / r.ns_per_cell;
    rows.push_back(r);
  }
  for (const auto mask :
       {PaperMultigridOptions::CoarseMask::Injection, PaperMultigridOptions::CoarseMask::Dilated}) {
    SolverOptions o = paperHbvpOptions(0.0);
    o.paper.coarse_mask = mask;
    o.tolerance = 1e-300;
    o.paper.max_cycles = 8;
    const Solution s = solve(pb, o);
    const LevelReport& fine = s.report.per_level.back();
    KernelRow r{n,
                mask == PaperMultigridOptions::CoarseMask::Injection
                    ? "paper V(3,4) cycle, injected masks"
                    : "paper V(3,4) cycle, dilated masks",
                fine.time_ms * 1e6 / (std::max(1, fine.iterations) * cells),
                kVCycleBytes,
                0.0,
                fine.iterations,
                std::string(toString(s.report.reason))};
    r.implied_gbs = r.bytes_per_cell / r.ns_per_cell;
    rows.push_back(r);
  }
  return rows;
}

struct ConvergenceRow {
  int n = 0;
  std::string solver;
  double time_ms = 0.0;
  int fine_iterations = 0;
  double mean_factor = 0.0;  // geometric mean of history[i] / history[i-1]
  double last_factor = 0.0;
  std::string reason;
  double fine_level_ms = 0.0;
};

inline ConvergenceRow convergence(int n, const std::string& name, const SolverOptions& o) {
  const Problem pb = perfProblem(n);
  ConvergenceRow c{n, name, 0.0, 0, 0.0, 0.0, "", 0.0};
  try {
    const auto t0 = Clock::now();
    const Solution s = solve(pb, o);
    c.time_ms = msSince(t0);
    c.fine_iterations = s.report.iterations;
    c.reason = std::string(toString(s.report.reason));
    if (!s.report.per_level.empty()) c.fine_level_ms = s.report.per_level.back().time_ms;
    const std::vector<double>& h = s.report.history;
    double logsum = 0.0;
    int k = 0;
    for (std::size_t i = 1; i < h.size(); ++i) {
      if (h[i - 1] > 0 && h[i] > 0 && std::isfinite(h[i]) && std::isfinite(h[i - 1])) {
        logsum += std::log(h[i] / h[i - 1]);
        ++k;
        c.last_factor = h[i] / h[i - 1];
      }
    }
    c.mean_factor = k ? std::exp(logsum / k) : 0.0;
  } catch (const std::exception& e) {
    c.reason = std::string("error: ") + e.what();
  }
  return c;
}

}  // namespace hbvp::bench
