#pragma once
// When the default solver's q-space attempt (fmg_linear.cpp, solveLinearAttempt) gives up
// before its budget of cycles (kAttemptCycles): when reachable cells hold q = 0 and their
// number fell by less than 10% over the last kWindow cycles. q then underflows there for real,
// and only the log-space path can represent the field.
//
// The window is long because a region that q has not reached yet can shrink slowly at first:
// in rooms behind walls 2-3 cells thick the FMG start leaves most cells at q = 0, and for the
// first few cycles their number falls by 1-3% a cycle before the region fills. Where q
// underflows for real the count levels off instead, at the cells below double's range, and a
// cycle of waiting costs about a hundredth of the log-space solve that follows.
//
// No rule judges the pace of convergence. Rules that did (a chase of the tail of q, noise
// around a floor, stagnation over 32 cycles), chosen from the shared maps' cycle traces, gave
// up on generated maps and on shared maps at eps > 0 that converge later: a front moving into
// deep rooms settles about 10 units of ln q a cycle, and its max-norm plateaus and swings on
// the way (on a generated rooms map at eps = 1 it stays flat for over 100 cycles, then
// converges), so no rule over a few dozen cycles tells a slow attempt from a hopeless one. A
// log-space solve costs hundreds of q-space cycles, so the budget alone bounds what a hopeless
// attempt costs (docs/numerics.md, "When the q-space attempt gives up").
#include <array>
#include <string>

namespace hbvp::detail {

class AttemptMonitor {
 public:
  static constexpr int kWindow = 8;  // cycles

  /// After cycle j (1, 2, ...): the reachable cells at q = 0. True when the attempt should
  /// give up.
  bool record(int j, long long underflowed) {
    long long& slot = counts_[static_cast<std::size_t>(j % kWindow)];
    const long long then = slot;  // cycle j - kWindow's count
    slot = underflowed;
    if (underflowed == 0) return false;
    why_ = std::to_string(underflowed) + " cells underflow to q = 0";
    return j > kWindow && 10 * (then - underflowed) < then;
  }
  /// Why the last record() gave up.
  const std::string& why() const { return why_; }

 private:
  std::array<long long, kWindow> counts_{};  // cycle j's count at j % kWindow
  std::string why_;
};

}  // namespace hbvp::detail
