#pragma once
// The q-space FMG's entry points (fmg_linear.cpp) and the levels it keeps between solves.
#include <optional>
#include <vector>

#include "hbvp/solver.hpp"
#include "multigrid/galerkin.hpp"
#include "qspace/q_level.hpp"
#include "qspace/worklist_relaxation.hpp"

namespace hbvp::detail {

/// What the q-space FMG keeps between solves (a Solver's, through its workspace): the solution
/// level and its Galerkin coarse levels, rebuilt in place for each problem, the dilated-mask
/// levels and the last relaxations' work list. Vectors re-assigned to the same size keep their
/// buffers, so a re-solve of a map of the same size touches no fresh memory (about 2.5 ms per
/// MB of first-touch page faults on the development VM).
struct FmgScratch {
  QLevel fine;
  std::optional<GalerkinHierarchy> galerkin;
  std::vector<QLevel> dilated;  // the levels of the dilated and injected coarse masks
  WorklistScratch worklist;     // the attempt's last relaxations (fmg_linear.cpp)
};

/// Linear (q-space) FMG / V-cycles, Algorithms 1-2, paper mode and Galerkin mode. `scratch`:
/// levels kept from earlier solves (null: allocated afresh).
Solution solveMultigridLinear(const Problem& problem, const SolverOptions& options,
                              FmgScratch* scratch = nullptr);
/// The default solver's q-space attempts: the FMG with Galerkin coarse levels to the
/// relative-residual tolerance (dilated-mask V-cycles continue from its field if it spent its
/// cycles near the tolerance), giving up early (with a note) when it cannot get there. With
/// `initial` (replanning): V-cycles on the finest level from that field instead of the FMG.
/// The Galerkin FMG solves for u = q / g: g = `gauge`, or without one the range shift
/// (q_level.hpp, rangeShift); the dilated continuation, if any, in q.
Solution solveLinearAttempt(const Problem& problem, const SolverOptions& options,
                            const Field* initial = nullptr, FmgScratch* scratch = nullptr,
                            const Gauge* gauge = nullptr);

/// The Galerkin mode's solution level and coarse levels for `pb` in `fine` and `galerkin`
/// (galerkin_reuse.cpp). With `scratch`, in its buffers (which it gives up until
/// returnGalerkinLevels); and when `pb` differs from the problem of its levels in a box of at
/// most a quarter of the map (same size and uniform stencil), the coarse levels are updated
/// around that box instead of rebuilt. `gauge`: the solution level solves for u = q / g.
void buildGalerkinLevels(const Problem& pb, const PaperMultigridOptions& mg, FmgScratch* scratch,
                         QLevel& fine, std::optional<GalerkinHierarchy>& galerkin,
                         const Gauge* gauge = nullptr);
/// Gives the levels back to `scratch` for the next solve.
void returnGalerkinLevels(FmgScratch& scratch, QLevel& fine,
                          std::optional<GalerkinHierarchy>& galerkin);

}  // namespace hbvp::detail
