#include "logspace/log_bands.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "logspace/log_march.hpp"

namespace hbvp::detail {
namespace {

constexpr double kAcceptRange = 25.0;   // accept w >= e^-25 relative to the front level
constexpr double kCutMargin = 8.0;      // and l >= l_cut + 8 (truncation error ~ e^-16)
constexpr double kPolishTarget = 1e-9;  // relative residual of the second, w-form solve
constexpr int kPolishKrylov = 60;
constexpr int kRetryKrylov = 400;  // the second stage's budget for a band retried (below)
constexpr double kInitialExtent = 30.0;
constexpr int kBandKrylov = 300;

bool hasOpenNeighbour(const PaddedProblem& pp, const std::vector<std::uint8_t>& done,
                      std::size_t i) {
  for (int k = 0; k < 4; ++k) {
    const std::size_t t = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + pp.offset[k]);
    if (!done[t] && pp.nodes[t] == Node::Free) return true;
  }
  return false;
}

}  // namespace

const std::vector<double>& bandSweep(const PaddedProblem& pp, LogWorkspace& ws, BandScratch& s,
                                     std::vector<std::uint32_t>& goal_order, BandStats& stats,
                                     const Stopwatch& clock, const SolverOptions& options) {
  std::vector<double>& l = s.l;
  std::vector<std::uint8_t>& done = s.done;
  std::vector<std::uint32_t>& front = s.front;
  std::vector<std::uint32_t>& band = s.band;
  std::vector<std::uint32_t>& next_front = s.next_front;
  std::vector<double>& lc = s.lc;
  l.assign(pp.size(), kNegInf);
  done.assign(pp.size(), 0);
  front.clear();
  WSystem& sys = ws.sys;
  WAmg& amg = ws.amg;
  std::vector<double>& d = ws.d;
  lc.reserve(sys.cell.capacity());
  for (std::size_t i = 0; i < pp.size(); ++i) {
    if (pp.nodes[i] == Node::Goal) {
      l[i] = 0.0;
      done[i] = 1;
      front.push_back(static_cast<std::uint32_t>(i));
    }
  }
  double level = 0.0;
  double extent = kInitialExtent;
  int stage2_budget = kPolishKrylov;
  const std::function<bool()> stop = [&] { return options.stopRequested(1e-3 * clock.ms()); };
  while (!front.empty()) {
    if (options.stopRequested(1e-3 * clock.ms())) {
      stats.timed_out = true;
      break;
    }
    band.clear();
    marchFrom(pp, l, done, front, level - extent, band, s.march);
    if (band.empty()) break;
    ++stats.bands;
    // Band cells are marked done by the march; unmark them (they are unknowns now).
    double lref = kNegInf;
    for (std::uint32_t i : band) {
      done[i] = 0;
      lref = std::max(lref, l[i]);
    }
    if (!ws.build(pp, band, l, stop)) {  // the band's cells stay unknown (-inf)
      for (std::uint32_t i : band) l[i] = kNegInf;
      stats.timed_out = true;
      break;
    }
    const std::size_t n = sys.n;
    lc.assign(n + 1, lref);
    lc[n] = kNegInf;
    sys.setCoefficients(lc);
    amg.update();
    // Stage 1 solves for w itself: (I - B) w = g, g = r + 1 - sum_k b_k.
    for (std::size_t j = 0; j < n; ++j) {
      sys.rhs[j] += 1.0 - sys.b[0][j] - sys.b[1][j] - sys.b[2][j] - sys.b[3][j];
    }
    const KrylovResult kr = solveBicgstab(
        sys, amg, d, ws.work,
        {.max_iterations = kBandKrylov, .floor = 1e-300, .rel2 = 1e-13, .solve_for_w = true}, stop);
    stats.krylov_iterations += kr.iterations;
    if (stop()) {  // no second stage for a band whose first one was cut short
      for (std::uint32_t i : band) l[i] = kNegInf;
      stats.timed_out = true;
      break;
    }
    // Stage 1 fixed the scale; its relative accuracy fades with w (absolute error ~ 1e-13), so
    // cells below e^-25 count as failed (q = 0, like the cut). Stage 2 solves the w-system at
    // the stage-1 estimate, which is well scaled: accurate everywhere else in the band.
    const double wmin = std::exp(-kAcceptRange);
    for (std::size_t j = 0; j < n; ++j) lc[j] = d[j] >= wmin ? lref + std::log(d[j]) : kNegInf;
    sys.setCoefficients(lc);
    amg.update();
    const KrylovResult k2 = solveBicgstab(
        sys, amg, d, ws.work,
        {.target = kPolishTarget, .max_iterations = stage2_budget, .floor = 0.05}, stop);
    stats.krylov_iterations += k2.iterations;
    for (std::size_t j = 0; j < n; ++j) lc[j] += std::log(std::max(1.0 + d[j], 0.05));
    // Cells that do not satisfy eq. (2) to a small relative residual fail too (a meaningless
    // stage-1 value may not have been repaired).
    sys.setCoefficients(lc);
    constexpr double kAcceptResidual = 1e-6;
    for (std::size_t j = 0; j < n; ++j) {
      if (!(std::abs(sys.rhs[j]) <= kAcceptResidual)) lc[j] = kNegInf;
    }
    // Largest good value next to the cut: free cells beyond the band (still -inf in l) or
    // failed band cells. Accepted cells must lie kCutMargin above it.
    double lcut_fail = kNegInf, lcut_end = kNegInf;
    for (std::size_t j = 0; j < n; ++j) {
      if (lc[j] == kNegInf) continue;
      for (int k = 0; k < 4; ++k) {
        const std::uint32_t m = sys.nb[k][j];
        if (m < n && lc[m] == kNegInf) lcut_fail = std::max(lcut_fail, lc[j]);
        if (m == n) {
          const std::size_t t =
              static_cast<std::size_t>(static_cast<std::ptrdiff_t>(sys.cell[j]) + pp.offset[k]);
          if (!done[t] && pp.nodes[t] == Node::Free && l[t] == kNegInf) {
            lcut_end = std::max(lcut_end, lc[j]);
          }
        }
      }
    }
    const double lcut = std::max(lcut_fail, lcut_end);
    double threshold = lcut + kCutMargin;
    std::size_t accepted = 0;
    for (std::size_t j = 0; j < n; ++j) accepted += lc[j] >= threshold;
    if (accepted == 0 && extent > 1e4) {  // cannot happen on a sane map: accept what we have
      threshold = kNegInf;
      for (std::size_t j = 0; j < n; ++j) accepted += lc[j] > kNegInf;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const std::uint32_t i = sys.cell[j];
      if (lc[j] >= threshold && lc[j] > kNegInf) {
        l[i] = lc[j];
        done[i] = 1;
      } else {
        l[i] = kNegInf;
      }
    }
    // Nothing accepted because cells near the front failed, not because the band ended too
    // soon: the second stage stopped at its budget short of the target. The same band once more
    // with a larger budget; a wider band, as below, only makes that stage harder (on rooms
    // joined by one-cell doors at 2049^2 the bands grew to most of the map and never passed).
    if (accepted == 0 && lcut_fail >= lcut_end && stage2_budget == kPolishKrylov) {
      stage2_budget = kRetryKrylov;
      continue;
    }
    stage2_budget = kPolishKrylov;
    if (accepted == 0) {
      extent *= 2.0;
      continue;
    }
    // Accepted cells in goal-side-first order (the band order is the march order).
    for (std::uint32_t i : band) {
      if (done[i]) goal_order.push_back(i);
    }
    next_front.clear();
    for (std::uint32_t i : front) {
      if (hasOpenNeighbour(pp, done, i)) next_front.push_back(i);
    }
    for (std::uint32_t i : band) {
      if (done[i] && hasOpenNeighbour(pp, done, i)) next_front.push_back(i);
    }
    front.swap(next_front);
    level = threshold;
    // The march underestimates q in open areas, so a band that is cut off too close behind
    // its front (the cut, not the accuracy, limited acceptance) needs a larger extent; a band
    // whose far part was beyond the accurate range wasted work and can be smaller.
    if (lcut_end >= lcut_fail) {
      if (lcut_end + kCutMargin > lref - 0.7 * kAcceptRange) {
        extent = std::min(extent * 2.0, 4096.0);
      }
    } else {
      extent = std::max(extent / 1.5, kInitialExtent);
    }
  }
  return l;
}

}  // namespace hbvp::detail
