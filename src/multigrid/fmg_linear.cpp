// The paper's HBVP in q-space (Method::HbvpPaper): Algorithm 1
// (FMG) and Algorithm 2 (V-cycle), line by line, on the hierarchy of multigrid/hierarchy.hpp.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "multigrid/attempt_monitor.hpp"
#include "multigrid/fmg.hpp"
#include "multigrid/galerkin.hpp"
#include "multigrid/goal_relaxation.hpp"
#include "multigrid/hierarchy.hpp"
#include "qspace/relax.hpp"
#include "qspace/stationary.hpp"
#include "qspace/worklist_relaxation.hpp"
#include "util/format.hpp"

namespace hbvp::detail {
namespace {

using Clock = std::chrono::steady_clock;

// The default solver's q-space attempt: Galerkin levels down to 8 cells per side (solved by
// banded LU), and a budget of fine cycles (measured to convergence: 5 to 52 on the shared
// maps, against 26 to 194 with dilated masks).
constexpr int kAttemptCoarsestCells = 8;
constexpr int kAttemptCycles = 200;
constexpr int kAttemptCoarseCycles = 20;

class LinearFmg {
 public:
  /// `attempt`: one of the default solver's q-space attempts (solveLinearAttempt): intermediate
  /// levels get at most kAttemptCoarseCycles, and the finest level gives up where q underflows
  /// for good (multigrid/attempt_monitor.hpp).
  /// `ws` (may be null): the levels are built in its buffers (Galerkin levels updated around
  /// the cells that changed since its last problem, where few did) and handed back by the
  /// destructor. `gauge` (Galerkin levels only, may be null): solve for u = q / g.
  /// `mg`: the cycles' settings (the paper's options, or the attempt's own).
  LinearFmg(const Problem& pb, const SolverOptions& opt, const PaperMultigridOptions& mg,
            bool attempt, FmgScratch* ws, const Gauge* gauge = nullptr)
      : opt_(opt), mg_(mg), ws_(ws), attempt_(attempt), start_(Clock::now()) {
    if (mg.coarse_mask == PaperMultigridOptions::CoarseMask::Galerkin) {
      levels_.emplace_back();
      buildGalerkinLevels(pb, mg, ws, levels_[0], galerkin_, gauge);
      galerkin_->setCoarseVisits(attempt ? kAttemptCoarseVisits : 1);
    } else {
      if (ws != nullptr) levels_ = std::move(ws->dilated);
      buildHierarchy(pb, mg, levels_);
    }
    local_sweeps_ =
        mg.coarse_mask == PaperMultigridOptions::CoarseMask::Injection ? 0 : mg.goal_sweeps;
    if (local_sweeps_ > 0) {
      for (QLevel& L : levels_) findGoalNeighbourhood(L, mg.goal_radius, L.near_goal);
    }
    rows_above_.reserve(static_cast<std::size_t>(levels_[0].h) + 2);
    order_ = mg.smoother == PaperMultigridOptions::Smoother::Lexicographic ? Order::Lexicographic
                                                                           : Order::RedBlack;
    setup_ms_ = std::chrono::duration<double>(Clock::now() - start_).count() * 1e3;
  }
  ~LinearFmg() {
    if (ws_ == nullptr) return;
    if (galerkin_) {
      returnGalerkinLevels(*ws_, levels_[0], galerkin_);
    } else {
      ws_->dilated = std::move(levels_);
    }
  }
  LinearFmg(const LinearFmg&) = delete;
  LinearFmg& operator=(const LinearFmg&) = delete;

  /// Attempt mode: the finest level spent its budget of cycles without meeting the tolerance
  /// (it did not give up: q did not underflow).
  bool ranOutOfCycles() const { return out_of_cycles_; }

