#pragma once
// The default solver's finest-level cycle (Algorithm 1, lines 7-12: 3 red-black sweeps, the
// coarse correction, 4 sweeps) on Galerkin levels, driven by the tests without the solver's
// FMG start, give-up rules or positivity handling of the start: for comparing cycle shapes.
#include "multigrid/galerkin.hpp"
#include "solve/q_level.hpp"
#include "solve/relax.hpp"

namespace hbvp::testing {

/// Cycles from fine.u with `visits` visits per coarse level (1: V-cycle, 2: W-cycle) until
/// the relative residual is at most `tolerance` at every reachable cell; returns the count
/// (0: not within 300) and leaves the field in `fine`.
inline int galerkinCyclesToRelative(detail::QLevel& fine, int visits, double tolerance) {
  detail::GalerkinHierarchy H(fine, 8, 3, 4);
  H.setCoarseVisits(visits);
  for (int j = 1; j <= 300; ++j) {
    detail::relaxTimes<false>(fine, detail::Order::RedBlack, 3);
    detail::residual(fine);
    H.correct(fine);
    detail::relaxTimes<false>(fine, detail::Order::RedBlack, 4);
    const detail::RelativeResidual rr = detail::relativeResidual(fine);
    if (rr.max <= tolerance && rr.underflowed == 0 && rr.negative == 0) return j;
  }
  return 0;
}

}  // namespace hbvp::testing
