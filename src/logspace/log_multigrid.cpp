// Method::Hbvp (the default): the log-space solver with multiplicative
// correction. Outline (docs/numerics.md has the reasoning and the measurements):
//  1. Band sweep (log_bands.hpp): from the goals outwards, well-scaled linear solves on bands
//     of cells give l = ln q to ~1e-7 relative residual, whatever the range of q.
//  2. Polish cycles: build the w-system (I - B) d = r at l over all reachable cells
//     (w_system.hpp), whose right-hand side r is the relative residual of eq. (2); solve it by
//     BiCGStab preconditioned with the aggregation multigrid V-cycle (w_amg.hpp);
//     l <- l + ln(1 + d). The w-system is linear and exact: the new relative residual is the
//     inner solver's residual divided by 1 + d, so a cycle contracts as far as the inner solve.
// A warm start (replanning) skips step 1: l comes from the previous field, and the polish
// cycles alone converge when the edit changed l only locally; otherwise the caller solves
// cold (the default solver, solver.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hbvp/reachability.hpp"
#include "logspace/log_bands.hpp"
#include "logspace/log_common.hpp"
#include "logspace/log_workspace.hpp"
#include "logspace/logspace.hpp"

namespace hbvp::detail {
namespace {

// 1 + d is clamped to at least this before the log: a step may shrink q by at most 20x, so a
// poor inner solve cannot produce NaN or throw cells to -inf.
constexpr double kFloor = 0.05;
constexpr int kMaxKrylovPerCycle = 400;
// A polish solve stops after this many BiCGStab iterations that found no iterate with a smaller
// predicted residual, and keeps its best (w_krylov.hpp, KrylovOptions::stall).
constexpr int kKrylovStall = 100;
// A warm start is worth it only while it is much cheaper than the cold path: it gets a few
// short cycles and must be near the tolerance after three, else the cold path takes over.
constexpr int kWarmKrylovPerCycle = 60;
// Warm starts whose polish has not converged after this many cycles re-solve cold: the edit
// moved l by more than a few cycles can follow (each may shrink q by at most 1 / kFloor).
constexpr int kMaxWarmCycles = 6;

// The estimate `l` (the band sweep's field, or a warm start's) as the solve's answer, without
// the cycles' system and preconditioner (0.4 s to set up on a 1025^2 clutter map): where it
// already meets the stopping rule (`reason` Converged, `residual` its relative residual), or
// where a time limit or an interrupt stopped the solve first (TimeLimit; ln q = -inf where no
// band reached).
Solution fromEstimate(const Problem& problem, const LogScratch& s, const std::vector<double>& l,
                      const SolverOptions& options, const Stopwatch& clock, const BandStats& bands,
                      StopReason reason, double residual) {
  Solution sol{unpadField(s.pp, l), {}};
  SolveReport& rep = sol.report;
  rep.method = Method::Hbvp;
  rep.path = SolvePath::LogSpace;
  rep.criterion = options.criterion;
  rep.reason = reason;
  rep.max_relative_residual = residual;
  rep.residual = residual;
  if (reason == StopReason::Converged) rep.history = {residual};
  rep.time_ms = clock.ms();
  rep.per_level.push_back(
      {problem.width(), problem.height(), bands.krylov_iterations, rep.residual, rep.time_ms});
  return sol;
}

Solution stopped(const Problem& problem, const LogScratch& s, const std::vector<double>& l,
                 const SolverOptions& options, const Stopwatch& clock, const BandStats& bands) {
  return fromEstimate(problem, s, l, options, clock, bands, StopReason::TimeLimit,
                      maxRelativeResidualPadded(s.pp, l));
}

/// One Gauss-Seidel sweep of eq. (2) in log space over the unknowns of `sys`, goal side first
/// (the reverse of their numbering), in `padded` (which holds l on those cells on return, as
/// `l` does). Returns max |change of l|.
double downwindSweep(const PaddedProblem& pp, const WSystem& sys, std::vector<double>& l,
                     std::vector<double>& padded) {
  const std::size_t n = sys.n;
  for (std::size_t j = 0; j < n; ++j) padded[sys.cell[j]] = l[j];
  double change = 0.0;
  for (std::size_t j = n; j-- > 0;) {
    const std::size_t i = sys.cell[j];
    const double v = std::min(logRelaxed(pp, padded, i), 0.0);  // q < 1 at every free cell
    if (v == kNegInf) continue;
    change = std::max(change, std::abs(v - padded[i]));
    padded[i] = v;
    l[j] = v;
  }
  return change;
}

/// Step 2 from the padded estimate `init` on the cells of `order` (goal side first): polish
/// cycles until the stopping rule holds, then the field and its report. In s's workspace
/// (prepared for `problem`).
Solution polish(const Problem& problem, LogScratch& s, const std::vector<std::uint32_t>& order,
                const std::vector<double>& init, const SolverOptions& options,
                const Stopwatch& clock, const BandStats& bands, int max_cycles,
                int krylov_per_cycle, bool give_up_when_slow) {
  const PaddedProblem& pp = s.pp;
  LogWorkspace& ws = *s.ws;
  // The field the cycles start from: ln q of the cells of `order`, 0 on the goals.
  std::vector<double>& padded = s.padded;
  padded.assign(pp.size(), kNegInf);
  for (std::size_t i = 0; i < pp.size(); ++i) {
    if (pp.nodes[i] == Node::Goal) padded[i] = 0.0;
  }
  for (const std::uint32_t c : order) padded[c] = init[c];
  // Where that field meets the stopping rule already (the band sweep's, on most maps), the
  // cycles' system and preconditioner over every reachable cell are not built: on a 1025^2
  // clutter map that build, mostly fills and first touch, was a quarter of the solve.
  if (options.criterion == StopCriterion::RelativeResidual && !bands.timed_out) {
    const double res = maxRelativeResidualPadded(pp, padded);
    if (res <= options.tolerance) {
      return fromEstimate(problem, s, padded, options, clock, bands, StopReason::Converged, res);
    }
  }
  if (!ws.build(pp, order, init, [&] { return options.stopRequested(1e-3 * clock.ms()); })) {
    return stopped(problem, s, init, options, clock, bands);
  }
  WSystem& sys = ws.sys;
  WAmg& amg = ws.amg;
  std::vector<double>& d = ws.d;
  const std::size_t n = sys.n;
  std::vector<double>& l = s.l;
  l.assign(n + 1, kNegInf);
  for (std::size_t j = 0; j < n; ++j) l[j] = init[sys.cell[j]];

  SolveReport rep;
  rep.method = Method::Hbvp;
  rep.path = SolvePath::LogSpace;
  rep.criterion = options.criterion;
  rep.levels = amg.levels();
  rep.reason = StopReason::IterationLimit;
  const bool by_residual = options.criterion == StopCriterion::RelativeResidual;
  // The inner target leaves a factor 2 for the recurrence residual's drift.
  const double target = 0.5 * options.tolerance;
  int cycles = 0;
  double first = -1.0;
  double last_update = std::numeric_limits<double>::infinity();
  // Where the w-system's Krylov solve finds no iterate better than d = 0 (at eps = 1.9 on
  // clutter of 40% the preconditioned BiCGStab diverged from its first iteration, and the
  // cycles that applied its last iterate anyway diverged with it), the remaining cycles are
  // downwind Gauss-Seidel sweeps in log space: eq. (2) cell by cell from the goal outwards,
  // the way the drift carries information.
  bool sweeping = false;
  int sweeps = 0;
  for (;;) {
    const double res = n == 0 ? 0.0 : sys.setCoefficients(l);
    if (first < 0.0) first = res;
    if (by_residual) {
      rep.history.push_back(res);
      rep.residual = res;
    }
    if (bands.timed_out) {
      rep.reason = StopReason::TimeLimit;
      break;
    }
    if (by_residual ? res <= options.tolerance : last_update <= options.tolerance) {
      rep.reason = StopReason::Converged;
      break;
    }
    if (std::isnan(res) || res > 1e6 * std::max(first, 1.0)) {
      rep.reason = StopReason::Diverging;
      break;
    }
    if (cycles >= max_cycles || rep.iterations >= options.max_iterations) break;
    if (options.stopRequested(1e-3 * clock.ms())) {
      rep.reason = StopReason::TimeLimit;
      break;
    }
    if (give_up_when_slow && cycles >= 3 && res > 1e3 * options.tolerance) {
      break;  // too far from converging for a warm start (IterationLimit: the caller goes cold)
    }
    if (!sweeping) {
      const int budget = std::min(krylov_per_cycle, options.max_iterations - rep.iterations);
      amg.update();
      const KrylovResult kr = solveBicgstab(
          sys, amg, d, ws.work,
          {.target = target, .max_iterations = budget, .floor = kFloor, .stall = kKrylovStall},
          [&] { return options.stopRequested(1e-3 * clock.ms()); });
      rep.iterations += std::max(kr.iterations, 1);
      sweeping = !(kr.predicted < res);
    }
    ++cycles;
    double update = 0.0;
    if (sweeping) {
      update = downwindSweep(pp, sys, l, padded);
      ++sweeps;
      ++rep.iterations;
    } else {
      for (std::size_t j = 0; j < n; ++j) {
        const double step = std::log(std::max(1.0 + d[j], kFloor));
        update = std::max(update, std::abs(step));
        l[j] = std::min(l[j] + step, 0.0);  // q < 1 at every free cell
      }
    }
    last_update = update;
    if (!by_residual) {
      rep.history.push_back(update);
      rep.residual = update;
    }
  }
  for (std::size_t j = 0; j < n; ++j) padded[sys.cell[j]] = l[j];
  Solution sol{unpadField(pp, padded), {}};
  rep.max_relative_residual = maxRelativeResidualPadded(pp, padded);
  if (sweeps > 0) {
    rep.note = "the polish's Krylov solve made no progress: " + std::to_string(sweeps) +
               " downwind Gauss-Seidel sweeps in log space instead";
  }
  rep.time_ms = clock.ms();
  // One entry per grid: the aggregation levels have no width x height, so they are reported
  // as (unknowns x 1); their time is part of the fine level's (the cycles are not split).
  for (int lv = rep.levels - 1; lv >= 1; --lv) {
    rep.per_level.push_back({static_cast<int>(amg.unknowns(lv)), 1, rep.iterations, 0.0, 0.0});
  }
  rep.per_level.push_back({problem.width(), problem.height(),
                           rep.iterations + bands.krylov_iterations, rep.residual, rep.time_ms});
  sol.report = std::move(rep);
  return sol;
}

}  // namespace

Solution solveLogMultigrid(const Problem& problem, const SolverOptions& options,
                           LogScratch* scratch) {
  const Stopwatch clock;
  std::optional<LogScratch> local;
  LogScratch& s = scratch != nullptr ? *scratch : local.emplace();
  LogWorkspace& ws = s.prepare(problem);
  BandStats bands;
  s.order.clear();
  const std::vector<double>& init = bandSweep(s.pp, ws, s.bands, s.order, bands, clock, options);
  if (bands.timed_out) return stopped(problem, s, init, options, clock, bands);
  return polish(problem, s, s.order, init, options, clock, bands, options.hbvp.max_cycles,
                kMaxKrylovPerCycle, false);
}

WarmAttempt solveLogMultigridWarm(const Problem& problem, const SolverOptions& options,
                                  const Field& initial, LogScratch* scratch) {
  const Stopwatch clock;
  std::optional<LogScratch> local;
  LogScratch& s = scratch != nullptr ? *scratch : local.emplace();
  s.prepare(problem);
  const PaddedProblem& pp = s.pp;
  // The estimate: the previous ln q on every free cell now reachable from a goal. Cells with
  // no previous value (opened or newly connected by the edit) get one from their estimated
  // neighbours, breadth first: l_c = ln sum_known a_nb e^(l_nb), a one-sided Gauss-Seidel
  // step that the polish corrects when the new region is small. A large one solves cold.
  const Grid<std::uint8_t> reach = reachableFromGoals(problem);
  std::vector<double>& init = s.init;
  std::vector<std::uint32_t>& order = s.order;
  std::vector<std::uint32_t>& holes = s.holes;
  init.assign(pp.size(), kNegInf);
  order.clear();
  holes.clear();
  for (int y = 0; y < problem.height(); ++y) {
    for (int x = 0; x < problem.width(); ++x) {
      const std::size_t i = pp.index(x, y);
      if (problem.nodes(x, y) == Node::Goal) {
        init[i] = 0.0;
      } else if (problem.nodes(x, y) == Node::Free && reach(x, y)) {
        const double l0 = initial.log_q(x, y);
        (std::isfinite(l0) ? order : holes).push_back(static_cast<std::uint32_t>(i));
        if (std::isfinite(l0)) init[i] = std::min(l0, 0.0);
      }
    }
  }
  if (holes.size() * 4 > order.size() + holes.size()) {
    return {std::nullopt, "warm start: over a quarter of the reachable cells are new", clock.ms()};
  }
  // Breadth first from the estimated cells, so a long new corridor costs O(its length).
  std::vector<std::uint8_t>& queued = s.queued;
  std::vector<std::uint32_t>& queue = s.queue;
  queued.assign(pp.size(), 0);
  queue.clear();
  for (std::uint32_t i : holes) queued[i] = 2;  // 2: a hole not queued yet
  for (std::uint32_t i : holes) {
    for (int k = 0; k < 4; ++k) {
      if (std::isfinite(init[i + pp.offset[k]]) && queued[i] == 2) {
        queued[i] = 1;
        queue.push_back(i);
      }
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t i = queue[head];
    double m = kNegInf;
    for (int k = 0; k < 4; ++k) m = std::max(m, init[i + pp.offset[k]]);
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) sum += pp.weight[k][i] * std::exp(init[i + pp.offset[k]] - m);
    init[i] = std::min(m + std::log(sum), 0.0);
    for (int k = 0; k < 4; ++k) {
      const std::size_t j = static_cast<std::size_t>(i + pp.offset[k]);
      if (queued[j] == 2) {
        queued[j] = 1;
        queue.push_back(static_cast<std::uint32_t>(j));
      }
    }
  }
  for (std::uint32_t i : holes) {
    if (std::isfinite(init[i])) order.push_back(i);
  }
  // Goal side first, as the band sweep orders its cells (the DILU smoother relies on it).
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return init[a] > init[b]; });
  const BandStats none;
  Solution warm =
      polish(problem, s, order, init, options, clock, none,
             std::min(options.hbvp.max_cycles, kMaxWarmCycles), kWarmKrylovPerCycle, true);
  if (warm.report.converged() || warm.report.reason == StopReason::TimeLimit) {
    warm.report.warm_started = true;
    return {std::move(warm), {}, 0.0};
  }
  return {std::nullopt, "warm start did not converge quickly (the edit moved ln q too far)",
          warm.report.time_ms};
}

}  // namespace hbvp::detail
