#pragma once
// When the default solver's q-space attempt (fmg_linear.cpp, solveLinearAttempt) stops early:
// the finest level records every cycle's stopping norm (max relative residual), the number of
// reachable cells at q = 0 and the smallest q > 0, and gives up when the tolerance is out of
// reach, so that a failed attempt costs a bounded number of cycles before the next path:
// - cells at q = 0 whose number has stopped falling fast: q underflows there for real (a
//   region q has not reached yet shrinks by more each cycle);
// - from cycle kPatience on, the pace of convergence:
//   - the smallest q falling by at least 4x in each of the last kChase cycles (the
//     correction's floor, GalerkinHierarchy::correct, allows 10x) while the norm stays above
//     1: the corrections chase a tail of q far below the iterate's, about a decade per cycle,
//     and eq. (2) holds nowhere near it;
//   - no new lowest norm for kNoise cycles, over which the norm spans more than a factor 3:
//     noise around a floor it cannot go below, not a front moving through the tail of q,
//     whose norm stays flat;
//   - a norm that fell by less than 10% over the whole window: stagnation.
// Why the pace rules wait: a front moving into deep rooms settles about 10 units of ln q a
// cycle, and its max-norm swings and plateaus on the way, so no rule over a few dozen cycles
// tells a slow attempt from a hopeless one; and a log-space solve costs hundreds of q-space
// cycles, so an attempt that may still converge is worth kPatience of them (docs/numerics.md,
// "When the q-space attempt gives up"). The underflow rule, which sees q leave double's range
// for good, stays immediate.
#include <algorithm>
#include <limits>
#include <string>

#include "util/format.hpp"

namespace hbvp::detail {

class AttemptMonitor {
 public:
  /// The cycles before the pace rules apply (above).
  static constexpr int kPatience = 150;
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
    if (j < kPatience) return false;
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
