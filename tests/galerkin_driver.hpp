#pragma once
// The default solver's finest-level cycle (Algorithm 1, lines 7-12: 3 red-black sweeps, the
// coarse correction, 4 sweeps) on Galerkin levels, driven by the tests without the solver's
// FMG start, give-up rules or positivity handling of the start: for comparing cycle shapes.
#include "multigrid/galerkin.hpp"
#include "qspace/q_level.hpp"
#include "qspace/relax.hpp"

namespace hbvp::testing {

/// Cycles from fine.u with `visits` visits per coarse level (1: V-cycle, 2: W-cycle) until
/// the relative residual is at most `tolerance` at every reachable cell; returns the count
/// (0: not within 300) and leaves the field in `fine`. With `fit_below` > 0, the coarse levels
/// are fitted to the field (GalerkinHierarchy::fitTo) after the first cycle whose relative
/// residual is below it, as the solver does (fmg_linear.cpp, kFitBelow).
inline int galerkinCyclesToRelative(detail::QLevel& fine, int visits, double tolerance,
                                    double fit_below = 0.0) {
  detail::GalerkinHierarchy H(fine, 8, 3, 4);
  H.setCoarseVisits(visits);
  for (int j = 1; j <= 300; ++j) {
    detail::relaxTimes<false>(fine, detail::Order::RedBlack, 3);
    detail::residual(fine);
    H.correct(fine);
    detail::relaxTimes<false>(fine, detail::Order::RedBlack, 4);
    const detail::RelativeResidual rr = detail::relativeResidual(fine);
    if (rr.max <= tolerance && rr.underflowed == 0 && rr.negative == 0) return j;
    if (rr.max < fit_below && !H.fitted()) H.fitTo(fine);
  }
  return 0;
}

struct BandCycles {
  int cycles = 0;       // to the tolerance (0: not within 300)
  int band_cycles = 0;  // of them, those on a band of rows
};
/// The same cycles, each on the rows of the nodes whose relative residual is at least
/// mark = 0.05 x tolerance, with `margin` rows either side, while those rows are at most 3/4
/// of the level (fmg_linear.cpp, "Cycles on the rows still moving").
inline BandCycles galerkinBandCyclesToRelative(detail::QLevel& fine, int visits, double tolerance,
                                               int margin) {
  detail::GalerkinHierarchy H(fine, 8, 3, 4);
  H.setCoarseVisits(visits);
  BandCycles out;
  detail::RowBand band = detail::RowBand::all(fine.h);
  for (int j = 1; j <= 300; ++j) {
    const bool whole = band.covers(fine.h);
    out.band_cycles += whole ? 0 : 1;
    detail::redBlackSweepThenResidual(fine, false, 3, 0.0, band);
    H.correct(fine, band);
    detail::redBlackSweepRows(fine, false, 4, band);
    const detail::RelativeResidual rr = detail::relativeResidual(fine, 0.05 * tolerance);
    if (rr.max <= tolerance && rr.underflowed == 0 && rr.negative == 0) {
      out.cycles = j;
      return out;
    }
    band = {rr.active.first - margin, rr.active.last + margin};
    if (band.last - band.first + 1 > 3 * fine.h / 4) band = detail::RowBand::all(fine.h);
  }
  return out;
}

}  // namespace hbvp::testing
