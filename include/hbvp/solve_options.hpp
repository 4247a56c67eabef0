#pragma once
// The options of a solve (Ceres-style Options): the method, the stopping rule, and each
// method's settings, with validate() naming the field, the value and the rule broken.
#include <functional>
#include <string_view>

namespace hbvp {

enum class Method {
  Hbvp,        // default: the robust hierarchical solver (SolverOptions::hbvp)
  HbvpPaper,   // the paper's HBVP, Algorithms 1-2 line by line (SolverOptions::paper)
  Sor,         // BVP-SOR, eq. (3) with the paper's omega
  Gs,          // BVP-GS, lexicographic Gauss-Seidel, eq. (2)
  GsRedBlack,  // red-black Gauss-Seidel (SIMD-friendly ordering)
  LogGs,       // log-space red-black Gauss-Seidel (Wray et al., IROS 2016): the robust baseline
};

std::string_view toString(Method m);
/// Parses "hbvp", "hbvp-paper", "sor", "gs", "gs-rb", "loggs"; throws InputError otherwise.
Method parseMethod(std::string_view name);

enum class StopCriterion {
  UpdateMaxNorm,     // the paper's: max |p_new - p_old| over one iteration/cycle <= tolerance
  RelativeResidual,  // max over free cells |sum w q_nb - q_c| / q_c <= tolerance
};

std::string_view toString(StopCriterion c);

/// Method::HbvpPaper: the paper's Full Multigrid with V-cycles, Algorithms 1-2.
struct PaperMultigridOptions {
  int pre_smooth = 3;       // alpha_1: relaxations before restriction
  int post_smooth = 4;      // alpha_2: relaxations after correction
  int max_cycles = 50;      // eta, the V-cycles per level (stop earlier on tolerance)
  int coarsest_cells = 64;  // stop coarsening when a level has at most this many cells per side
  /// How coarse levels see obstacles. Injection (the paper): a coarse node copies the fine
  /// node it sits on. Dilated: a coarse node is an obstacle if any fine node under its
  /// full-weighting footprint is. Either way a coarse node is a goal if any fine node under
  /// the footprint is. Galerkin: no coarse mask; coarse operators R A P with
  /// operator-dependent interpolation (docs/numerics.md), coarsest level solved by banded LU.
  enum class CoarseMask { Injection, Dilated, Galerkin };
  CoarseMask coarse_mask = CoarseMask::Injection;
  /// Gauss-Seidel ordering of the smoother. The paper says "GS" without an ordering;
  /// red-black vectorises, lexicographic is the classic sweep.
  enum class Smoother { RedBlack, Lexicographic };
  Smoother smoother = Smoother::RedBlack;
  /// With Dilated or Galerkin coarse levels (not Injection, the paper line by line): local
  /// relaxation at the goal (docs/solvers.md). A goal of a few cells is a point source of q
  /// that no coarse grid resolves, so the FMG start and each coarse-grid correction leave
  /// their largest error next to it. `goal_sweeps` Gauss-Seidel sweeps over the free cells
  /// within `goal_radius` cells of the goal follow each FMG interpolation and precede each
  /// coarse-grid correction of the solution levels. 0: none. Goal regions whose boundary has
  /// more than 64 cells get none (docs/solvers.md says why 32).
  int goal_sweeps = 32;
  int goal_radius = 8;  // cells (Chebyshev distance)
  /// With Galerkin coarse levels: Gauss-Seidel sweeps before and after the coarse-grid
  /// correction on each coarse level (alpha_1 and alpha_2 stay on the level being solved).
  /// 0: alpha_1 and alpha_2 on every level, Algorithm 2 as written (docs/solvers.md).
  int coarse_sweeps = 2;
  void validate() const;  // throws InputError naming field, value and rule
};

/// Method::Hbvp, the robust default (docs/design.md): exact eliminations where free space is
/// a tree, the q-space FMG with Galerkin coarse levels where it reaches the tolerance, the
/// log-space solver where it does not. Its stopping rule is StopCriterion::RelativeResidual.
struct DefaultSolverOptions {
  int pre_smooth = 3;   // the q-space FMG's relaxations before restriction
  int post_smooth = 4;  // and after correction
  int max_cycles = 50;  // the log-space solver's outer cycles
  /// First try the q-space FMG and keep its field when every reachable cell meets the
  /// tolerance; it gives up within a few cycles when cells underflow (q < 1e-308) or the tail
  /// of q converges too slowly, and the log-space solver runs. false: log space only.
  bool linear_first = true;
  /// Where the free cells reachable from the goals form a tree (no loop of free cells;
  /// perfect mazes), solve exactly by elimination along the tree, in log space, in one O(n)
  /// pass, before any iterative path; where free space is a tree of corridors (mazes with
  /// wide corridors), by block elimination along the breadth-first layers from the goals.
  /// Open maps are rejected by scans that usually stop at the first rows. false: the
  /// iterative paths only.
  bool tree_solve = true;
  /// In the q-space attempt: after a fine cycle that leaves only a few cells at or above the
  /// tolerance, relax those cells one by one, queueing each neighbour an update pushes over it
  /// (adaptive relaxation), and stop there if every cell then meets the tolerance; otherwise
  /// undo the updates and cycle on (docs/numerics.md, "The last cells relaxed one by one").
  /// false: cycles only.
  bool leftover_relaxation = true;
  void validate() const;  // throws InputError naming field, value and rule
};

struct SolverOptions {
  Method method = Method::Hbvp;
  StopCriterion criterion = StopCriterion::RelativeResidual;
  double tolerance = 1e-6;       // meaning depends on `criterion`; must be > 0
  int max_iterations = 1000000;  // sweeps (GS, SOR) or V-cycles (HBVP)
  double time_limit_s = 0.0;     // 0: no limit. Checked between sweeps/cycles.
  DefaultSolverOptions hbvp;     // Method::Hbvp
  PaperMultigridOptions paper;   // Method::HbvpPaper
  /// Method::Sor only: 0 uses the paper's omega = 4 / (2 + sqrt(4 - c^2)); a value in (0, 2)
  /// overrides it (the paper's value is tuned for eps = 0 and grows transiently for large eps).
  double sor_omega = 0.0;
  /// Threads of the solve: 0 = all hardware threads. The field is the same bits for every
  /// count. Solves running at once on several threads of the caller share the hardware
  /// threads (a solve gets what the others left, at least its own thread).
  int threads = 0;
  /// Polled between sweeps, cycles, bands and attempts (at least every few ms of solving):
  /// returning true stops the solve, whose report then says StopReason::Interrupted. Empty:
  /// never. The Python bindings stop on Ctrl-C this way.
  std::function<bool()> interrupt;
  /// True when `elapsed_s` (seconds since the solve began) is past time_limit_s, or
  /// `interrupt` asks to stop.
  bool stopRequested(double elapsed_s) const {
    return (time_limit_s > 0.0 && elapsed_s >= time_limit_s) || (interrupt && interrupt());
  }
  void validate() const;  // throws InputError naming field, value and rule
};

}  // namespace hbvp
