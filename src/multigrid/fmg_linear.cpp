// The paper's HBVP in q-space (Method::Hbvp with multigrid.paper_mode = true): Algorithm 1
// (FMG) and Algorithm 2 (V-cycle), line by line, on the hierarchy of multigrid/hierarchy.hpp.
#include <chrono>
#include <cmath>
#include <string>

#include "multigrid/hierarchy.hpp"
#include "solve/methods.hpp"
#include "solve/relax.hpp"
#include "solve/stationary.hpp"

namespace hbvp::detail {
namespace {

using Clock = std::chrono::steady_clock;

class LinearFmg {
 public:
  LinearFmg(const Problem& pb, const SolverOptions& opt)
      : opt_(opt), levels_(buildHierarchy(pb, opt.multigrid)) {
    order_ = opt.multigrid.smoother == MultigridOptions::Smoother::Lexicographic
                 ? Order::Lexicographic
                 : Order::RedBlack;
  }

  Solution run(const Problem& pb) {
    SolveReport rep;
    rep.method = opt_.method;
    rep.criterion = opt_.criterion;
    rep.levels = static_cast<int>(levels_.size());
    rep.per_level.resize(levels_.size());
    rep.history.reserve(static_cast<std::size_t>(
        levels_.size() == 1 ? std::min(opt_.max_iterations, 1 << 16) : opt_.multigrid.max_cycles));
    const int N = static_cast<int>(levels_.size()) - 1;  // index of the coarsest level
    for (int k = 0; k <= N; ++k) {
      // per_level is coarsest first.
      rep.per_level[N - k].width = levels_[k].w;
      rep.per_level[N - k].height = levels_[k].h;
    }
    const auto t0 = Clock::now();
    rep.reason = solveCoarsest(rep, N == 0);
    // Algorithm 1, lines 4-15: from the coarsest level to the finest.
    for (int k = N;
         k >= 1 && rep.reason != StopReason::Diverging && rep.reason != StopReason::TimeLimit;
         --k) {
      rep.reason = fmgLevel(k - 1, rep, t0);
    }
    rep.time_ms = std::chrono::duration<double>(Clock::now() - t0).count() * 1e3;
    if (underflowed_ > 0 && rep.note.empty()) {
      rep.note = std::to_string(underflowed_) +
                 " reachable free cells hold q = 0 (underflow), so the relative residual is "
                 "undefined there; use the log-space default (paper_mode = false)";
    }
    Solution sol{toField(levels_[0]), std::move(rep)};
    sol.report.max_relative_residual = maxRelativeResidual(pb, sol.field);
    return sol;
  }

 private:
  // Stopping norm of the solution level k after a sweep or a cycle whose update is `update`.
  double norm(int k, double update) {
    if (opt_.criterion == StopCriterion::UpdateMaxNorm) {
      underflowed_ = 0;
      return update;
    }
    const RelativeResidual rr = relativeResidual(levels_[k]);
    underflowed_ = rr.underflowed;
    return rr.max;
  }
  bool met(double n) const { return n <= opt_.tolerance && underflowed_ == 0; }

  // Algorithm 1, line 2: "solve exactly the coarsest grid" with SOR (the paper: GS or SOR),
  // with omega for the level's own (perturbed) stencil: see stencilSorOmega.
  // When the coarsest level is the only one, it is the solve itself and stops on the criterion.
  StopReason solveCoarsest(SolveReport& rep, bool only_level) {
    const auto t = Clock::now();
    const int N = static_cast<int>(levels_.size()) - 1;
    QLevel& L = levels_[N];
    const double omega = stencilSorOmega(L);
    const int limit = only_level ? opt_.max_iterations : kCoarsestSweeps;
    StopReason reason = StopReason::IterationLimit;
    double first = 0.0, n = 0.0;
    int it = 0;
    while (it < limit) {
      ++it;
      const double update = relax<false, true>(L, Order::Lexicographic, omega);
      if (it == 1) first = update;
      if (isDiverging(update, first)) {
        reason = StopReason::Diverging;
        break;
      }
      n = only_level ? norm(N, update) : update;
      if (only_level) rep.history.push_back(n);
      if (only_level ? met(n) : update <= kCoarsestTolerance) {
        reason = StopReason::Converged;
        break;
      }
    }
    if (!only_level && reason == StopReason::IterationLimit) reason = StopReason::Converged;
    LevelReport& lr = rep.per_level.front();
    lr.iterations = it;
    lr.residual = n;
    lr.time_ms = std::chrono::duration<double>(Clock::now() - t).count() * 1e3;
    if (only_level) {
      rep.iterations = it;
      rep.residual = n;
    }
    return reason;
  }

