#pragma once
// The outcome of a solve (Ceres-style Summary): the field, and the report of which path made
// it, why it stopped and with which numbers.
#include <string>
#include <string_view>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/geometry.hpp"
#include "hbvp/solve_options.hpp"

namespace hbvp {

/// Interrupted: SolverOptions::interrupt asked to stop.
enum class StopReason { Converged, IterationLimit, TimeLimit, Diverging, Interrupted };
std::string_view toString(StopReason r);

/// The solver that produced a field (SolveReport::path), or that an attempt ran.
enum class SolvePath {
  Stationary,       // Method::Gs, GsRedBlack, Sor: sweeps on the finest grid
  LogGs,            // Method::LogGs
  PaperFmg,         // Method::HbvpPaper: Algorithms 1-2
  ExactTree,        // default: elimination along the tree of free cells (perfect mazes)
  ExactLayers,      // default: block elimination along breadth-first layers (trees of corridors)
  QSpaceFmg,        // default: the q-space FMG with Galerkin coarse levels
  GaugedQSpaceFmg,  // default, eps > 0: the same FMG for u = q / g (the drift factored out)
  LogSpace,         // default: the log-space multigrid, where q leaves double's range
};
/// "stationary", "loggs", "paper-fmg", "exact-tree", "exact-layers", "q-space",
/// "q-space-gauged", "log-space".
std::string_view toString(SolvePath p);

struct LevelReport {
  int width = 0;          // cells
  int height = 0;         // cells
  int iterations = 0;     // sweeps or cycles spent on this level
  double residual = 0.0;  // final residual on this level (criterion's norm)
  double time_ms = 0.0;
};

/// One try of a solve (SolveReport::attempts).
struct SolveAttempt {
  SolvePath path = SolvePath::Stationary;
  bool warm = false;  // from an initial field
  StopReason reason = StopReason::IterationLimit;
  bool kept = false;  // its field is the solution's
  int iterations = 0;
  double max_relative_residual = 0.0;
  double time_ms = 0.0;
  std::string why;  // why it stopped short, or was not kept (empty when kept as converged)
};

/// Why and how a solve stopped. Data, not a bool.
struct SolveReport {
  Method method = Method::Hbvp;
  StopCriterion criterion = StopCriterion::RelativeResidual;
  StopReason reason = StopReason::IterationLimit;
  int levels = 1;                      // grids in the hierarchy (1 for GS/SOR)
  int iterations = 0;                  // fine-level sweeps or V-cycles
  double residual = 0.0;               // final value of the stopping norm
  double max_relative_residual = 0.0;  // max |sum w q_nb - q_c| / q_c over free reachable cells
  double time_ms = 0.0;   // wall time of the whole solve() call, setup included; no I/O
  double setup_ms = 0.0;  // of time_ms: building levels and operators (the q-space attempt)
  std::vector<LevelReport> per_level;  // coarsest first
  std::vector<double> history;         // stopping norm after each fine iteration/cycle
  /// Free-text caveat, e.g. why a relative residual could not be reached (q underflow).
  std::string note;
  bool warm_started = false;  // solved from an initial field (replanning), not from scratch
  /// The solver whose field this is.
  SolvePath path = SolvePath::Stationary;
  /// Every attempt in the order they ran, the last the one whose field this is: the default
  /// solver tries the exact eliminations (where free space is a tree), the q-space FMG, for
  /// eps > 0 the gauged FMG, then the log-space multigrid, and a warm start before them.
  std::vector<SolveAttempt> attempts;
  /// Default Method::Hbvp, q-space FMG: Gauss-Seidel updates of single cells that took the last
  /// cells above the tolerance below it after the final cycle (0: the cycles alone met it).
  long long local_relaxations = 0;
  /// The cells the solver worked on: the whole map, or for the default Method::Hbvp the
  /// bounding box of the goals and free cells (ln q = -inf outside it, where every cell is an
  /// obstacle). per_level's sizes are the box's levels.
  CellBox box;
  int threads = 1;  // threads the solve ran on (SolverOptions::threads, within the budget)
  bool converged() const { return reason == StopReason::Converged; }
  /// One line: the method, why it stopped, the path that produced the field, the iterations,
  /// the relative residual, the time and the threads, e.g. "hbvp: converged, q-space,
  /// 5 cycles, max relative residual 9.5e-07, 152.1 ms on 2 threads".
  std::string brief() const;
};

struct Solution {
  Field field;
  SolveReport report;
};

}  // namespace hbvp