  /// Algorithm 1 from scratch, or (initial != nullptr) V-cycles from an earlier field.
  Solution run(const Field* initial = nullptr) {
    SolveReport rep;
    rep.method = opt_.method;
    rep.criterion = opt_.criterion;
    const int N = levelCount() - 1;  // index of the coarsest level
    rep.levels = N + 1;
    rep.per_level.resize(static_cast<std::size_t>(N + 1));
    rep.history.reserve(
        static_cast<std::size_t>(N == 0 ? std::min(opt_.max_iterations, 1 << 16) : mg_.max_cycles));
    for (int k = 0; k <= N; ++k) {
      // per_level is coarsest first.
      const bool q = k < static_cast<int>(levels_.size());
      const std::size_t g = static_cast<std::size_t>(k - 1);
      rep.per_level[N - k].width = q ? levels_[k].w : galerkin_->level(g).w;
      rep.per_level[N - k].height = q ? levels_[k].h : galerkin_->level(g).h;
    }
    const auto t0 = start_;  // time limits and time_ms count the setup too
    rep.setup_ms = setup_ms_;
    if (initial != nullptr && N >= 1) {
      // Warm start (replanning): V-cycles on the finest level from the previous q; obstacles
      // and goals keep their Dirichlet values, cells without a previous value start at 0.
      startFromField(levels_[0], *initial);
      rep.reason = fmgLevel(0, rep, t0, false);
    } else if (galerkin_ && N >= 1) {
      // Algorithm 1 on the Galerkin levels (a fixed kGalerkinFmgCycles per level: with
      // Galerkin operators one V-cycle per level already gives the next level a start at
      // discretisation accuracy), then the finest level to the tolerance.
      galerkin_->fmgStart(levels_[0], kGalerkinFmgCycles, coarse_ms_);
      relaxNearGoal(levels_[0]);
      for (std::size_t g = 0; g < coarse_ms_.size(); ++g) {
        LevelReport& lr = rep.per_level[static_cast<std::size_t>(N - 1) - g];
        lr.iterations = g + 1 == coarse_ms_.size() ? 1 : kGalerkinFmgCycles;
        lr.time_ms = coarse_ms_[g];
      }
      rep.reason = fmgLevel(0, rep, t0, false);
    } else {
      rep.reason = solveCoarsest(rep, N == 0);
      // Algorithm 1, lines 4-15: from the coarsest level to the finest.
      for (int k = N; k >= 1 && rep.reason != StopReason::Diverging &&
                      rep.reason != StopReason::TimeLimit && !gave_up_;
           --k) {
        rep.reason = fmgLevel(k - 1, rep, t0, true);
      }
    }
    if (underflowed_ > 0 && rep.note.empty()) {
      rep.note = std::to_string(underflowed_) +
                 " reachable free cells hold q = 0 (underflow), so the relative residual is "
                 "undefined there; use the default (Method::Hbvp), which solves in log space there";
    }
    Solution sol{toField(levels_[0]), std::move(rep)};
    // The finest level's last norm pass read the u the field was taken from.
    sol.report.max_relative_residual =
        last_norm_ ? maxRelativeResidual(levels_[0], *last_norm_) : maxRelativeResidual(levels_[0]);
    sol.report.time_ms = std::chrono::duration<double>(Clock::now() - t0).count() * 1e3;
    return sol;
  }

