// The stationary solvers (BVP-GS and BVP-SOR of the paper) and the iteration loop they share.
#include "qspace/stationary.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace hbvp::detail {

Solution runStationary(const Problem& problem, const SolverOptions& options, Order order,
                       double omega) {
  using Clock = std::chrono::steady_clock;
  const auto t_setup = Clock::now();
  QLevel L = makeFineLevel(problem);  // all allocation happens here, before the sweeps
  SolveReport rep;
  rep.setup_ms = std::chrono::duration<double>(Clock::now() - t_setup).count() * 1e3;
  rep.method = options.method;
  rep.path = SolvePath::Stationary;
  rep.criterion = options.criterion;
  rep.levels = 1;
  rep.history.reserve(static_cast<std::size_t>(std::min(options.max_iterations, 1 << 16)));
  const bool by_update = options.criterion == StopCriterion::UpdateMaxNorm;

  const auto t0 = Clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  double first_update = 0.0;
  long long underflowed = 0;
  rep.reason = StopReason::IterationLimit;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const double update = relax<false, true>(L, order, omega);
    if (it == 1) first_update = update;
    double norm = update;
    if (!by_update) {
      const RelativeResidual rr = relativeResidual(L);
      norm = rr.max;
      underflowed = rr.underflowed + rr.negative;  // GS keeps q >= 0; be safe
    }
    rep.iterations = it;
    rep.residual = norm;
    rep.history.push_back(norm);
    // The update decides divergence. A relative residual of +inf is no sign of it: at the
    // front of a sweep a subnormal q next to a normal one overflows the ratio (large_mine:
    // after 7 sweeps, which were reported as diverging). Only NaN is.
    if (isDiverging(update, first_update) || std::isnan(norm)) {
      rep.reason = StopReason::Diverging;
      break;
    }
    if (norm <= options.tolerance && underflowed == 0) {
      rep.reason = StopReason::Converged;
      break;
    }
    if (options.stopRequested(elapsed_s())) {
      rep.reason = StopReason::TimeLimit;
      break;
    }
  }
  rep.time_ms = rep.setup_ms + elapsed_s() * 1e3;  // solve() replaces it by the whole call
  if (underflowed > 0) {
    rep.note = std::to_string(underflowed) +
               " reachable free cells hold q = 0 (underflow, or not reached yet), so the "
               "relative residual is undefined there; use a log-space method";
  }
  rep.per_level.push_back({L.w, L.h, rep.iterations, rep.residual, elapsed_s() * 1e3});
  Solution sol{toField(L), std::move(rep)};
  sol.report.max_relative_residual = maxRelativeResidual(L);
  return sol;
}

// BVP-GS: Gauss-Seidel on eq. (2), lexicographic (the paper's) or red-black (vectorisable).
Solution solveGaussSeidel(const Problem& problem, const SolverOptions& options) {
  const Order order = options.method == Method::GsRedBlack ? Order::RedBlack : Order::Lexicographic;
  return runStationary(problem, options, order, 1.0);
}

// BVP-SOR: eq. (3), lexicographic sweeps with the paper's omega = 4 / (2 + sqrt(4 - c^2)),
// c = cos(pi/m) + cos(pi/n), m x n the grid size.
Solution solveSor(const Problem& problem, const SolverOptions& options) {
  const double w = options.sor_omega;  // range checked by SolverOptions::validate
  const double omega = w > 0.0 ? w : paperSorOmega(problem.width(), problem.height());
  return runStationary(problem, options, Order::Lexicographic, omega);
}

}  // namespace hbvp::detail
