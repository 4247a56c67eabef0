#include "hbvp/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "hbvp/error.hpp"
#include "logspace/log_residual.hpp"
#include "solve/free_box.hpp"
#include "solve/methods.hpp"
#include "solve/threads.hpp"
#include "solve/workspace.hpp"
#include "util/format.hpp"

namespace hbvp {
std::string_view toString(Method m) {
  switch (m) {
    case Method::Hbvp:
      return "hbvp";
    case Method::Sor:
      return "sor";
    case Method::Gs:
      return "gs";
    case Method::GsRedBlack:
      return "gs-rb";
    case Method::LogGs:
      return "loggs";
  }
  return "?";
}

Method parseMethod(std::string_view name) {
  for (Method m : {Method::Hbvp, Method::Sor, Method::Gs, Method::GsRedBlack, Method::LogGs}) {
    if (toString(m) == name) return m;
  }
  throw InputError("solver.method = '" + std::string(name) +
                   "': must be one of hbvp, sor, gs, gs-rb, loggs");
}

std::string_view toString(StopCriterion c) {
  return c == StopCriterion::UpdateMaxNorm ? "update-max-norm" : "relative-residual";
}

std::string_view toString(StopReason r) {
  switch (r) {
    case StopReason::Converged:
      return "converged";
    case StopReason::IterationLimit:
      return "iteration-limit";
    case StopReason::TimeLimit:
      return "time-limit";
    case StopReason::Diverging:
      return "diverging";
  }
  return "?";
}

namespace {

// Throws "multigrid.NAME = V: must lie in [LO, HI]" (plus `unit`) unless LO <= V <= HI.
void requireRange(const char* name, int value, int lo, int hi, const char* unit = "") {
  if (value < lo || value > hi) {
    throw InputError(std::string("multigrid.") + name + " = " + std::to_string(value) +
                     ": must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" +
                     unit);
  }
}

}  // namespace

void MultigridOptions::validate() const {
  requireRange("pre_smooth", pre_smooth, 0, 100);
  requireRange("post_smooth", post_smooth, 0, 100);
  if (pre_smooth + post_smooth == 0) {
    throw InputError("multigrid: pre_smooth + post_smooth must be at least 1");
  }
  if (max_cycles < 1) {
    throw InputError("multigrid.max_cycles = " + std::to_string(max_cycles) + ": must be >= 1");
  }
  requireRange("goal_sweeps", goal_sweeps, 0, 100);
  requireRange("goal_radius", goal_radius, 1, 64, " cells");
  requireRange("coarse_sweeps", coarse_sweeps, 0, 100);
  if (coarsest_cells < 2) {
    throw InputError("multigrid.coarsest_cells = " + std::to_string(coarsest_cells) +
                     ": must be >= 2");
  }
}

std::string SolveReport::brief() const {
  const char* path = method != Method::Hbvp ? nullptr
                     : tree_path            ? "exact elimination"
                     : linear_path          ? "q-space FMG"
                                            : "log-space multigrid";
  const bool cycles = method == Method::Hbvp;
  char line[256];
  std::snprintf(
      line, sizeof line, "%s: %s%s%s%s, %d %s, max relative residual %.2g, %.1f ms on %d %s",
      std::string(toString(method)).c_str(), std::string(toString(reason)).c_str(),
      path != nullptr ? ", " : "", path != nullptr ? path : "", warm_started ? " (warm start)" : "",
      iterations,
      cycles ? (iterations == 1 ? "cycle" : "cycles") : (iterations == 1 ? "sweep" : "sweeps"),
      max_relative_residual, time_ms, threads, threads == 1 ? "thread" : "threads");
  return line;
}

void SolverOptions::validate() const {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    throw InputError("solver.tolerance = " + detail::formatNumber(tolerance) +
                     ": must be a finite number > 0");
  }
  if (max_iterations < 1) {
    throw InputError("solver.max_iterations = " + std::to_string(max_iterations) +
                     ": must be >= 1");
  }
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) {
    throw InputError("solver.time_limit_s = " + detail::formatNumber(time_limit_s) +
                     ": must be a finite number >= 0 (0 = no limit)");
  }
  if (!(sor_omega >= 0.0 && sor_omega < 2.0)) {
    throw InputError("solver.sor_omega = " + detail::formatNumber(sor_omega) +
                     ": must lie in (0, 2), or be 0 for the paper's omega");
  }
  if (threads < 0 || threads > detail::kMaxThreads) {
    throw InputError("solver.threads = " + std::to_string(threads) + ": must lie in [0, " +
                     std::to_string(detail::kMaxThreads) + "] (0 = all hardware threads)");
  }
  multigrid.validate();
}