 private:
  // What the relative residual of solution level k counts besides its maximum: the nodes at
  // or above `mark` give the rows of the next band cycle, those at or above `above_mark`
  // (listed by row in rows_above) the leftover relaxation's seeds.
  struct NormMarks {
    bool bands;
    double mark, above_mark;
    std::vector<int>* rows_above;
  };
  NormMarks normMarks(int k) {
    const bool bands = k == 0 && bandsAllowed();
    const bool leftovers = k == 0 && leftoversAllowed();
    const double inf = std::numeric_limits<double>::infinity();
    return {bands, bands ? kDropBelow * opt_.tolerance : inf, leftovers ? opt_.tolerance : inf,
            leftovers ? &rows_above_ : nullptr};
  }
  // Stopping norm of the solution level k after a sweep or a cycle whose update is `update`.
  double norm(int k, double update) {
    if (opt_.criterion == StopCriterion::UpdateMaxNorm) {
      underflowed_ = 0;
      return update;
    }
    const NormMarks m = normMarks(k);
    return takeNorm(k, m, relativeResidual(levels_[k], m.mark, m.above_mark, m.rows_above));
  }
  double takeNorm(int k, const NormMarks& m, const RelativeResidual& rr) {
    if (k == 0) last_norm_ = rr;
    above_ = rr.above;
    underflowed_ = rr.underflowed;
    negative_ = rr.negative;
    min_q_ = rr.min_q;
    active_ = m.bands ? rr.active : RowBand::all(levels_[k].h);
    return rr.max;
  }
  // Algorithm 1, line 12 (the post-smoothing of solution level k, on the rows of `band`),
  // then the cycle's update norm and stopping norm, n; returns the update norm. Smoothing a
  // whole level red-black, the norms are taken in the same pass over memory.
  double postSmoothThenNorms(int k, RowBand band, double& n) {
    QLevel& L = levels_[k];
    const int sweeps = mg_.post_smooth;
    if (band.covers(L.h) && order_ == Order::RedBlack &&
        opt_.criterion != StopCriterion::UpdateMaxNorm) {
      const NormMarks m = normMarks(k);
      const CycleNorms c = redBlackSweepThenNorms(L, sweeps, m.mark, m.above_mark, m.rows_above);
      n = takeNorm(k, m, c.residual);
      return c.update;
    }
    if (band.covers(L.h)) {
      relaxTimes<false>(L, order_, sweeps);
    } else {
      redBlackSweepRows(L, false, sweeps, band);
    }
    const double update = takeChange(L);
    n = norm(k, update);
    return update;
  }

  // The rows the next cycle of solution level k works on: those holding a node that passes a
  // residual to the coarse levels (at or above kDropBelow x tolerance; the others have
  // settled), with kBandMargin rows on either side, or every row.
  RowBand nextBand(int k) const {
    const QLevel& L = levels_[k];
    const RowBand all = RowBand::all(L.h);
    if (!bandsAllowed() || k != 0 || active_.first > active_.last) return all;
    const RowBand band{active_.first - kBandMargin, active_.last + kBandMargin};
    return band.last - band.first + 1 > kBandAtMost * L.h ? all : band;
  }
  bool bandsAllowed() const {
    return dropsConverged() && galerkin_ && order_ == Order::RedBlack && local_sweeps_ == 0 &&
           !bands_off_;
  }
  bool leftoversAllowed() const { return dropsConverged() && opt_.hbvp.leftover_relaxation; }
  bool met(double n) const { return n <= opt_.tolerance && underflowed_ == 0 && negative_ == 0; }
  // Interpolation fitted to the field, once per solve, in the attempts at eps = 0, after the
  // finest level's cycle of norm n (see kFitBelow).
  bool fitNow(double n) const {
    return attempt_ && galerkin_ && !fit_done_ && dropsConverged() && levels_[0].epsilon == 0.0 &&
           !levels_[0].gauge.drift() && n < kFitBelow &&
           min_q_ * std::exp(levels_[0].gauge.shift) < kFitDeeperThan;  // q, not u
  }

  // After a fine cycle of norm n (update: its update norm) that missed the tolerance: where few
  // nodes are still at or above it, relax them one by one (worklist_relaxation.hpp) and keep
  // the result if every node then meets the tolerance, with n its norm; otherwise the level is
  // left exactly as the cycle left it, so that an attempt that fails costs only time.
  void relaxLeftovers(double& n, double update, SolveReport& rep) {
    if (!leftoversAllowed() || met(n) || underflowed_ > 0 || negative_ > 0 || above_ == 0) return;
    QLevel& L = levels_[0];
    const long long cap =
        std::max(kLeftoverMinBudget, static_cast<long long>(L.w) * L.h / kLeftoverCellsPerUpdate);
    if (above_ > cap / kLeftoverSeedsAtMost) return;
    WorklistScratch& scratch = ws_ != nullptr ? ws_->worklist : worklist_;
    const WorklistOutcome w = relaxAboveThreshold(
        L, rows_above_, opt_.tolerance, std::min(cap, kLeftoverUpdatesPerSeed * above_), scratch);
    if (!w.drained) return;
    const double relaxed = norm(0, update);
    if (met(relaxed)) {
      n = relaxed;
      rep.local_relaxations = w.relaxations;
      return;
    }
    undoRelaxations(L, scratch);  // rounding: the vector pass sums in another order
    n = norm(0, update);
  }

