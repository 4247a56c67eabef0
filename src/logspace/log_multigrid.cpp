// Method::Hbvp (default, paper_mode == false): the log-space solver with multiplicative
// correction. Outline (docs/numerics.md has the reasoning and the measurements):
//  1. Band sweep (log_bands.hpp): from the goals outwards, well-scaled linear solves on bands
//     of cells give l = ln q to ~1e-7 relative residual, whatever the range of q.
//  2. Polish cycles: build the w-system (I - B) d = r at l over all reachable cells
//     (w_system.hpp), whose right-hand side r is the relative residual of eq. (2); solve it by
//     BiCGStab preconditioned with the aggregation multigrid V-cycle (w_amg.hpp);
//     l <- l + ln(1 + d). The w-system is linear and exact: the new relative residual is the
//     inner solver's residual divided by 1 + d, so a cycle contracts as far as the inner solve.
#include <algorithm>
#include <cmath>
#include <limits>

#include "logspace/log_bands.hpp"
#include "logspace/log_common.hpp"
#include "logspace/w_amg.hpp"
#include "logspace/w_krylov.hpp"
#include "logspace/w_system.hpp"
#include "solve/methods.hpp"

namespace hbvp::detail {
namespace {

// 1 + d is clamped to at least this before the log: a step may shrink q by at most 20x, so a
// poor inner solve cannot produce NaN or throw cells to -inf.
constexpr double kFloor = 0.05;
constexpr int kMaxKrylovPerCycle = 400;

}  // namespace

Solution solveLogMultigrid(const Problem& problem, const SolverOptions& options) {
  const Stopwatch clock;
  const double limit_ms = 1e3 * options.time_limit_s;
  const PaddedProblem pp(problem);
  BandStats bands;
  std::vector<std::uint32_t> order;
  const std::vector<double> init = bandSweep(pp, order, bands, clock, limit_ms);
  std::vector<std::uint32_t> compact;
  WSystem sys(pp, order, init, compact);
  WAmg amg(sys, pp.width);
  const std::size_t n = sys.n;
  std::vector<double> l(n + 1, kNegInf);
  for (std::size_t j = 0; j < n; ++j) l[j] = init[sys.cell[j]];
  KrylovWork work(n + 1);
  std::vector<double> d(n + 1, 0.0);

  SolveReport rep;
  rep.method = Method::Hbvp;
  rep.criterion = options.criterion;
  rep.levels = amg.levels();
  rep.reason = StopReason::IterationLimit;
  const bool by_residual = options.criterion == StopCriterion::RelativeResidual;
  // The inner target leaves a factor 2 for the recurrence residual's drift.
  const double target = 0.5 * options.tolerance;
  int cycles = 0;
  double first = -1.0;
  double last_update = std::numeric_limits<double>::infinity();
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
    if (cycles >= options.multigrid.max_cycles || rep.iterations >= options.max_iterations) break;
    if (limit_ms > 0.0 && clock.ms() > limit_ms) {
      rep.reason = StopReason::TimeLimit;
      break;
    }
    const int budget = std::min(kMaxKrylovPerCycle, options.max_iterations - rep.iterations);
    amg.update();
    const KrylovResult kr = solveBicgstab(sys, amg, d, work, target, budget, kFloor);
    rep.iterations += std::max(kr.iterations, 1);
    ++cycles;
    double update = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double step = std::log(std::max(1.0 + d[j], kFloor));
      update = std::max(update, std::abs(step));
      l[j] = std::min(l[j] + step, 0.0);  // q < 1 at every free cell
    }
    last_update = update;
    if (!by_residual) {
      rep.history.push_back(update);
      rep.residual = update;
    }
  }
  std::vector<double> padded(pp.size(), kNegInf);
  for (std::size_t i = 0; i < pp.size(); ++i) {
    if (pp.nodes[i] == Node::Goal) padded[i] = 0.0;
  }
  for (std::size_t j = 0; j < n; ++j) padded[sys.cell[j]] = l[j];
  Solution sol{unpadField(pp, padded), {}};
  rep.max_relative_residual = maxRelativeResidualPadded(pp, padded);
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

}  // namespace hbvp::detail
