#pragma once
// The log-space solvers' entry points: LogGs (log_gauss_seidel.cpp) and the robust default's
// last resort, the log-space multigrid (log_multigrid.cpp).
#include <optional>
#include <string>

#include "hbvp/solver.hpp"

namespace hbvp::detail {

struct LogScratch;  // log_workspace.hpp; null: allocate afresh

/// Method::LogGs.
Solution solveLogGs(const Problem& problem, const SolverOptions& options);
/// The robust default Method::Hbvp where q leaves double's range.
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
