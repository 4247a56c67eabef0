#include "hbvp/solver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "hbvp/error.hpp"
#include "kernels/threads.hpp"
#include "logspace/log_residual.hpp"
#include "solver/strategy.hpp"
#include "solver/workspace.hpp"
#include "util/format.hpp"

namespace hbvp {
std::string_view toString(Method m) {
  switch (m) {
    case Method::Hbvp:
      return "hbvp";
    case Method::HbvpPaper:
      return "hbvp-paper";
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
  for (Method m : {Method::Hbvp, Method::HbvpPaper, Method::Sor, Method::Gs, Method::GsRedBlack,
                   Method::LogGs}) {
    if (toString(m) == name) return m;
  }
  throw InputError("solver.method = '" + std::string(name) +
                   "': must be one of hbvp, hbvp-paper, sor, gs, gs-rb, loggs");
}

std::string_view toString(StopCriterion c) {
  return c == StopCriterion::UpdateMaxNorm ? "update-max-norm" : "relative-residual";
}

std::string_view toString(SolvePath p) {
  switch (p) {
    case SolvePath::Stationary:
      return "stationary";
    case SolvePath::LogGs:
      return "loggs";
    case SolvePath::PaperFmg:
      return "paper-fmg";
    case SolvePath::ExactTree:
      return "exact-tree";
    case SolvePath::ExactLayers:
      return "exact-layers";
    case SolvePath::QSpaceFmg:
      return "q-space";
    case SolvePath::GaugedQSpaceFmg:
      return "q-space-gauged";
    case SolvePath::LogSpace:
      return "log-space";
  }
  return "?";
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
    case StopReason::Interrupted:
      return "interrupted";
  }
  return "?";
}

namespace {

// Throws "STRUCT.NAME = V: must lie in [LO, HI]" (plus `unit`) unless LO <= V <= HI.
void requireRange(const char* where, const char* name, int value, int lo, int hi,
                  const char* unit = "") {
  if (value < lo || value > hi) {
    throw InputError(std::string(where) + "." + name + " = " + std::to_string(value) +
                     ": must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" +
                     unit);
  }
}

// The relaxations and cycles both multigrid methods have.
void validateCycles(const char* where, int pre_smooth, int post_smooth, int max_cycles) {
  requireRange(where, "pre_smooth", pre_smooth, 0, 100);
  requireRange(where, "post_smooth", post_smooth, 0, 100);
  if (pre_smooth + post_smooth == 0) {
    throw InputError(std::string(where) + ": pre_smooth + post_smooth must be at least 1");
  }
  if (max_cycles < 1) {
    throw InputError(std::string(where) + ".max_cycles = " + std::to_string(max_cycles) +
                     ": must be >= 1");
  }
}

}  // namespace

void PaperMultigridOptions::validate() const {
  validateCycles("paper", pre_smooth, post_smooth, max_cycles);
  requireRange("paper", "goal_sweeps", goal_sweeps, 0, 100);
  requireRange("paper", "goal_radius", goal_radius, 1, 64, " cells");
  requireRange("paper", "coarse_sweeps", coarse_sweeps, 0, 100);
  if (coarsest_cells < 2) {
    throw InputError("paper.coarsest_cells = " + std::to_string(coarsest_cells) + ": must be >= 2");
  }
}

void DefaultSolverOptions::validate() const {
  validateCycles("hbvp", pre_smooth, post_smooth, max_cycles);
}

std::string SolveReport::brief() const {
  const bool cycles = method == Method::Hbvp || method == Method::HbvpPaper;
  char line[256];
  std::snprintf(
      line, sizeof line, "%s: %s, %s%s, %d %s, max relative residual %.2g, %.1f ms on %d %s",
      std::string(toString(method)).c_str(), std::string(toString(reason)).c_str(),
      std::string(toString(path)).c_str(), warm_started ? " (warm start)" : "", iterations,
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
  hbvp.validate();
  paper.validate();
}

namespace {

using Clock = std::chrono::steady_clock;

// time_ms: the whole call, whatever the solver family counted inside. `run` gets the options
// with a latched interrupt: once it has said stop, every later poll says so, so that each
// path and attempt stops at its next check and the report can say why.
template <class F>
Solution timed(const Problem& problem, const SolverOptions& options, F&& run) {
  const auto t0 = Clock::now();
  const detail::ThreadScope threads(options.threads);
  SolverOptions latched = options;
  const auto interrupted = std::make_shared<bool>(false);
  if (options.interrupt) {
    latched.interrupt = [poll = options.interrupt, interrupted] {
      if (!*interrupted) *interrupted = poll();
      return *interrupted;
    };
  }
  Solution s = run(static_cast<const SolverOptions&>(latched));
  if (*interrupted) {
    s.report.reason = StopReason::Interrupted;
    s.report.note += std::string(s.report.note.empty() ? "" : "; ") + "interrupted";
  }
  s.report.threads = threads.threads();
  if (s.report.attempts.empty()) {  // a method with one path: it is the only attempt
    const SolveReport& r = s.report;
    s.report.attempts.push_back({r.path, r.warm_started, r.reason, true, r.iterations,
                                 r.max_relative_residual, r.time_ms, r.note});
  }
  if (s.report.box.width == 0) s.report.box = {{0, 0}, problem.width(), problem.height()};
  s.report.time_ms = std::chrono::duration<double>(Clock::now() - t0).count() * 1e3;
  return s;
}

}  // namespace

namespace {

// The free solve()'s memory: one workspace per thread, kept between calls, so that a solve of
// a map of a size solved before on this thread runs in memory it has already touched, as a
// kept Solver's does (the results are the same bits either way). A solve entered again on
// the same thread while one runs (from a callback) gets a workspace of its own.
template <class F>
Solution inThreadWorkspace(F&& run) {
  struct Slot {
    detail::SolverWorkspace ws;
    bool busy = false;
  };
  static thread_local Slot slot;
  if (slot.busy) {
    detail::SolverWorkspace own;
    return run(&own);
  }
  slot.busy = true;
  struct Free {
    bool& busy;
    ~Free() { busy = false; }
  } free{slot.busy};
  return run(&slot.ws);
}

}  // namespace

Solution solve(const Problem& problem, const SolverOptions& options) {
  return timed(problem, options, [&](const SolverOptions& o) {
    o.validate();
    problem.validate();
    return inThreadWorkspace(
        [&](detail::SolverWorkspace* ws) { return detail::solveCold(problem, o, ws); });
  });
}

Solution solve(const Problem& problem, const SolverOptions& options, const Field& initial) {
  return timed(problem, options, [&](const SolverOptions& o) {
    o.validate();
    problem.validate();
    return inThreadWorkspace(
        [&](detail::SolverWorkspace* ws) { return detail::solveWarm(problem, o, initial, ws); });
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
  return timed(problem, options_, [&](const SolverOptions& o) {
    problem.validate();
    return detail::solveCold(problem, o, workspace_.get());
  });
}

Solution Solver::solve(const Problem& problem, const Field& initial) {
  return timed(problem, options_, [&](const SolverOptions& o) {
    problem.validate();
    return detail::solveWarm(problem, o, initial, workspace_.get());
  });
}

double maxRelativeResidual(const Problem& problem, const Field& field) {
  return detail::logRelativeResidual(problem, field.log_q);
}

}  // namespace hbvp
