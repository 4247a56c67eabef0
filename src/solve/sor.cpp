// BVP-SOR: eq. (3), lexicographic sweeps with the paper's omega = 4 / (2 + sqrt(4 - c^2)),
// c = cos(pi/m) + cos(pi/n), m x n the grid size.
#include <cstdio>
#include <string>

#include "hbvp/error.hpp"
#include "solve/methods.hpp"
#include "solve/stationary.hpp"

namespace hbvp::detail {

Solution solveSor(const Problem& problem, const SolverOptions& options) {
  const double w = options.sor_omega;
  if (!(w >= 0.0 && w < 2.0)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", w);
    throw InputError("solver.sor_omega = " + std::string(buf) +
                     ": must lie in (0, 2), or be 0 for the paper's omega");
  }
  const double omega = w > 0.0 ? w : paperSorOmega(problem.width(), problem.height());
  return runStationary(problem, options, Order::Lexicographic, omega);
}

}  // namespace hbvp::detail
