// The default solver's strategy (Method::Hbvp), and the dispatch of every
// method: the free cells' box first, then an exact elimination where free space is a tree
// (of cells or of corridors), else the q-space FMG (for eps > 0 first for u = q / g, then for
// q), and the log-space multigrid where q leaves double's range (docs/numerics.md).
#include "solver/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "exact/log_layers.hpp"
#include "exact/log_tree.hpp"
#include "hbvp/error.hpp"
#include "logspace/logspace.hpp"
#include "multigrid/fmg.hpp"
#include "qspace/stationary.hpp"
#include "solver/free_box.hpp"
#include "solver/workspace.hpp"
#include "util/format.hpp"

namespace hbvp::detail {
namespace {

// True when every finite ln q of `f` is far above the underflow of the q-space attempt's
// unknown u = q e^kRangeShift: a q-space solve can start from it.
bool withinDoubleRange(const Field& f) {
  return logQAtLeast(f, kRepresentableLogQ - kRangeShift);
}

// A q-space attempt's field is kept only when it meets the stopping rule the log-space path
// would have met.
bool meetsTolerance(const Solution& s, const SolverOptions& options) {
  return s.report.converged() && s.report.max_relative_residual <= options.tolerance;
}

// `options` with `spent_ms` taken off a time limit (none stays none); at least 1 ms is left.
SolverOptions withTimeSpent(const SolverOptions& options, double spent_ms) {
  SolverOptions rest = options;
  if (options.time_limit_s > 0.0) {
    rest.time_limit_s = std::max(options.time_limit_s - 1e-3 * spent_ms, 1e-3);
  }
  return rest;
}

// Why a q-space attempt was not kept.
std::string whyNotKept(const SolveReport& r) {
  if (!r.note.empty()) return r.note;
  return "q-space FMG stopped (" + std::string(toString(r.reason)) + ", relative residual " +
         formatNumber(r.max_relative_residual) + ")";
}

// The attempt a sub-solve's report describes; `why`: why it was not kept (its note if kept).
SolveAttempt attemptOf(const SolveReport& r, bool kept, bool warm, std::string why = {}) {
  return {r.path,       warm,
          r.reason,     kept,
          r.iterations, r.max_relative_residual,
          r.time_ms,    kept ? r.note : std::move(why)};
}

// `s` with `before` (the attempts that ran first, in order) ahead of its own.
Solution& after(std::vector<SolveAttempt> before, Solution& s) {
  before.insert(before.end(), s.report.attempts.begin(), s.report.attempts.end());
  s.report.attempts = std::move(before);
  return s;
}

FmgScratch* fmgScratch(SolverWorkspace* ws) {
  return ws != nullptr ? &ws->fmg : nullptr;
}

LogScratch* logScratch(SolverWorkspace* ws) {
  return ws != nullptr ? &ws->log : nullptr;
}

// Free space shaped as a tree of cells (perfect mazes: O(n)) or of corridors (mazes with wide
// corridors: elimination along breadth-first layers): an exact solve. nullopt elsewhere.
std::optional<Solution> solveTree(const Problem& problem, const SolverOptions& options,
                                  SolverWorkspace* ws) {
  if (!options.hbvp.tree_solve) return std::nullopt;
  TreeScratch local_tree;
  std::optional<Solution> s = solveLogTree(problem, options, ws != nullptr ? ws->tree : local_tree);
  if (!s) {
    LayerScratch local_layers;
    s = solveLogLayers(problem, options, ws != nullptr ? ws->layers : local_layers);
  }
  if (s) s->report.attempts = {attemptOf(s->report, true, false)};
  return s;
}

// The default Method::Hbvp: the exact tree solve where free space is a tree; else the q-space
// FMG where it reaches the tolerance (open maps, where q stays far above underflow: measured
// 3-6x faster than log space), else the log-space solver. Each field meets the same stopping
// rule; the report says which path made it.
Solution solveDefault(const Problem& problem, const SolverOptions& options, SolverWorkspace* ws) {
  if (std::optional<Solution> tree = solveTree(problem, options, ws)) return std::move(*tree);
  if (!options.hbvp.linear_first || options.criterion != StopCriterion::RelativeResidual) {
    Solution s = solveLogMultigrid(problem, options, logScratch(ws));
    s.report.attempts = {attemptOf(s.report, true, false)};
    return s;
  }
  // With a drift (eps > 0), q falls exponentially against it, which the q-space cycles can
  // neither represent (underflow) nor converge on in relative terms. The same FMG on u = q / g
  // (q_level.hpp, Gauge) solves the same problem with a symmetric operator, an absorption in
  // place of the drift. It goes first where the gauge is offered: it converged wherever the
  // attempt for q did at eps = 0.5 and 1, mostly in fewer cycles, and at eps = 1.9 where that
  // attempt mostly fails (docs/numerics.md, "The drift's exponential"). The attempt for q
  // follows where it was not kept (8room_000 at eps = 1.9: u underflows, q converges).
  const std::optional<Gauge> gauge = symmetricGauge(problem);
  std::vector<const Gauge*> gauges;  // null: the attempt for q itself
  if (gauge) gauges.push_back(&*gauge);
  gauges.push_back(nullptr);
  std::vector<SolveAttempt> tried;
  std::string why;
  double spent_ms = 0.0;
  for (const Gauge* g : gauges) {
    Solution attempt =
        solveLinearAttempt(problem, withTimeSpent(options, spent_ms), nullptr, fmgScratch(ws), g);
    const bool kept = meetsTolerance(attempt, options);
    // Kept, or no time left for another path (its field, not converged, is what there is).
    if (kept || attempt.report.reason == StopReason::TimeLimit) {
      attempt.report.attempts = {attemptOf(attempt.report, true, false)};
      after(std::move(tried), attempt);
      attempt.report.time_ms += spent_ms;
      if (!why.empty()) {
        attempt.report.note = why +
                              (kept ? ": solved for q" : "; the attempt for q hit the time limit") +
                              (attempt.report.note.empty() ? "" : "; " + attempt.report.note);
      }
      return attempt;
    }
    const std::string failed = whyNotKept(attempt.report);
    tried.push_back(attemptOf(attempt.report, false, false, failed));
    why += g != nullptr ? "for u = q / g, " + failed : (why.empty() ? "" : "; ") + failed;
    spent_ms += attempt.report.time_ms;
  }
  Solution slow = solveLogMultigrid(problem, withTimeSpent(options, spent_ms), logScratch(ws));
  slow.report.attempts = {attemptOf(slow.report, true, false)};
  after(std::move(tried), slow);
  slow.report.note =
      why + ": solved in log space" + (slow.report.note.empty() ? "" : "; " + slow.report.note);
  slow.report.time_ms += spent_ms;
  return slow;
}

// The default solver warm-started from `initial` (same size as `problem`).
Solution solveDefaultWarm(const Problem& problem, const SolverOptions& options,
                          const Field& initial, SolverWorkspace* ws) {
  // An exact solve costs less than any warm start.
  if (std::optional<Solution> tree = solveTree(problem, options, ws)) return std::move(*tree);
  WarmAttempt warm;
  std::vector<SolveAttempt> warm_tried;
  if (options.hbvp.linear_first && options.criterion == StopCriterion::RelativeResidual &&
      withinDoubleRange(initial)) {
    // The previous field is representable as q: V-cycles from it, as the cold solve would
    // have taken the q-space path too. (A log-space warm start costs about as much as a
    // cold log-space solve on open maps, where the q-space path is 5-10x faster.)
    Solution lin = solveLinearAttempt(problem, options, &initial, fmgScratch(ws));
    if (meetsTolerance(lin, options)) {
      lin.report.warm_started = true;
      lin.report.attempts = {attemptOf(lin.report, true, true)};
      return lin;
    }
    warm.why = "warm start: " + whyNotKept(lin.report);
    warm.spent_ms = lin.report.time_ms;
    warm_tried.push_back(attemptOf(lin.report, false, true, warm.why));
  } else {
    warm = solveLogMultigridWarm(problem, options, initial, logScratch(ws));
    if (warm.solution) {
      warm.solution->report.attempts = {attemptOf(warm.solution->report, true, true)};
      return std::move(*warm.solution);
    }
    SolveAttempt failed;
    failed.path = SolvePath::LogSpace;
    failed.warm = true;
    failed.time_ms = warm.spent_ms;
    failed.why = warm.why;
    warm_tried.push_back(std::move(failed));
  }
  // Cold, by the default's own choice of path. After failed warm V-cycles the cold FMG is
  // still worth its few cycles: a far-moved goal or a re-routed corridor leaves the old
  // field a poor start, not the problem out of q-space's reach.
  Solution cold = solveDefault(problem, withTimeSpent(options, warm.spent_ms), ws);
  after(std::move(warm_tried), cold);
  cold.report.note =
      warm.why + ": solved cold" + (cold.report.note.empty() ? "" : "; " + cold.report.note);
  cold.report.time_ms += warm.spent_ms;
  return cold;
}

// The default solver on the free cells' bounding box (free_box.hpp), cold or from `initial`.
Solution solveBoxed(const Problem& problem, const SolverOptions& options, const Field* initial,
                    SolverWorkspace* ws) {
  const std::optional<CellBox> box = freeBox(problem);
  if (!box) {
    return initial != nullptr ? solveDefaultWarm(problem, options, *initial, ws)
                              : solveDefault(problem, options, ws);
  }
  const Problem inner = cropProblem(problem, *box);
  Solution s = initial != nullptr ? solveDefaultWarm(inner, options, cropField(*initial, *box), ws)
                                  : solveDefault(inner, options, ws);
  s.field = embedField(s.field, *box, problem.width(), problem.height());
  s.report.box = *box;
  return s;
}

}  // namespace

Solution solveCold(const Problem& problem, const SolverOptions& options, SolverWorkspace* ws) {
  switch (options.method) {
    case Method::Gs:
    case Method::GsRedBlack:
      return solveGaussSeidel(problem, options);
    case Method::Sor:
      return solveSor(problem, options);
    case Method::LogGs:
      return solveLogGs(problem, options);
    case Method::HbvpPaper:
      return solveMultigridLinear(problem, options, fmgScratch(ws));
    case Method::Hbvp:
      return solveBoxed(problem, options, nullptr, ws);
  }
  throw InputError("solver.method: unknown value");
}

Solution solveWarm(const Problem& problem, const SolverOptions& options, const Field& initial,
                   SolverWorkspace* ws) {
  if (initial.width() != problem.width() || initial.height() != problem.height()) {
    throw InputError("solve: initial field is " + std::to_string(initial.width()) + "x" +
                     std::to_string(initial.height()) + ", the problem " +
                     std::to_string(problem.width()) + "x" + std::to_string(problem.height()));
  }
  if (options.method == Method::Hbvp) {
    return solveBoxed(problem, options, &initial, ws);
  }
  Solution s = solveCold(problem, options, ws);
  s.report.note += std::string(s.report.note.empty() ? "" : "; ") + "method " +
                   std::string(toString(options.method)) + " has no warm start: solved cold";
  return s;
}

}  // namespace hbvp::detail
