#include "hbvp/error.hpp"
#include "solve/methods.hpp"

namespace hbvp::detail {

Solution solveSor(const Problem&, const SolverOptions&) { throw Error("solveSor: not implemented yet"); }

}  // namespace hbvp::detail
