#include "solve/methods.hpp"

namespace hbvp::detail {

Solution solveLogMultigridWarm(const Problem& problem, const SolverOptions& options, const Field&) {
  Solution s = solveLogMultigrid(problem, options);
  s.report.note = "warm start not implemented yet: solved cold";
  return s;
}

}  // namespace hbvp::detail
