// BVP-SOR: eq. (3), lexicographic sweeps with the paper's omega = 4 / (2 + sqrt(4 - c^2)),
// c = cos(pi/m) + cos(pi/n), m x n the grid size.

#include "solve/methods.hpp"
#include "solve/stationary.hpp"

namespace hbvp::detail {

Solution solveSor(const Problem& problem, const SolverOptions& options) {
  const double w = options.sor_omega;  // range checked by SolverOptions::validate
  const double omega = w > 0.0 ? w : paperSorOmega(problem.width(), problem.height());
  return runStationary(problem, options, Order::Lexicographic, omega);
}

}  // namespace hbvp::detail
