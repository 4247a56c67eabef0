#pragma once
// One grid of the linear (q-space) solvers: q = 1 - p, stored with a 1-cell ghost border that
// holds q = 0 (outside the map is an obstacle), so the 5-point stencil of eq. (2) needs no
// bounds checks. Padded coordinates: interior cell (x, y) of the map sits at (x + 1, y + 1).
//
// Every level solves (I - W) u = f, W = the stencil weights of eq. (2) on free nodes, with u
// fixed on obstacle/goal nodes. On the solution level u = q and f = 0; on the coarse levels of
// a V-cycle u is the error e and f the restricted residual (eq. (7)).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"
#include "kernels/level_memory.hpp"

namespace hbvp::detail {

/// A run of free nodes of one row (finishLevel's connected-component labelling).
struct NodeRun {
  int lo, hi;            // first and last padded column
  std::uint32_t parent;  // union-find
  std::uint8_t reached;  // on a root: its component touches a goal
};

/// A change of unknown q = g u with g = exp(shift + ax (px - x0) + ay (py - y0)) (padded
/// coordinates px, py). For a uniform eps * v, ax = ln(w_l / w_r) / 2 and ay = ln(w_u / w_d) / 2
/// turn eq. (2) into u_c = sum c_nb u_nb with the symmetric weights c = sqrt(w_l w_r) (left,
/// right) and sqrt(w_u w_d) (up, down), which sum to less than 1. q's exponential fall against
/// the drift moves into g, which the field ln q = ln g + ln u takes exactly: at eps = 1 the
/// q-space FMG gave up on Berlin_0_512 (relative residual 0.36 after 41 cycles) and
/// random512-10-0 (q underflows), and converges on u (docs/numerics.md, "The drift's
/// exponential"). A shift alone leaves the equation as it is and moves its range (rangeShift).
struct Gauge {
  double ax = 0.0, ay = 0.0;  // per cell
  double x0 = 0.0, y0 = 0.0;  // padded coordinates where g = e^shift: the map's centre
  double shift = 0.0;         // ln g at (x0, y0)
  bool active() const { return ax != 0.0 || ay != 0.0 || shift != 0.0; }
  /// A drift gauge: the fine stencil becomes symmetric (a shift alone keeps it).
  bool drift() const { return ax != 0.0 || ay != 0.0; }
  double logAt(double px, double py) const { return shift + ax * (px - x0) + ay * (py - y0); }
};
/// The plain q-space attempt solves for u = q e^kRangeShift: eq. (2) is linear and homogeneous,
/// so the cycles are the same and only the range moves. q <= 1, so u <= e^600 leaves e^109 of
/// double's range above it, and below it q is representable down to e^-1308 (e^-1345 as
/// subnormals) instead of e^-708, so fields that fall below double's own range stay in q space
/// (docs/numerics.md, "The range shift").
constexpr double kRangeShift = 600.0;
/// ln 1e-300: where q (unshifted) is still far above double's underflow.
constexpr double kRepresentableLogQ = -690.0;
/// True when every finite ln q of `field` is at or above `floor`.
bool logQAtLeast(const Field& field, double floor);
inline Gauge rangeShift() {
  Gauge g;
  g.shift = -kRangeShift;
  return g;
}

/// The gauge that makes the fine operator of `problem` symmetric, or none: eps = 0 (already
/// symmetric), a per-cell direction field, or a map whose corners lie so far from every goal
/// along the drift that u = q / g underflows there for certain. Its shift puts the largest
/// goal value 1 / g at e^kRangeShift (u never exceeds it), which leaves the rest of double's
/// range below.
std::optional<Gauge> symmetricGauge(const Problem& problem);

/// The first and last interior column (padded) of one row holding a node that a smoother
/// updates; lo > hi where the row has none. The sweeps skip the fixed nodes before lo and
/// after hi: on building and mine maps whole ends of rows lie outside the free space (the
/// rows' free spans cover 77% of willow_garage, 37% of large_mine).
struct ColumnSpan {
  int lo = 1, hi = 0;
};
/// Span `py` of `live` (sized h + 2), or the whole row of `w` nodes where `live` is empty (a
/// level whose spans were never set).
inline ColumnSpan spanIn(const std::vector<ColumnSpan>& live, int py, int w) {
  return live.empty() ? ColumnSpan{1, w} : live[static_cast<std::size_t>(py)];
}
/// The nodes [first, end) of a row that a kernel taking `block` nodes at a time visits for
/// span `c`, the row's interior being [b, e) (b: column 1): from the block holding c.lo
/// (counted from b) to just after c.hi; both e where the row has none.
struct RowNodes {
  std::ptrdiff_t first, end;
};
inline RowNodes nodesOf(ColumnSpan c, std::ptrdiff_t b, std::ptrdiff_t e, int block) {
  if (c.lo > c.hi) return {e, e};
  return {b + (c.lo - 1) / block * block, b + c.hi};
}
/// Per padded row of a grid of `w` x `h` interior nodes and row stride `stride`: the span of
/// the nodes whose `live` value is nonzero, for rows `first`..`last` (spans sized h + 2).
void liveColumns(const double* live, std::ptrdiff_t stride, int w, int h, int first, int last,
                 std::vector<ColumnSpan>& spans);

struct RelativeResidual;  // relax.hpp

struct QLevel {
  int w = 0;                             // interior cells per row
  int h = 0;                             // interior rows
  std::ptrdiff_t stride = 0;             // w + 2
  double epsilon = 0.0;                  // eps used for this level's stencil
  Gauge gauge;                           // u = q / g (inactive: u = q); the finest level only
  bool uniform = true;                   // one stencil for every cell (else the w* arrays hold it)
  Stencil s;                             // the uniform stencil
  UninitialisedLevelArray<double> u;     // unknown (q or e), padded, ghost border = 0
  LevelArray<double> f;                  // right-hand side, padded; empty on the finest (0)
  UninitialisedLevelArray<double> r;     // residual scratch, padded, ghost border = 0
  UninitialisedLevelArray<double> prev;  // copy of u, for the update norm over a V-cycle
  UninitialisedLevelArray<double> mask;  // 1.0 on free nodes, 0.0 on fixed nodes and ghosts
  LevelArray<double> wl, wr, wu, wd;     // per-node weights when !uniform (0 on fixed nodes)
  LevelArray<Node> node;                 // padded; ghosts are Obstacle
  LevelArray<std::uint8_t> reach;        // padded; 1 on free nodes 4-connected to a goal
  std::vector<std::size_t> goals;        // padded indices of the goal nodes (finishLevel)
  LevelArray<NodeRun> runs;              // finishLevel's scratch, kept with the level
  std::vector<std::uint32_t> row_runs;   // finishLevel's scratch: first run of each row
  std::vector<std::size_t> near_goal;    // free nodes next to a point goal (goal_relaxation.hpp)
  std::vector<ColumnSpan> live;          // per padded row: the free nodes' span (finishLevel)

