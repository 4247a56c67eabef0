// BVP-GS: Gauss-Seidel on eq. (2), lexicographic (the paper's) or red-black (vectorisable).
#include "solve/methods.hpp"
#include "solve/stationary.hpp"

namespace hbvp::detail {

Solution solveGaussSeidel(const Problem& problem, const SolverOptions& options) {
  const Order order = options.method == Method::GsRedBlack ? Order::RedBlack : Order::Lexicographic;
  return runStationary(problem, options, order, 1.0);
}

}  // namespace hbvp::detail
