#include "solve/methods.hpp"

namespace hbvp::detail {

// Placeholder until the log-space solver lands: the linear multigrid.
Solution solveLogMultigrid(const Problem& problem, const SolverOptions& options) {
  return solveMultigridLinear(problem, options);
}

}  // namespace hbvp::detail
