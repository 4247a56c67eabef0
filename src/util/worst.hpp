#pragma once
// The running maximum of the residual norms, NaN included.

namespace hbvp::detail {

/// worst = max(worst, r), where a NaN, once met, stays the result. (`if (!(r <= worst))
/// worst = r` lets the next number replace it: r <= NaN is false.)
inline void raiseWorst(double& worst, double r) {
  if (r > worst || r != r) worst = r;
}

}  // namespace hbvp::detail
