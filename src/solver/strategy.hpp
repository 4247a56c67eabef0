#pragma once
// The dispatch of solve() to the solver families, and the default solver's strategy
// (strategy.cpp). Options and problem are validated by the caller.
#include "hbvp/solver.hpp"

namespace hbvp::detail {

struct SolverWorkspace;  // workspace.hpp; null: allocate afresh

Solution solveCold(const Problem& problem, const SolverOptions& options, SolverWorkspace* ws);
/// From `initial` (replanning) where the method has a warm start; else cold, with a note.
Solution solveWarm(const Problem& problem, const SolverOptions& options, const Field& initial,
                   SolverWorkspace* ws);

}  // namespace hbvp::detail
