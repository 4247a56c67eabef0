// Method::LogGs: log-space red-black Gauss-Seidel, the anchor algorithm of Wray, Ruiken, Grupen
// and Zilberstein, "Log-Space Harmonic Function Path Planning" (IROS 2016). Each free cell is
// relaxed by eq. (2) written for l = ln q:
//   l_c <- log-sum-exp_nb(l_nb + ln a_nb) = m + ln(sum_nb a_nb e^(l_nb - m)),  m = max_nb l_nb,
// which never under- or overflows however small q is. Starting from l = -inf off the goals,
// the iterates increase monotonically towards the solution (q from below), so cells cut off
// from every goal keep -inf. Slow (information moves about one cell per sweep) but complete.
#include <algorithm>
#include <cmath>

#include "logspace/log_common.hpp"
#include "logspace/logspace.hpp"

namespace hbvp::detail {
namespace {

// Sweeps one colour; returns max |l_new - l_old| (inf when a cell first becomes finite).
double sweepColour(const PaddedProblem& pp, std::vector<double>& l, int colour) {
  double change = 0.0;
  const std::ptrdiff_t w = pp.width;
  for (int y = 1; y < pp.height - 1; ++y) {
    const int x0 = 1 + ((y + 1 + colour) & 1);
    for (int x = x0; x < pp.width - 1; x += 2) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      if (pp.nodes[i] != Node::Free) continue;
      const double v = logRelaxed(pp, l, i);
      if (v == kNegInf) continue;  // not reached yet: q stays 0
      const double d =
          l[i] == kNegInf ? std::numeric_limits<double>::infinity() : std::abs(v - l[i]);
      change = std::max(change, d);
      l[i] = v;
    }
  }
  return change;
}

}  // namespace

Solution solveLogGs(const Problem& problem, const SolverOptions& options) {
  const Stopwatch clock;
  const PaddedProblem pp(problem);
  std::vector<double> l(pp.size(), kNegInf);
  for (std::size_t i = 0; i < pp.size(); ++i) {
    if (pp.nodes[i] == Node::Goal) l[i] = 0.0;
  }
  SolveReport rep;
  rep.method = Method::LogGs;
  rep.path = SolvePath::LogGs;
  rep.criterion = options.criterion;
  rep.levels = 1;
  // The relative residual costs about one sweep, so it is evaluated every kCheck sweeps (and
  // recorded in history then); the update norm max |dl| is free and recorded every sweep.
  constexpr int kCheck = 8;
  rep.reason = StopReason::IterationLimit;
  while (rep.iterations < options.max_iterations) {
    const double d0 = sweepColour(pp, l, 0);
    const double d1 = sweepColour(pp, l, 1);
    ++rep.iterations;
    const double update = std::max(d0, d1);
    double norm = update;
    bool evaluated = true;
    if (options.criterion == StopCriterion::RelativeResidual) {
      evaluated = rep.iterations % kCheck == 0 || update == 0.0;
      // A cell still at -inf next to a finite one has an infinite relative error: until the
      // front has reached every cell (update finite) the residual is not meaningful.
      norm = evaluated ? (std::isfinite(update) ? maxRelativeResidualPadded(pp, l)
                                                : std::numeric_limits<double>::infinity())
                       : norm;
    }
    if (evaluated) {
      rep.history.push_back(norm);
      rep.residual = norm;
      if (norm <= options.tolerance) {
        rep.reason = StopReason::Converged;
        break;
      }
      if (std::isnan(norm)) {
        rep.reason = StopReason::Diverging;
        break;
      }
    }
    if (options.stopRequested(1e-3 * clock.ms())) {
      rep.reason = StopReason::TimeLimit;
      break;
    }
  }
  Solution sol{unpadField(pp, l), {}};
  rep.max_relative_residual = maxRelativeResidualPadded(pp, l);
  if (rep.history.empty() || options.criterion == StopCriterion::RelativeResidual) {
    rep.residual = options.criterion == StopCriterion::RelativeResidual ? rep.max_relative_residual
                                                                        : rep.residual;
  }
  rep.time_ms = clock.ms();
  rep.per_level.push_back(
      {problem.width(), problem.height(), rep.iterations, rep.residual, rep.time_ms});
  sol.report = std::move(rep);
  return sol;
}

}  // namespace hbvp::detail