  // Algorithm 1, lines 5-13, for solution level `k` (its coarse partner is k + 1).
  StopReason fmgLevel(int k, SolveReport& rep, Clock::time_point t0) {
    const auto t = Clock::now();
    QLevel& L = levels_[k];
    QLevel& C = levels_[k + 1];
    const MultigridOptions& mg = opt_.multigrid;
    const bool finest = k == 0;
    prolongSolution(C, L);  // line 5
    const int eta = finest ? std::min(mg.max_cycles, opt_.max_iterations) : mg.max_cycles;
    StopReason reason = StopReason::IterationLimit;
    double first = 0.0, n = 0.0;
    int j = 0;
    L.prev = L.u;      // same size: copies, never allocates
    while (j < eta) {  // line 6
      ++j;
      for (int a = 0; a < mg.pre_smooth; ++a) relax<false, false>(L, order_);  // line 7
      residual(L);
      restrictResidual(L, C);                                                   // line 8
      std::fill(C.u.begin(), C.u.end(), 0.0);                                   // line 9
      vcycle(k + 1);                                                            // line 10
      prolongAdd(C, L);                                                         // line 11
      for (int a = 0; a < mg.post_smooth; ++a) relax<false, false>(L, order_);  // line 12
      const double update = takeChange(L);
      if (j == 1) first = update;
      n = norm(k, update);
      if (finest) rep.history.push_back(n);
      if (isDiverging(update, first) || !std::isfinite(n)) {
        reason = StopReason::Diverging;
        break;
      }
      if (met(n)) {
        reason = StopReason::Converged;
        break;
      }
      if (opt_.time_limit_s > 0.0 &&
          std::chrono::duration<double>(Clock::now() - t0).count() >= opt_.time_limit_s) {
        reason = StopReason::TimeLimit;
        break;
      }
    }
    LevelReport& lr = rep.per_level[levels_.size() - 1 - static_cast<std::size_t>(k)];
    lr.iterations = j;
    lr.residual = n;
    lr.time_ms = std::chrono::duration<double>(Clock::now() - t).count() * 1e3;
    if (finest) {
      rep.iterations = j;
      rep.residual = n;
    }
    if (!finest && reason != StopReason::Converged && reason != StopReason::IterationLimit) {
      // The solve ends here, before the finest level: say where, and keep the failing norm.
      rep.residual = n;
      rep.note = std::string(toString(reason)) + " on the " + std::to_string(L.w) + "x" +
                 std::to_string(L.h) + " level of the FMG, before the finest level was reached";
    }
    // An intermediate level that ran out of cycles still hands its best guess on (line 14).
    if (!finest && reason == StopReason::IterationLimit) reason = StopReason::Converged;
    return reason;
  }

  // Algorithm 2 on level k: u = e^k (zero on entry), f = the restricted residual.
  void vcycle(int k) {
    QLevel& L = levels_[k];
    const MultigridOptions& mg = opt_.multigrid;
    for (int a = 0; a < mg.pre_smooth; ++a) relax<true, false>(L, order_);  // line 1
    if (k + 1 < static_cast<int>(levels_.size())) {                         // lines 2-4
      QLevel& C = levels_[k + 1];
      residual(L);                             // line 5
      restrictResidual(L, C);                  // line 6
      std::fill(C.u.begin(), C.u.end(), 0.0);  // line 7
      vcycle(k + 1);                           // line 8
      prolongAdd(C, L);                        // line 10
    }
    for (int a = 0; a < mg.post_smooth; ++a) relax<true, false>(L, order_);  // line 11
  }

  static constexpr int kCoarsestSweeps = 100000;
  static constexpr double kCoarsestTolerance = 1e-14;

  const SolverOptions& opt_;
  std::vector<QLevel> levels_;
  Order order_ = Order::RedBlack;
  long long underflowed_ = 0;
};

}  // namespace

Solution solveMultigridLinear(const Problem& problem, const SolverOptions& options) {
  LinearFmg fmg(problem, options);  // allocates every level and scratch array
  return fmg.run(problem);
}

}  // namespace hbvp::detail