namespace {

// True when every finite ln q of `f` is far above double's underflow (ln 1e-300 = -690.8):
// then q itself is representable and a q-space solve can start from it.
bool withinDoubleRange(const Field& f) {
  for (const double l : f.log_q.values()) {
    if (std::isfinite(l) && l < -690.0) return false;
  }
  return true;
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
         detail::formatNumber(r.max_relative_residual) + ")";
}

detail::LogScratch* logScratch(detail::SolverWorkspace* ws) {
  return ws != nullptr ? &ws->log : nullptr;
}

// Free space shaped as a tree of cells (perfect mazes: O(n)) or of corridors (mazes with wide
// corridors: elimination along breadth-first layers): an exact solve. nullopt elsewhere.
std::optional<Solution> solveTree(const Problem& problem, const SolverOptions& options,
                                  detail::SolverWorkspace* ws) {
  if (!options.multigrid.tree_solve) return std::nullopt;
  detail::TreeScratch local_tree;
  std::optional<Solution> s =
      detail::solveLogTree(problem, options, ws != nullptr ? ws->tree : local_tree);
  if (s) return s;
  detail::LayerScratch local_layers;
  return detail::solveLogLayers(problem, options, ws != nullptr ? ws->layers : local_layers);
}

// The default Method::Hbvp: the exact tree solve where free space is a tree; else the q-space
// FMG where it reaches the tolerance (open maps, where q stays far above underflow: measured
// 3-6x faster than log space), else the log-space solver. Each field meets the same stopping
// rule; the report says which path made it.
Solution solveDefault(const Problem& problem, const SolverOptions& options,
                      detail::SolverWorkspace* ws) {
  if (std::optional<Solution> tree = solveTree(problem, options, ws)) return std::move(*tree);
  if (!options.multigrid.linear_first || options.criterion != StopCriterion::RelativeResidual) {
    return detail::solveLogMultigrid(problem, options, logScratch(ws));
  }
  Solution fast = detail::solveLinearAttempt(problem, options, nullptr, ws);
  if (meetsTolerance(fast, options)) {
    fast.report.linear_path = true;
    return fast;
  }
  if (fast.report.reason == StopReason::TimeLimit) return fast;  // no time left for log space
  std::string why = whyNotKept(fast.report);
  double spent_ms = fast.report.time_ms;
  // With a drift (eps > 0), q falls exponentially against it, which the q-space cycles can
  // neither represent (underflow) nor converge on in relative terms. The same FMG on u = q / g
  // (q_level.hpp, Gauge) solves the same problem with a symmetric operator, an absorption in
  // place of the drift. It is the second try, so every map that converged in q keeps that
  // field (8room_000 at eps = 1 underflows in u instead).
  if (const std::optional<detail::Gauge> gauge = detail::symmetricGauge(problem)) {
    Solution gauged =
        detail::solveLinearAttempt(problem, withTimeSpent(options, spent_ms), nullptr, ws, &*gauge);
    gauged.report.time_ms += spent_ms;
    const bool kept = meetsTolerance(gauged, options);
    if (kept || gauged.report.reason == StopReason::TimeLimit) {
      gauged.report.linear_path = kept;
      gauged.report.note = why +
                           (kept ? ": solved for u = q / g, the drift's exponential g factored out"
                                 : "; the attempt for u = q / g hit the time limit") +
                           (gauged.report.note.empty() ? "" : "; " + gauged.report.note);
      return gauged;
    }
    why += "; for u = q / g, " + whyNotKept(gauged.report);
    spent_ms = gauged.report.time_ms;
  }
  Solution slow =
      detail::solveLogMultigrid(problem, withTimeSpent(options, spent_ms), logScratch(ws));
  slow.report.note =
      why + ": solved in log space" + (slow.report.note.empty() ? "" : "; " + slow.report.note);
  slow.report.time_ms += spent_ms;
  return slow;
}

// The default solver warm-started from `initial` (same size as `problem`).
Solution solveDefaultWarm(const Problem& problem, const SolverOptions& options,
                          const Field& initial, detail::SolverWorkspace* ws) {
  // An exact solve costs less than any warm start.
  if (std::optional<Solution> tree = solveTree(problem, options, ws)) return std::move(*tree);
  detail::WarmAttempt warm;
  if (options.multigrid.linear_first && options.criterion == StopCriterion::RelativeResidual &&
      withinDoubleRange(initial)) {
    // The previous field is representable as q: V-cycles from it, as the cold solve would
    // have taken the q-space path too. (A log-space warm start costs about as much as a
    // cold log-space solve on open maps, where the q-space path is 5-10x faster.)
    Solution lin = detail::solveLinearAttempt(problem, options, &initial, ws);
    if (meetsTolerance(lin, options)) {
      lin.report.linear_path = true;
      lin.report.warm_started = true;
      return lin;
    }
    warm.why = "warm start: " + whyNotKept(lin.report);
    warm.spent_ms = lin.report.time_ms;
  } else {
    warm = detail::solveLogMultigridWarm(problem, options, initial, logScratch(ws));
    if (warm.solution) return std::move(*warm.solution);
  }
  // Cold, by the default's own choice of path. After failed warm V-cycles the cold FMG is
  // still worth its few cycles: a far-moved goal or a re-routed corridor leaves the old
  // field a poor start, not the problem out of q-space's reach.
  Solution cold = solveDefault(problem, withTimeSpent(options, warm.spent_ms), ws);
  cold.report.note =
      warm.why + ": solved cold" + (cold.report.note.empty() ? "" : "; " + cold.report.note);
  cold.report.time_ms += warm.spent_ms;
  return cold;
}

// The default solver on the free cells' bounding box (free_box.hpp), cold or from `initial`.
Solution solveBoxed(const Problem& problem, const SolverOptions& options, const Field* initial,
                    detail::SolverWorkspace* ws) {
  const std::optional<CellBox> box = detail::freeBox(problem);
  if (!box) {
    return initial != nullptr ? solveDefaultWarm(problem, options, *initial, ws)
                              : solveDefault(problem, options, ws);
  }
  const Problem inner = detail::cropProblem(problem, *box);
  Solution s = initial != nullptr
                   ? solveDefaultWarm(inner, options, detail::cropField(*initial, *box), ws)
                   : solveDefault(inner, options, ws);
  s.field = detail::embedField(s.field, *box, problem.width(), problem.height());
  s.report.box = *box;
  return s;
}

Solution solveCold(const Problem& problem, const SolverOptions& options,
                   detail::SolverWorkspace* ws) {
  switch (options.method) {
    case Method::Gs:
    case Method::GsRedBlack:
      return detail::solveGaussSeidel(problem, options);
    case Method::Sor:
      return detail::solveSor(problem, options);
    case Method::LogGs:
      return detail::solveLogGs(problem, options);
    case Method::Hbvp:
      return options.multigrid.paper_mode ? detail::solveMultigridLinear(problem, options, ws)
                                          : solveBoxed(problem, options, nullptr, ws);
  }
  throw InputError("solver.method: unknown value");
}

Solution solveWarm(const Problem& problem, const SolverOptions& options, const Field& initial,
                   detail::SolverWorkspace* ws) {
  if (initial.width() != problem.width() || initial.height() != problem.height()) {
    throw InputError("solve: initial field is " + std::to_string(initial.width()) + "x" +
                     std::to_string(initial.height()) + ", the problem " +
                     std::to_string(problem.width()) + "x" + std::to_string(problem.height()));
  }
  if (options.method == Method::Hbvp && !options.multigrid.paper_mode) {
    return solveBoxed(problem, options, &initial, ws);
  }
  Solution s = solveCold(problem, options, ws);
  s.report.note += std::string(s.report.note.empty() ? "" : "; ") + "method " +
                   std::string(toString(options.method)) + " has no warm start: solved cold";
  return s;
}

using Clock = std::chrono::steady_clock;

// time_ms: the whole call, whatever the solver family counted inside.
template <class F>
Solution timed(const Problem& problem, const SolverOptions& options, F&& run) {
  const auto t0 = Clock::now();
  const detail::ThreadScope threads(options.threads);
  Solution s = run();
  s.report.threads = threads.threads();
  if (s.report.box.width == 0) s.report.box = {{0, 0}, problem.width(), problem.height()};
  s.report.time_ms = std::chrono::duration<double>(Clock::now() - t0).count() * 1e3;
  return s;
}

}  // namespace

Solution solve(const Problem& problem, const SolverOptions& options) {
  return timed(problem, options, [&] {
    options.validate();
    problem.validate();
    detail::SolverWorkspace ws;
    return solveCold(problem, options, &ws);
  });
}

Solution solve(const Problem& problem, const SolverOptions& options, const Field& initial) {
  return timed(problem, options, [&] {
    options.validate();
    problem.validate();
    detail::SolverWorkspace ws;
    return solveWarm(problem, options, initial, &ws);
  });
}

Solver::Solver(SolverOptions options)
    : options_(std::move(options)), workspace_(std::make_unique<detail::SolverWorkspace>()) {
  options_.validate();
}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

Solution Solver::solve(const Problem& problem) {
  return timed(problem, options_, [&] {
    problem.validate();
    return solveCold(problem, options_, workspace_.get());
  });
}

Solution Solver::solve(const Problem& problem, const Field& initial) {
  return timed(problem, options_, [&] {
    problem.validate();
    return solveWarm(problem, options_, initial, workspace_.get());
  });
}

double maxRelativeResidual(const Problem& problem, const Field& field) {
  return detail::logRelativeResidual(problem, field.log_q);
}

}  // namespace hbvp
