#pragma once
// Internal entry points of each solver family; solve() in solver.cpp dispatches to them.
// Each receives validated options and a validated problem.
#include <optional>
#include <string>

#include "hbvp/solver.hpp"

namespace hbvp::detail {

struct SolverWorkspace;  // solve/workspace.hpp; null: allocate afresh
struct LogScratch;       // logspace/log_workspace.hpp; null: allocate afresh
struct Gauge;            // solve/q_level.hpp

/// Method::Gs (lexicographic) and Method::GsRedBlack; gauss_seidel.cpp.
Solution solveGaussSeidel(const Problem& problem, const SolverOptions& options);
/// Method::Sor, eq. (3); sor.cpp.
Solution solveSor(const Problem& problem, const SolverOptions& options);
/// Linear (q-space) FMG / V-cycles, Algorithms 1-2, paper mode and Galerkin mode; multigrid/.
Solution solveMultigridLinear(const Problem& problem, const SolverOptions& options,
                              SolverWorkspace* ws = nullptr);
/// The default solver's first try: the q-space FMG with Galerkin coarse levels to half the
/// relative-residual tolerance (dilated-mask V-cycles continue from its field if it
/// stagnates near the tolerance), giving up early (with a note) when it cannot get there. With
/// `initial` (replanning): V-cycles on the finest level from that field instead of the FMG.
/// `gauge`: the Galerkin FMG solves for u = q / g (q_level.hpp; the dilated continuation, if
/// any, in q).
Solution solveLinearAttempt(const Problem& problem, const SolverOptions& options,
                            const Field* initial = nullptr, SolverWorkspace* ws = nullptr,
                            const Gauge* gauge = nullptr);
/// Method::LogGs; logspace/.
Solution solveLogGs(const Problem& problem, const SolverOptions& options);
/// The robust default Method::Hbvp (paper_mode == false); logspace/.
/// With `scratch` (a Solver's), in memory kept from its earlier solves.
Solution solveLogMultigrid(const Problem& problem, const SolverOptions& options,
                           LogScratch* scratch = nullptr);
/// The same, warm-started from an earlier field (replanning); logspace/log_multigrid.cpp.
/// No solution when the warm start is not worth it (too many new cells, or its polish did not
/// converge quickly); `why` says which, and the caller solves cold.
struct WarmAttempt {
  std::optional<Solution> solution;
  std::string why;
  double spent_ms = 0.0;  // time of the failed attempt
};
WarmAttempt solveLogMultigridWarm(const Problem& problem, const SolverOptions& options,
                                  const Field& initial, LogScratch* scratch = nullptr);

}  // namespace hbvp::detail
