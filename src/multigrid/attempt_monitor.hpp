#pragma once
// When the default solver's q-space attempt (fmg_linear.cpp, solveLinearAttempt) gives up
// before its budget of cycles (kAttemptCycles): when reachable cells hold q = 0 from cycle 3
// on and their number fell by less than 10% over the last two cycles. q then underflows there
// for real (a region q has not reached yet shrinks by more each cycle), and only the
// log-space path can represent the field.
//
// No rule judges the pace of convergence. Rules that did (a chase of the tail of q, noise
// around a floor, stagnation over 32 cycles), chosen from the shared maps' cycle traces, gave
// up on generated maps and on shared maps at eps > 0 that converge later: a front moving into
// deep rooms settles about 10 units of ln q a cycle, and its max-norm plateaus and swings on
// the way (on a generated rooms map at eps = 1 it stays flat for over 100 cycles, then
// converges), so no rule over a few dozen cycles tells a slow attempt from a hopeless one. A
// log-space solve costs hundreds of q-space cycles, so the budget alone bounds what a hopeless
// attempt costs (docs/numerics.md, "When the q-space attempt gives up").
#include <string>

namespace hbvp::detail {

class AttemptMonitor {
 public:
  /// After cycle j (1, 2, ...): the reachable cells at q = 0. True when the attempt should
  /// give up.
  bool record(int j, long long underflowed) {
    lost_[0] = lost_[1];
    lost_[1] = lost_[2];
    lost_[2] = underflowed;
    if (underflowed == 0) return false;
    why_ = std::to_string(underflowed) + " cells underflow to q = 0";
    return j >= 3 && 10 * (lost_[0] - underflowed) < lost_[0];
  }
  /// Why the last record() gave up.
  const std::string& why() const { return why_; }

 private:
  long long lost_[3] = {};  // the last three cycles' counts, oldest first
  std::string why_;
};

}  // namespace hbvp::detail
