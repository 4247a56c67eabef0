#pragma once
// The iteration loop shared by BVP-GS (lexicographic and red-black) and BVP-SOR: sweep, measure
// the stopping norm, detect divergence, honour the iteration and time limits, fill the report.
#include "hbvp/solver.hpp"
#include "qspace/relax.hpp"

namespace hbvp::detail {

/// Method::Gs (lexicographic) and Method::GsRedBlack.
Solution solveGaussSeidel(const Problem& problem, const SolverOptions& options);
/// Method::Sor, eq. (3).
Solution solveSor(const Problem& problem, const SolverOptions& options);

/// Solves `problem` by repeated sweeps in `order` with relaxation factor `omega` (1: GS).
Solution runStationary(const Problem& problem, const SolverOptions& options, Order order,
                       double omega);

/// Divergence rule shared by all linear solvers: the norm is non-finite or has grown by more
/// than 1e3 over the first one.
inline bool isDiverging(double norm, double first) {
  return !std::isfinite(norm) || (first > 0.0 && norm > 1e3 * first);
}

}  // namespace hbvp::detail
