#include "hbvp/error.hpp"
#include "solve/methods.hpp"

namespace hbvp::detail {

Solution solveLogGs(const Problem&, const SolverOptions&) {
  throw Error("solveLogGs: not implemented yet");
}

}  // namespace hbvp::detail
