#pragma once
// The relative residual of eq. (2) on a field stored as ln q, the figure every solve reports and
// the default criterion (StopCriterion::RelativeResidual) tests.
#include "hbvp/solver.hpp"

namespace hbvp::detail {

/// max over the free cells with a finite ln q of |sum_nb w_nb e^(l_nb - l_c) - 1|, cells outside
/// the map at -inf (q = 0). A NaN anywhere a free cell reads it is returned as NaN. `log_q` has
/// the problem's size.
double logRelativeResidual(const Problem& problem, const Grid<double>& log_q);

}  // namespace hbvp::detail