  // Algorithm 1, line 2: "solve exactly the coarsest grid" with SOR (the paper: GS or SOR),
  // with omega for the level's own (perturbed) stencil: see stencilSorOmega.
  // When the coarsest level is the only one, it is the solve itself and stops on the criterion.
  StopReason solveCoarsest(SolveReport& rep, bool only_level) {
    const auto t = Clock::now();
    const int N = static_cast<int>(levels_.size()) - 1;
    QLevel& L = levels_[N];
    const double omega = stencilSorOmega(L);
    const int limit = only_level ? opt_.max_iterations : kCoarsestSweeps;
    StopReason reason = StopReason::IterationLimit;
    double first = 0.0, n = 0.0;
    int it = 0;
    while (it < limit) {
      ++it;
      const double update = relax<false, true>(L, Order::Lexicographic, omega);
      if (it == 1) first = update;
      if (isDiverging(update, first)) {
        reason = StopReason::Diverging;
        break;
      }
      n = only_level ? norm(N, update) : update;
      if (only_level) rep.history.push_back(n);
      if (only_level ? met(n) : update <= kCoarsestTolerance) {
        reason = StopReason::Converged;
        break;
      }
    }
    if (!only_level && reason == StopReason::IterationLimit) reason = StopReason::Converged;
    LevelReport& lr = rep.per_level.front();
    lr.iterations = it;
    lr.residual = n;
    lr.time_ms = std::chrono::duration<double>(Clock::now() - t).count() * 1e3;
    if (only_level) {
      rep.iterations = it;
      rep.residual = n;
    }
    return reason;
  }

  // Algorithm 1, lines 5-13, for solution level `k` (its coarse partner is k + 1).
  // `from_coarse`: start from the prolonged coarse solution (false: from L.u as it is).
  StopReason fmgLevel(int k, SolveReport& rep, Clock::time_point t0, bool from_coarse) {
    const auto t = Clock::now();
    QLevel& L = levels_[k];
    const PaperMultigridOptions& mg = mg_;
    const bool finest = k == 0;
    if (from_coarse) {
      prolongSolution(levels_[k + 1], L);  // line 5
      relaxNearGoal(L);
    }
    const int eta = finest ? std::min(mg.max_cycles, opt_.max_iterations) : mg.max_cycles;
    StopReason reason = StopReason::IterationLimit;
    double first = 0.0, n = 0.0;
    int j = 0;
    // Attempt mode: the finest level gives up where q underflows for good; the intermediate
    // levels only prepare the finest one's start and get a few cycles.
    AttemptMonitor monitor;
    const int cycles = attempt_ && !finest ? std::min(eta, kAttemptCoarseCycles) : eta;
    L.prev = L.u;  // same size: copies, never allocates
    RowBand band = RowBand::all(L.h);
    while (j < cycles) {  // line 6
      ++j;
      last_norm_.reset();              // u changes
      preSmoothThenResidual(k, band);  // line 7, and r for line 8
      coarseCorrection(k, band);       // lines 8-11
      const double before = n;
      const double update = postSmoothThenNorms(k, band, n);  // line 12
      if (j == 1) first = update;
      if (finest) relaxLeftovers(n, update, rep);
      // A band cycle that did not lower the norm: the rows outside the band were not settled
      // after all (see kBandMargin).
      if (!band.covers(L.h) && !(n < before)) bands_off_ = true;
      band = nextBand(k);
      if (finest) rep.history.push_back(n);
      // A norm of +inf is not divergence: solved for u = q e^600 (rangeShift), a cell just
      // above underflow beside neighbours e^700 larger has a relative residual past double's
      // range, which later cycles settle. NaN is a breakdown; an infinite update is caught by
      // isDiverging.
      if (isDiverging(update, first) || std::isnan(n)) {
        reason = StopReason::Diverging;
        break;
      }
      if (met(n)) {
        reason = StopReason::Converged;
        break;
      }
      if (attempt_ && finest && monitor.record(j, underflowed_)) {
        gave_up_ = true;
        break;
      }
      if (finest && fitNow(n)) {
        fit_done_ = true;
        galerkin_->fitTo(L);
      }
      if (opt_.stopRequested(std::chrono::duration<double>(Clock::now() - t0).count())) {
        reason = StopReason::TimeLimit;
        break;
      }
    }
    LevelReport& lr = rep.per_level[rep.per_level.size() - 1 - static_cast<std::size_t>(k)];
    lr.iterations = j;
    lr.residual = n;
    lr.time_ms = std::chrono::duration<double>(Clock::now() - t).count() * 1e3;
    if (finest) {
      rep.iterations = j;
      rep.residual = n;
      out_of_cycles_ = attempt_ && !gave_up_ && reason == StopReason::IterationLimit;
    }
    if (gave_up_) {
      rep.residual = n;
      rep.note = "q-space FMG gave up on the " + std::to_string(L.w) + "x" + std::to_string(L.h) +
                 " level after " + std::to_string(j) + " cycles (" + monitor.why() + ")";
      return reason;
    }
    if (!finest && reason != StopReason::Converged && reason != StopReason::IterationLimit) {
      // The solve ends here, before the finest level: say where, and keep the failing norm.
      rep.residual = n;
      rep.note = std::string(toString(reason)) + " on the " + std::to_string(L.w) + "x" +
                 std::to_string(L.h) + " level of the FMG, before the finest level was reached";
    }
    // An intermediate level that ran out of cycles still hands its best guess on (line 14).
    if (!finest && reason == StopReason::IterationLimit) reason = StopReason::Converged;
    return reason;
  }

