#include "hbvp/error.hpp"
#include "solve/methods.hpp"

namespace hbvp::detail {

Solution solveMultigridLinear(const Problem&, const SolverOptions&) {
  throw Error("solveMultigridLinear: not implemented yet");
}

}  // namespace hbvp::detail
