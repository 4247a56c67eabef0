#pragma once
// Solving the BVP: options in, field and report out (Ceres-style Options / Summary).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"

namespace hbvp {

enum class Method {
  Hbvp,        // default: robust hierarchical (multigrid) solver
  Sor,         // BVP-SOR, eq. (3) with the paper's omega
  Gs,          // BVP-GS, lexicographic Gauss-Seidel, eq. (2)
  GsRedBlack,  // red-black Gauss-Seidel (SIMD-friendly ordering)
  LogGs,       // log-space red-black Gauss-Seidel (Wray et al., IROS 2016): the robust baseline
};
std::string_view toString(Method m);
/// Parses "hbvp", "sor", "gs", "gs-rb", "loggs"; throws InputError otherwise.
Method parseMethod(std::string_view name);

enum class StopCriterion {
  UpdateMaxNorm,     // the paper's: max |p_new - p_old| over one iteration/cycle <= tolerance
  RelativeResidual,  // max over free cells |sum w_nb q_nb - q_c| / q_c <= tolerance
};
std::string_view toString(StopCriterion c);

enum class StopReason { Converged, IterationLimit, TimeLimit, Diverging };
std::string_view toString(StopReason r);

/// The solver that produced a field (SolveReport::path), or that an attempt ran.
enum class SolvePath {
  Stationary,       // Method::Gs, GsRedBlack, Sor: sweeps on the finest grid
  LogGs,            // Method::LogGs
  PaperFmg,         // Method::Hbvp with paper_mode: Algorithms 1-2
  ExactTree,        // default: elimination along the tree of free cells (perfect mazes)
  ExactLayers,      // default: block elimination along breadth-first layers (trees of corridors)
  QSpaceFmg,        // default: the q-space FMG with Galerkin coarse levels
  GaugedQSpaceFmg,  // default, eps > 0: the same FMG for u = q / g (the drift factored out)
  LogSpace,         // default: the log-space multigrid, where q leaves double's range
};
/// "stationary", "loggs", "paper-fmg", "exact-tree", "exact-layers", "q-space",
/// "q-space-gauged", "log-space".
std::string_view toString(SolvePath p);

/// Options of the multigrid (HBVP) solver, Algorithms 1-2.
struct MultigridOptions {
  int pre_smooth = 3;   // alpha_1: relaxations before restriction
  int post_smooth = 4;  // alpha_2: relaxations after correction
  int max_cycles = 50;  // upper bound on eta, the V-cycles per level (stop earlier on tolerance)
  int coarsest_cells = 64;  // stop coarsening when a level has at most this many cells per side
  /// true: follow Algorithms 1-2 line by line (point-injected coarse masks, fixed eta), for
  /// reproducing the paper; false: the robust default (see docs/solvers.md).
  bool paper_mode = false;
  /// Paper mode only: how coarse levels see obstacles. Injection (the paper): a coarse node
  /// copies the fine node it sits on. Dilated: a coarse node is an obstacle if any fine node
  /// under its full-weighting footprint is. Either way a coarse node is a goal if any fine
  /// node under the footprint is. Galerkin: no coarse mask; coarse operators R A P with
  /// operator-dependent interpolation (docs/numerics.md), coarsest level solved by banded LU.
  enum class CoarseMask { Injection, Dilated, Galerkin };
  CoarseMask coarse_mask = CoarseMask::Injection;
  /// Paper mode only: Gauss-Seidel ordering of the smoother. The paper says "GS" without an
  /// ordering; red-black vectorises, lexicographic is the classic sweep.
  enum class Smoother { RedBlack, Lexicographic };
  Smoother smoother = Smoother::RedBlack;
  /// Default mode only (criterion RelativeResidual): first try the q-space FMG (Galerkin
  /// coarse levels, red-black smoothing) and keep its field when every reachable cell meets
  /// the tolerance; it gives up within a few cycles when cells underflow (q < 1e-308) or the
  /// tail of q converges too slowly, and the log-space solver runs. false: log space only.
  bool linear_first = true;
  /// Default mode only: where the free cells reachable from the goals form a tree (no loop of
  /// free cells; perfect mazes), solve exactly by elimination along the tree, in log space,
  /// in one O(n) pass, before any iterative path; where free space is a tree of corridors
  /// (mazes with wide corridors), by block elimination along the breadth-first layers from
  /// the goals. Open maps are rejected by scans that usually stop at the first rows.
  /// false: the iterative paths only.
  bool tree_solve = true;
  /// Paper mode only, with Dilated or Galerkin coarse levels (not Injection, the paper line
  /// by line): local relaxation at the goal (docs/solvers.md). A goal of a few cells is a
  /// point source of q that no coarse grid resolves, so the FMG start and each coarse-grid
  /// correction leave their largest error next to it. `goal_sweeps` Gauss-Seidel sweeps over
  /// the free cells within `goal_radius` cells of the goal follow each FMG interpolation and
  /// precede each coarse-grid correction of the solution levels. 0: none. Goal regions whose
  /// boundary has more than 64 cells get none (docs/solvers.md says why 32).
  int goal_sweeps = 32;
  int goal_radius = 8;  // cells (Chebyshev distance)
  /// Paper mode only, with Galerkin coarse levels: Gauss-Seidel sweeps before and after the
  /// coarse-grid correction on each coarse level (alpha_1 and alpha_2 stay on the level being
  /// solved). 0: alpha_1 and alpha_2 on every level, Algorithm 2 as written (docs/solvers.md
  /// measures the choice of 2).
  int coarse_sweeps = 2;
  /// Default mode only (the q-space attempt): after a fine cycle that leaves only a few cells
  /// at or above the tolerance, relax those cells one by one, queueing each neighbour an update
  /// pushes over it (adaptive relaxation), and stop there if every cell then meets the
  /// tolerance; otherwise undo the updates and cycle on. The last shortfall of a cycle is often
  /// a few dozen cells (docs/numerics.md, "The last cells relaxed one by one"). false: cycles
  /// only.
  bool leftover_relaxation = true;
  void validate() const;  // throws InputError naming field, value and rule
};

struct SolverOptions {
  Method method = Method::Hbvp;
  StopCriterion criterion = StopCriterion::RelativeResidual;
  double tolerance = 1e-6;       // meaning depends on `criterion`; must be > 0
  int max_iterations = 1000000;  // sweeps (GS, SOR) or V-cycles (HBVP)
  double time_limit_s = 0.0;     // 0: no limit. Checked between sweeps/cycles.
  MultigridOptions multigrid;
  /// Method::Sor only: 0 uses the paper's omega = 4 / (2 + sqrt(4 - c^2)); a value in (0, 2)
  /// overrides it (the paper's value is tuned for eps = 0 and grows transiently for large eps).
  double sor_omega = 0.0;
  /// Threads of the solve: 0 = all hardware threads. The field is the same bits for every
  /// count. Solves running at once on several threads of the caller share the hardware
  /// threads (a solve gets what the others left, at least its own thread).
  int threads = 0;
  void validate() const;  // throws InputError naming field, value and rule
};

struct LevelReport {
  int width = 0;          // cells
  int height = 0;         // cells
  int iterations = 0;     // sweeps or cycles spent on this level
  double residual = 0.0;  // final residual on this level (criterion's norm)
  double time_ms = 0.0;
};

/// Why and how a solve stopped. Data, not a bool.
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

/// Solves `problem` with `options`. Throws InputError for invalid options or problem.
Solution solve(const Problem& problem, const SolverOptions& options = {});
/// Same, warm-started from `initial` (ln q of an earlier solve of a nearby problem, same
/// size; obstacles, goals and newly opened cells need not be consistent). Used by replanning.
/// Methods without warm-start support solve cold and say so in SolveReport::note.
Solution solve(const Problem& problem, const SolverOptions& options, const Field& initial);

namespace detail {
struct SolverWorkspace;
}

/// A solver that keeps its levels, operators' storage and scratch arrays between solves, for
/// a robot that re-solves maps of one size at a fixed rate: every solve after the first runs
/// in memory it has already touched, where solve() pays the first-touch page faults of fresh
/// memory each time (docs/solvers.md), and updates its Galerkin coarse levels only around the cells that changed
/// since its last problem. Results are those of solve(), bit for bit. Not thread-safe: one
/// per thread.
class Solver {
 public:
  /// Throws InputError for invalid options.
  explicit Solver(SolverOptions options = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  const SolverOptions& options() const { return options_; }
  Solution solve(const Problem& problem);
  /// Warm-started, as hbvp::solve(problem, options, initial).
  Solution solve(const Problem& problem, const Field& initial);

 private:
  SolverOptions options_;
  std::unique_ptr<detail::SolverWorkspace> workspace_;
};

/// Max relative residual of eq. (2) of a field, evaluated in log space, over free cells with
/// finite ln q: max |sum_nb w_nb q_nb / q_c - 1|. Cells with -inf (cut off) are skipped.
double maxRelativeResidual(const Problem& problem, const Field& field);

}  // namespace hbvp
