#pragma once
#include <cstdint>

#include "hbvp/grid.hpp"
#include "hbvp/problem.hpp"

namespace hbvp {

/// 1 for every goal and every free cell 4-connected to a goal, 0 elsewhere. A BVP field is
/// non-trivial (q > 0) exactly on these cells; the rest hold q = 0 (ln q = -inf).
Grid<std::uint8_t> reachableFromGoals(const Problem& problem);

}  // namespace hbvp