  // Algorithm 1, line 7 on solution level k and the local relaxation at the goal, then the
  // residual that line 8 restricts. With red-black smoothing the residual is taken in the
  // smoothing's pass over memory (the same values: redBlackSweepThenResidual), and only the
  // rows around the goal are taken again after the local relaxation changed them.
  void preSmoothThenResidual(int k, RowBand band) {
    QLevel& L = levels_[k];
    const double drop = k == 0 && dropsConverged() ? kDropBelow * opt_.tolerance : 0.0;
    if (order_ != Order::RedBlack) {
      relaxTimes<false>(L, order_, mg_.pre_smooth);
      relaxNearGoal(L);
      residualOfRows(L, 1, L.h, drop);
      return;
    }
    redBlackSweepThenResidual(L, false, mg_.pre_smooth, drop, band);
    if (local_sweeps_ > 0 && !L.near_goal.empty()) {
      relaxNearGoal(L);
      const auto row = [&L](std::size_t i) { return static_cast<int>(i / L.stride); };
      residualOfRows(L, row(L.near_goal.front()) - 1, row(L.near_goal.back()) + 1, drop);
    }
  }

  // Algorithm 1, lines 8-11, on solution level k, whose residual is in L.r: restrict it,
  // V-cycle on the coarse levels (Algorithm 2), correct.
  void coarseCorrection(int k, RowBand band) {
    QLevel& L = levels_[k];
    if (galerkin_) {
      galerkin_->correct(L, band);
      return;
    }
    QLevel& C = levels_[k + 1];
    restrictResidual(L, C);                  // line 8
    std::fill(C.u.begin(), C.u.end(), 0.0);  // line 9
    vcycle(k + 1);                           // line 10
    prolongAdd(C, L);                        // line 11
  }

  // Local relaxation at the goal (goal_relaxation.hpp); none with the paper's injection.
  void relaxNearGoal(QLevel& L) {
    if (local_sweeps_ > 0) relaxGoalNeighbourhood(L, L.near_goal, local_sweeps_);
  }

  int levelCount() const {
    return static_cast<int>(levels_.size() + (galerkin_ ? galerkin_->size() : 0));
  }

  // Algorithm 2 on level k: u = e^k (zero on entry), f = the restricted residual.
  void vcycle(int k) {
    QLevel& L = levels_[k];
    const PaperMultigridOptions& mg = mg_;
    if (k + 1 < static_cast<int>(levels_.size())) {  // lines 2-4
      QLevel& C = levels_[k + 1];
      if (order_ == Order::RedBlack) {  // line 1, and line 5 in the same pass over memory
        redBlackSweepThenResidual(L, true, mg.pre_smooth, 0.0);
      } else {
        relaxTimes<true>(L, order_, mg.pre_smooth);  // line 1
        residual(L);                                 // line 5
      }
      restrictResidual(L, C);                  // line 6
      std::fill(C.u.begin(), C.u.end(), 0.0);  // line 7
      vcycle(k + 1);                           // line 8
      prolongAdd(C, L);                        // line 10
    } else {
      relaxTimes<true>(L, order_, mg.pre_smooth);  // line 1
    }
    relaxTimes<true>(L, order_, mg.post_smooth);  // line 11
  }

