#include "hbvp/error.hpp"
#include "solve/methods.hpp"

namespace hbvp::detail {

Solution solveGaussSeidel(const Problem&, const SolverOptions&) { throw Error("solveGaussSeidel: not implemented yet"); }

}  // namespace hbvp::detail
