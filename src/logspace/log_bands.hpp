#pragma once
// The band sweep: the robust initial estimate of l = ln q for the final w-system solve.
//
// Why: the march (log_march.hpp) is exact in 1-wide corridors but far too pessimistic in open
// areas (measured on c_space: it puts q at e^-198 where q is e^-32), and a w-system built on
// an estimate that is wrong by e^100 is numerically singular. A plain linear solve of q is
// accurate in open areas, but only over about 16 decades, and q spans thousands.
//
// How: starting from the goals, march a band of cells whose estimate lies within `extent` of
// the current front level L; solve the LINEAR system for w = q / e^L on that band (AMG-
// preconditioned BiCGStab), with the accepted cells behind as Dirichlet data and q = 0 beyond
// the band; accept the cells that are accurate: w >= e^-25 (well inside double's relative
// accuracy of the solve), a relative residual of at most 1e-6, and at least 8 above the
// largest value next to the cut (the q = 0 cut perturbs a cell by about e^(-2 (l - l_cut))
// relatively). Repeat from the new front.
// Every band is a well scaled problem, whatever the global range of q.
#include <vector>

#include "hbvp/solve_options.hpp"
#include "logspace/log_common.hpp"
#include "logspace/log_workspace.hpp"

namespace hbvp::detail {

struct BandStats {
  int bands = 0;
  int krylov_iterations = 0;
  bool timed_out = false;  // stopped by the time limit: cells not reached yet hold -inf
};

/// Returns padded l: 0 at goals, the estimate at every free cell reachable from a goal,
/// -inf elsewhere. `goal_order` receives the accepted cells, goal side first. The band
/// systems are built in `ws`.
/// Returns s.l, the padded estimate of ln q (-inf where no band reached).
const std::vector<double>& bandSweep(const PaddedProblem& pp, LogWorkspace& ws, BandScratch& s,
                                     std::vector<std::uint32_t>& goal_order, BandStats& stats,
                                     const Stopwatch& clock, const SolverOptions& options);

}  // namespace hbvp::detail