  // relaxLeftovers: at most kLeftoverUpdatesPerSeed updates per node above the tolerance, and
  // one per kLeftoverCellsPerUpdate cells of the map (at least kLeftoverMinBudget); no attempt
  // with more nodes above the tolerance than 1 / kLeftoverSeedsAtMost of that cap. Measured on
  // 13 shared maps (eps = 0, tolerances 1e-6 and 1e-3), the attempts that drained took 3 to 58
  // updates per node above; an update costs about 30 ns, a willow_garage cycle about 25 ms.
  static constexpr long long kLeftoverUpdatesPerSeed = 64;
  static constexpr long long kLeftoverSeedsAtMost = 32;
  static constexpr long long kLeftoverCellsPerUpdate = 16;
  static constexpr long long kLeftoverMinBudget = 4096;
  static constexpr int kCoarsestSweeps = 100000;
  static constexpr int kGalerkinFmgCycles = 1;
  // W-cycles on the Galerkin levels in the default solver's attempts (paper mode keeps the
  // V-cycle). Where the coarse levels represent rooms and doors poorly, the second visit of
  // each level pays for itself: measured against V-cycles (fresh solves, alternating, two
  // rounds), willow_garage 21 -> 16 cycles, nav2_warehouse 21 -> 16, large_mine 27 -> 22,
  // small_mine 12 -> 9, and the 15 maps other than large_maze 18-21% less time in all; no map
  // needs more cycles, those whose counts barely change take up to 11% longer (numerics.md).
  static constexpr int kAttemptCoarseVisits = 2;
  // Converged nodes leave the coarse correction. Under the relative criterion a finest-level
  // node whose relative residual is below kDropBelow x tolerance passes r = 0 to the coarse
  // levels (the smoother still sees its true residual). Such a node's absolute residual can
  // still exceed every q in the tail of the field, and the coarse levels, which resolve narrow
  // passages only roughly, spread its correction into the tail with large relative errors:
  // measured on Milan_1_1024 (cycle by cycle, binned by ln q), each band of ln q converged only
  // once the band above it had reached a 1e5-1e8 times smaller relative residual. Dropping
  // those residuals changes what the correction chases, not the fixed point (the stopping rule
  // is evaluated on the true residual). Cycles to 1e-6 on the shared maps: Milan_1_1024 23 ->
  // 20, large_mine 34 -> 27, 8room_000 52 -> 44, nav2_warehouse stalled at 3e-4 (a noise floor
  // of exactly such residuals) -> converged in 21. 0.06 and 0.6 measured within one cycle.
  // (The attempt's tolerance is 0.99 of the requested one: attemptOptions.)
  static constexpr double kDropBelow = 0.1;
  bool dropsConverged() const {
    return attempt_ && opt_.criterion == StopCriterion::RelativeResidual;
  }
  // Cycles on the rows still moving. Under the relative criterion a solve settles band by band
  // of ln q, about 10 units of ln q a cycle (docs/numerics.md), and its last cycles have a few
  // deep rooms left: on willow_garage from cycle 11 of 16 the nodes still above kDropBelow x
  // tolerance lie in at most half of the rows, from cycle 13 in 14%; on Milan_1_1024 from
  // cycle 14 of 19 in 10%. Those cycles relax, restrict and correct only the rows between the
  // first and the last such node, with a margin (GalerkinHierarchy::correct(fine, band)). The
  // other rows keep their values, and the stopping rule still reads every node.
  // That takes a row of small relative residual for settled, which holds late in a cold FMG
  // but need not after an edit: a warm start's error is smooth and spread over much of the
  // map (bench_replan's `moved`), small in residual where the field still has to move. On
  // willow_garage one warm start stalled in band cycles at 7e-6 for ten cycles (the band's
  // edge moving out 17 rows a cycle) and gave up after 25; with every row it converged in
  // 16. So a band cycle that does not lower the norm ends the bands for the rest of the solve
  // (test Replan.StalledRowBandsGiveWayToWholeCycles). Warm starts keep the bands otherwise:
  // without them, replans on Milan_1_1024 took 20% longer in the same cycles.
  // The coarse levels are rebuilt once with P fitted to the field (GalerkinHierarchy::fitTo,
  // galerkin_fit.cpp) after the first fine cycle whose relative residual is below kFitBelow:
  // a field of that accuracy has the shape of q's fall into the deep rooms, which the fitted
  // coarse levels then see. Measured on 13 shared maps (fresh solves, eps = 0): 220 -> 186
  // cycles, none more (willow_garage 16 -> 6, large_mine 22 -> 16, random512-10-0 33 -> 26);
  // fitted after the first cycle below 1 instead, AR0500SR took 39 cycles instead of 22
  // (numerics.md). Not at eps > 0: large_mine's gauged attempt at eps = 1 then gave up (log
  // space, 5.2 -> 7.2 s). Warm starts fit too: a fitted hierarchy is rebuilt in full by the
  // next solve (buildGalerkinLevels), not updated around the edit, and fitting again paid for
  // that (ReplanScattered: willow_garage 283 -> 201 ms a step, 10.9 -> 6.4 cycles; Milan_1_1024
  // 131 -> 123 ms).
  static constexpr double kFitBelow = 0.1;
  // Only fields with deep rooms: the rebuild costs about a setup, which shallow maps do not win
  // back (turtlebot3_world, min q 1.7e-6: the same 6 cycles, 8.2 -> 11.8 ms; umass, 2.8e-13:
  // 6 -> 5 cycles, 14.1 -> 15.7 ms; willow_garage's field reaches 4e-63 by its first cycle).
  static constexpr double kFitDeeperThan = 1e-20;
  static constexpr int kBandMargin = 16;       // fine rows
  static constexpr double kBandAtMost = 0.75;  // of the rows; wider bands take every row
  static constexpr double kCoarsestTolerance = 1e-14;

