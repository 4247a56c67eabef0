#pragma once
// Test-only oracle: the exact discrete solution q = 1 - p of eq. (2) by Eigen's SparseLU,
// compiled once (solve_oracle.cpp, the library hbvp_test_oracle) because SparseLU is slow to
// compile.

#include "hbvp/grid.hpp"
#include "hbvp/problem.hpp"

namespace hbvp::testing {

/// q on every cell: 1 on goals, 0 on obstacles, the solution of (I - W) q = b on free cells.
Grid<double> directSolveQ(const Problem& pb);

}  // namespace hbvp::testing
