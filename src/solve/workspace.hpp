#pragma once
// What a Solver keeps between solves (solver.hpp): the q-space attempt's solution level and
// its Galerkin coarse levels, rebuilt in place for each problem, and the log-space solver's
// arrays. Vectors re-assigned to the
// same size keep their buffers, so a re-solve of a map of the same size touches no fresh
// memory (about 2.5 ms per MB of first-touch page faults on the development VM).
#include <optional>
#include <vector>

#include "hbvp/solver.hpp"
#include "logspace/log_layers.hpp"
#include "logspace/log_tree.hpp"
#include "logspace/log_workspace.hpp"
#include "multigrid/galerkin.hpp"
#include "solve/q_level.hpp"
#include "solve/worklist_relaxation.hpp"

namespace hbvp::detail {

struct SolverWorkspace {
  QLevel fine;
  std::optional<GalerkinHierarchy> galerkin;
  std::vector<QLevel> dilated;  // the levels of the dilated and injected coarse masks
  LogScratch log;               // the log-space solver's
  TreeScratch tree;             // the tree solver's
  LayerScratch layers;          // the layer solver's (log_layers.hpp)
  WorklistScratch worklist;     // the q-space attempt's last relaxations (fmg_linear.cpp)
};

/// The Galerkin mode's solution level and coarse levels for `pb` in `fine` and `galerkin`. With
/// `ws`, in its buffers (which it gives up until returnGalerkinLevels); and when `pb` differs
/// from the problem of ws's levels in a box of at most a quarter of the map (same size and
/// uniform stencil), the coarse levels are updated around that box instead of rebuilt.
/// `gauge`: the solution level solves for u = q / g (makeFineLevel).
void buildGalerkinLevels(const Problem& pb, const MultigridOptions& mg, SolverWorkspace* ws,
                         QLevel& fine, std::optional<GalerkinHierarchy>& galerkin,
                         const Gauge* gauge = nullptr);
/// Gives the levels back to `ws` for the next solve.
void returnGalerkinLevels(SolverWorkspace& ws, QLevel& fine,
                          std::optional<GalerkinHierarchy>& galerkin);

}  // namespace hbvp::detail