  const SolverOptions& opt_;
  const PaperMultigridOptions mg_;  // the cycles: the paper's options, or the attempt's
  FmgScratch* ws_ = nullptr;        // holds the levels between solves (may be null)
  std::vector<QLevel> levels_;      // only the finest with Galerkin coarse levels
  std::optional<GalerkinHierarchy> galerkin_;
  std::vector<double> coarse_ms_;
  Order order_ = Order::RedBlack;
  int local_sweeps_ = 0;  // PaperMultigridOptions::goal_sweeps, 0 with CoarseMask::Injection
  long long underflowed_ = 0;
  long long negative_ = 0;
  long long above_ = 0;                        // norm(): the nodes at or above the tolerance
  std::vector<int> rows_above_;                // norm(): their rows
  std::optional<RelativeResidual> last_norm_;  // norm()'s pass of the finest level's u as it is
  WorklistScratch worklist_;                   // relaxLeftovers' scratch without a workspace
  double min_q_ = 0.0;
  RowBand active_;  // norm(): the rows of the nodes still moving
  bool attempt_ = false;
  bool gave_up_ = false;
  bool bands_off_ = false;  // a band cycle did not lower the norm: every row from then on
  bool fit_done_ = false;   // the coarse levels were fitted to the field (kFitBelow)
  bool out_of_cycles_ = false;
  Clock::time_point start_;
  double setup_ms_ = 0.0;
};

// True when a time limit leaves room after `spent_ms`.
bool withinTime(const SolverOptions& o, double spent_ms) {
  return o.time_limit_s <= 0.0 || 1e-3 * spent_ms < o.time_limit_s;
}

}  // namespace

Solution solveMultigridLinear(const Problem& problem, const SolverOptions& options,
                              FmgScratch* ws) {
  // every level and scratch array (in ws's)
  LinearFmg fmg(problem, options, options.paper, false, ws);
  Solution s = fmg.run();
  s.report.path = SolvePath::PaperFmg;
  return s;
}

namespace {

// The default's q-space attempt: its own cycles on the paper's machinery.
PaperMultigridOptions attemptCycles(const DefaultSolverOptions& hbvp,
                                    PaperMultigridOptions::CoarseMask mask) {
  PaperMultigridOptions mg;
  mg.pre_smooth = hbvp.pre_smooth;
  mg.post_smooth = hbvp.post_smooth;
  mg.coarse_mask = mask;
  mg.smoother = PaperMultigridOptions::Smoother::RedBlack;
  mg.coarsest_cells = kAttemptCoarsestCells;
  mg.max_cycles = kAttemptCycles;
  // The relative residual is settled in the far tail of q, not at the goal: measured on the
  // 16 shared maps, local relaxation at the goal saved no cycle (and its changed rounding
  // cost Milan_1_1024 7 of its chaotic early cycles).
  mg.goal_sweeps = 0;
  // Coarse levels relax alpha_1 and alpha_2 times: with 2 and 2 (coarse_sweeps), 6 of 7 shared
  // maps took more cycles, none was more than 10% faster, and Milan_1_1024 took 1.9x as long.
  mg.coarse_sweeps = 0;
  return mg;
}

SolverOptions attemptOptions(const SolverOptions& options) {
  SolverOptions o = options;
  o.criterion = StopCriterion::RelativeResidual;
  // A 1% margin: the field is kept on the residual of q itself (SolveReport::
  // max_relative_residual), and the same residual evaluated from the exported ln q
  // (hbvp::maxRelativeResidual) differed from it by at most 1.6e-7 of its value on the 16
  // shared maps (eps 0 and 1, tolerances 1e-6 and 1e-3). Half the tolerance, as before, cost
  // willow_garage and turtlebot3_world a sixth cycle.
  o.tolerance = 0.99 * options.tolerance;
  return o;
}

}  // namespace

Solution solveLinearAttempt(const Problem& problem, const SolverOptions& options,
                            const Field* initial, FmgScratch* ws, const Gauge* gauge) {
  // Galerkin levels first: 2-5x fewer cycles than dilated masks on the shared maps.
  using Mask = PaperMultigridOptions::CoarseMask;
  const SolverOptions attempt = attemptOptions(options);
  const Gauge shifted = rangeShift();
  LinearFmg fmg(problem, attempt, attemptCycles(options.hbvp, Mask::Galerkin), true, ws,
                gauge != nullptr ? gauge : &shifted);
  Solution s = fmg.run(initial);
  s.report.method = Method::Hbvp;
  s.report.path = gauge != nullptr ? SolvePath::GaugedQSpaceFmg : SolvePath::QSpaceFmg;
  // Their corrections can stall in the tail of q, where dilated-mask V-cycles, whose coarse
  // levels see no tail at all, still converge. Where the attempt spent its cycles near the
  // tolerance they continue from the field reached so far. Far from it nothing is tried: a
  // dilated FMG from the start did not converge on the shared maps where this attempt fails
  // (docs/numerics.md, "Two paths"). The dilated levels solve for q itself, unshifted: only
  // where q is representable.
  constexpr double kContinueBelow = 1e-2;
  if (!fmg.ranOutOfCycles() || !withinTime(options, s.report.time_ms) ||
      !(s.report.residual <= kContinueBelow) || !logQAtLeast(s.field, kRepresentableLogQ)) {
    return s;
  }
  SolverOptions dilated = attempt;
  if (options.time_limit_s > 0.0) {
    dilated.time_limit_s = options.time_limit_s - 1e-3 * s.report.time_ms;
  }
  LinearFmg dil(problem, dilated, attemptCycles(options.hbvp, Mask::Dilated), true, ws);
  Solution t = dil.run(&s.field);
  t.report.method = Method::Hbvp;
  t.report.path = SolvePath::QSpaceFmg;
  t.report.time_ms += s.report.time_ms;
  t.report.note = s.report.note + "; dilated-mask V-cycles from its field" +
                  (t.report.note.empty() ? "" : ": " + t.report.note);
  return t;
}

}  // namespace hbvp::detail