  std::size_t at(int px, int py) const {
    return static_cast<std::size_t>(py) * static_cast<std::size_t>(stride) +
           static_cast<std::size_t>(px);
  }
  std::size_t padded() const { return static_cast<std::size_t>(stride) * (h + 2); }
  /// The free nodes' span of padded row py; the whole row where finishLevel has not run.
  ColumnSpan liveIn(int py) const { return spanIn(live, py, w); }
};

/// Sizes every array of `level` for w x h cells (all zero, all nodes Obstacle), in the buffers
/// it already holds where they are large enough: a level kept across solves (SolverWorkspace)
/// is rebuilt without touching fresh memory, whose first-touch page faults dominate the setup.
/// A level of the same shape keeps the interior of u, mask, r and prev (their ghosts are 0):
/// finishLevel writes u and mask, the passes r and prev.
/// `rhs` false: f is left empty (the solution level, whose right-hand side is 0: 8 bytes a node
/// neither first-touched nor streamed by the residual passes).
void allocateLevel(QLevel& level, int w, int h, bool rhs = true);
QLevel allocateLevel(int w, int h);
/// Fills masks, colour masks, weights and the reachability flags from `node`, with stencil
/// weights of eq. (2) for `epsilon` and the uniform direction, or the per-node `stencils`
/// (padded; empty: uniform). Sets u to the Dirichlet data (1 on goals, 0 elsewhere).
void finishLevel(QLevel& level, double epsilon, Vec2 direction,
                 const std::vector<Stencil>& stencils);
/// The uniform stencil of the finest level of `problem` (the weights for u with `gauge`).
Stencil fineStencil(const Problem& problem, const Gauge* gauge);
/// The finest level of `problem`, built in `level`'s buffers. With `gauge`: for u = q / g,
/// its symmetric stencil and goal values 1 / g.
void makeFineLevel(const Problem& problem, QLevel& level, const Gauge* gauge = nullptr);
QLevel makeFineLevel(const Problem& problem);
/// The field ln q of the interior of `level.u` (ln u + ln g with a gauge); free cells not
/// 4-connected to a goal get -inf.
Field toField(const QLevel& level);
/// Its inverse for a warm start: u = q / g = e^(min(ln q, 0) - ln g) on the free nodes of
/// `level` (a field of the level's size), within 2 ulp of std::exp; fixed nodes keep their u.
void startFromField(QLevel& level, const Field& field);
/// hbvp::maxRelativeResidual(problem, toField(level)) without the field: the same sums in q
/// (free reachable cells with q > 0; neighbours with q <= 0 count as 0, as their ln q = -inf
/// does), equal to it up to the rounding of ln and exp (relative 1e-13). No exp per
/// neighbour: those were about a tenth of a kept 513^2 paper solve. With a gauge the sums are
/// in u, whose relative residual is q's: c_nb u_nb / u_c = w_nb q_nb / q_c.
double maxRelativeResidual(const QLevel& level);
/// The same, given relativeResidual(level) already taken on level.u as it is (relax.hpp).
double maxRelativeResidual(const QLevel& level, const RelativeResidual& rr);

/// The paper's SOR factor, eq. (3): omega = 4 / (2 + sqrt(4 - c^2)), c = cos(pi/m) + cos(pi/n).
/// A 1 x 1 grid would give omega = 2 (no convergence); it gets 1.
double paperSorOmega(int m, int n);
/// The same formula with c generalised to the stencil of eq. (2): c = 4 (sqrt(w_l w_r)
/// cos(pi/m) + sqrt(w_u w_d) cos(pi/n)), twice the Jacobi spectral radius bound of the
/// perturbed operator (the convective stencil is diagonally similar to a symmetric one). Equals
/// paperSorOmega for eps = 0; smaller for eps > 0, which avoids the transient growth of the
/// paper's value there. Per-cell directions: 1 (plain GS).
double stencilSorOmega(const QLevel& level);

}  // namespace hbvp::detail
