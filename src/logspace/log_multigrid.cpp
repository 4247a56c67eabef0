// Method::Hbvp (default, paper_mode == false): the log-space solver with multiplicative
// correction. Outline (docs/numerics.md has the reasoning and the measurements):
//  1. l <- march from the goals (log_march.hpp): a one-pass estimate, exact in 1-wide corridors.
//  2. repeat: build the w-system (I - B) d = r at l (w_system.hpp), whose right-hand side r is
//     the relative residual of eq. (2); solve it by preconditioned BiCGStab; l <- l + ln(1 + d).
//     The w-system is linear and exact, so one outer step with an accurate inner solve usually
//     suffices; more are needed only where 1 + d had to be clamped.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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
constexpr int kMaxKrylovPerOuter = 400;

}  // namespace

Solution solveLogMultigrid(const Problem& problem, const SolverOptions& options) {
  const Stopwatch clock;
  const PaddedProblem pp(problem);
  BandStats bands;
  std::vector<std::uint32_t> order;
  const std::vector<double> init = bandSweep(pp, order, bands);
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
  const double target = 0.5 * options.tolerance;
  const int max_outer = options.multigrid.max_cycles;
  int outer = 0;
  double first = -1.0;
  for (;;) {
    const double res = n == 0 ? 0.0 : sys.setCoefficients(l);
    if (first < 0.0) first = res;
    if (std::getenv("HBVP_LOG_DEBUG")) {
      int c1 = 0, c2 = 0, c3 = 0, cneg = 0;
      for (std::size_t j = 0; j < n; ++j) {
        double r = sys.rhs[j];
        c1 += std::abs(r) > 1e-1;
        c2 += std::abs(r) > 1e-2;
        c3 += std::abs(r) > 1e-3;
        cneg += r < -1e-3;
      }
      std::fprintf(stderr, "res>0.1 %d >0.01 %d >0.001 %d neg %d of %zu\n", c1, c2, c3, cneg, n);
    }
    if (by_residual) {
      rep.history.push_back(res);
      rep.residual = res;
      if (res <= options.tolerance) {
        rep.reason = StopReason::Converged;
        break;
      }
    }
    if (std::isnan(res) || res > 1e6 * std::max(first, 1.0)) {
      rep.reason = StopReason::Diverging;
      break;
    }
    if (outer >= max_outer || rep.iterations >= options.max_iterations) break;
    if (options.time_limit_s > 0.0 && clock.ms() > 1e3 * options.time_limit_s) {
      rep.reason = StopReason::TimeLimit;
      break;
    }
    const int budget = std::min(kMaxKrylovPerOuter, options.max_iterations - rep.iterations);
    amg.update();
    const KrylovResult kr = solveBicgstab(sys, amg, d, work, target, budget, kFloor);
    rep.iterations += std::max(kr.iterations, 1);
    if (std::getenv("HBVP_LOG_DEBUG")) {
      double dmin = 1e300, dmax = -1e300;
      for (std::size_t j = 0; j < n; ++j) {
        dmin = std::min(dmin, d[j]);
        dmax = std::max(dmax, d[j]);
      }
      std::fprintf(
          stderr,
          "outer %d res %.3e krylov %d pred %.3e brk %d d in [%.3e, %.3e] levels %d n %zu\n", outer,
          res, kr.iterations, kr.predicted, kr.breakdown, dmin, dmax, amg.levels(), n);
    }
    ++outer;
    double update = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double step = std::log(std::max(1.0 + d[j], kFloor));
      update = std::max(update, std::abs(step));
      l[j] = std::min(l[j] + step, 0.0);  // q < 1 at every free cell
    }
    if (!by_residual) {
      rep.history.push_back(update);
      rep.residual = update;
      if (update <= options.tolerance) {
        rep.reason = StopReason::Converged;
        sys.setCoefficients(l);
        break;
      }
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
  rep.per_level.push_back(
      {problem.width(), problem.height(), rep.iterations, rep.residual, rep.time_ms});
  sol.report = std::move(rep);
  return sol;
}

}  // namespace hbvp::detail
