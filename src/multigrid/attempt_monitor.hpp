#pragma once
// When the default solver's q-space attempt (fmg_linear.cpp, solveLinearAttempt) stops early:
// the finest level records every cycle's stopping norm (max relative residual), the number of
// reachable cells at q = 0 and the smallest q > 0, and gives up as soon as the tolerance is
// out of reach, so that a failed attempt costs a few cycles before the next path:
// - cells at q = 0 whose number has stopped falling fast: q underflows there for real (a
//   region q has not reached yet shrinks by more each cycle);
// - the smallest q falling by at least 4x in each of the last kChase cycles (the correction's
//   floor, GalerkinHierarchy::correct, allows 10x) while the norm stays above 1: the
//   corrections chase a tail of q far below the iterate's, about a decade per cycle, and
//   eq. (2) holds nowhere near it. Before this rule small_maze and large_maze spent 44 and 45
//   cycles on it (norms swinging between 1 and 1e10). A tail front that converges keeps the
//   norm below 1 (AR0500SR: 0.3 over 15 such cycles, then converged at cycle 23);
// - no new lowest norm for kNoise cycles, over which the norm spans more than a factor 3:
//   noise around a floor it cannot go below (nav2_warehouse: about 1e-4 from cycle 20 on,
//   which the window rule below saw at cycle 51), not a front moving through the tail of q,
//   whose norm stays flat (8room_000: 0.19-0.20 for 27 cycles, converged at cycle 52);
// - a norm that fell by less than 10% over the whole window: stagnation (nav2_warehouse
//   plateaus for about 10 cycles and then converges).
// Slow but steady convergence is not cut short: the max-norm of the relative residual is set
// by the tail of q, which the coarse corrections cannot resolve (it is below their rounding
// error) and which converges late, after wild swings (Milan_1_1024: 1e33 at cycle 6, 6e8 at
// cycle 16, 5e-8 at cycle 22). A 12-cycle window measured worse than 32: it gave up on
// 8room_000 (1357 against 554 ms) and AR0500SR (148 against 90 ms), which converge in 52 and
// 23 cycles, and saved less on the mazes that cannot converge. The rules were chosen from
// the cycle traces of all 16 shared maps (docs/numerics.md).
#include <algorithm>
#include <limits>
#include <string>

#include "util/format.hpp"

namespace hbvp::detail {

class AttemptMonitor {
 public:
  /// After cycle j (1, 2, ...): its norm, underflowed count and smallest q > 0. True when
  /// the attempt should give up.
  bool record(int j, double n, long long underflowed, double min_q) {
    shift(recent_, n);
    shift(lost_, underflowed);
    shift(lowest_, min_q);
    const bool better = n < best_ && underflowed == 0;
    since_best_ = better ? 0 : since_best_ + 1;
    if (better) best_ = n;
    if (underflowed > 0) {
      why_ = std::to_string(underflowed) + " cells underflow to q = 0";
      return j >= 3 && 10 * (lost_[kWindow - 2] - underflowed) < lost_[kWindow - 2];
    }
    if (chasing(j)) {
      why_ = "smallest q falling " + std::to_string(kChase) +
             " cycles in a row at relative residual > 1: q spans more than the corrections "
             "follow";
      return true;
    }
    why_ = "relative residual " + formatNumber(n) + " converging too slowly";
    return noisy() || (j > kWindow && lost_[0] == 0 && !(n < 0.9 * recent_[0]));
  }
  /// Why the last record() gave up.
  const std::string& why() const { return why_; }

 private:
  static constexpr int kWindow = 32;
  static constexpr int kChase = 8;
  static constexpr int kNoise = 10;

  // The last kWindow + 1 values, oldest first.
  template <typename T>
  static void shift(T (&a)[kWindow + 1], T v) {
    std::copy(a + 1, a + kWindow + 1, a);
    a[kWindow] = v;
  }
  bool chasing(int j) const {
    if (j <= kChase) return false;
    for (int k = kWindow - kChase + 1; k <= kWindow; ++k) {
      if (lost_[k] != 0 || !(recent_[k] > 1.0) || !(lowest_[k] < 0.25 * lowest_[k - 1])) {
        return false;
      }
    }
    return true;
  }
  bool noisy() const {
    if (since_best_ < kNoise) return false;
    const double* w = recent_ + kWindow + 1 - kNoise;
    const auto [lo, hi] = std::minmax_element(w, w + kNoise);
    return *hi > 3.0 * *lo;
  }

  double recent_[kWindow + 1] = {};
  long long lost_[kWindow + 1] = {};
  double lowest_[kWindow + 1] = {};
  double best_ = std::numeric_limits<double>::infinity();
  int since_best_ = 0;
  std::string why_;
};

}  // namespace hbvp::detail
