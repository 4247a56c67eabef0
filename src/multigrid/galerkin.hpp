#pragma once
// Galerkin coarse levels for the q-space multigrid (PaperMultigridOptions::CoarseMask::Galerkin).
//
// The coarse operators are A_c = R A P, with operator-dependent interpolation P in the style
// of Dendy's black-box multigrid: P is built from the fine operator's own couplings, so a fine
// node next to an obstacle takes less of the coarse correction than one in the open, and a
// coarse node learns about walls thinner than its footprint through A_c instead of through a
// mask. R is the transpose of the same construction on A^T (the operator is non-symmetric for
// eps > 0). No coarse node is ever marked an obstacle; a coarse node whose row of A_c vanishes
// (every fine node around it is fixed) is "dead" and keeps a zero correction.
//
// Geometry: the levels are vertex-centred in padded coordinates as in hierarchy.hpp (coarse
// node I sits on fine node 2I, ghosts hold 0), so any map size works without padding.
// Stencils are 9-point, index k = (dy + 1) * 3 + (dx + 1), k = 4 the centre.
#include <cstddef>
#include <vector>

#include "qspace/q_level.hpp"
#include "qspace/relax.hpp"

namespace hbvp::detail {

/// The offsets of stencil slot k.
constexpr int kDx(int k) {
  return k % 3 - 1;
}
constexpr int kDy(int k) {
  return k / 3 - 1;
}

/// The transfer weights between a coarse node C = (I, J) and the fine nodes it "owns":
/// fine (2I, 2J), (2I + 1, 2J), (2I, 2J + 1) and (2I + 1, 2J + 1). kTransfer planes, one per
/// slot, each indexed by the coarse padded index (GalerkinLevel::plane), so that the vector
/// transfers read a row of one slot contiguously. Float, like the coarse operators: the coarse
/// levels only compute a correction, so rounding them to 7 digits changes the convergence
/// factor, not the solution, and halves the memory they stream (and first touch) per cycle.
enum TransferSlot : int {
  kCoincident = 0,  // fine (2I, 2J)         -> C
  kH0,              // fine (2I + 1, 2J)     -> (I, J)
  kH1,              //                       -> (I + 1, J)
  kV0,              // fine (2I, 2J + 1)     -> (I, J)
  kV1,              //                       -> (I, J + 1)
  kD00,             // fine (2I + 1, 2J + 1) -> (I, J)
  kD10,             //                       -> (I + 1, J)
  kD01,             //                       -> (I, J + 1)
  kD11,             //                       -> (I + 1, J + 1)
  kTransfer
};

struct GalerkinLevel {
  int w = 0, h = 0;           // interior nodes
  std::ptrdiff_t stride = 0;  // w + 2
  // Every array is sized with zero ghosts, its interior written before it is read
  // (galerkin_setup.cpp), so none is zero-filled in full.
  UninitialisedLevelArray<float> a;         // 9 planes of padded() nodes (coef); dead rows 0
  UninitialisedLevelArray<double> dinv;     // 1 / a_centre on live nodes, 0 on dead nodes
  UninitialisedLevelArray<double> u, f, r;  // padded
  UninitialisedLevelArray<double> b;        // FMG only: the restricted right-hand side
  UninitialisedLevelArray<float> p;         // prolongation from this level to the finer one (slots)
  UninitialisedLevelArray<float> rt;        // restriction from the finer level to this one (slots)
  /// The finer level's operator is symmetric (eps = 0: every weight of eq. (2) is 1/4; or a
  /// gauged stencil; and P^T A P keeps the symmetry): R = P^T, which the construction on A^T gives
  /// bit for bit, so rt is neither computed nor stored (9 floats a coarse node, about a tenth of a
  /// first solve's memory) and restriction() is p.
  bool symmetric = false;
  std::vector<ColumnSpan> live;  // per padded row: the live nodes' span (coarsen)
  /// The live nodes' span of padded row py; the whole row where coarsen has not set it.
  ColumnSpan liveIn(int py) const { return spanIn(live, py, w); }
  const UninitialisedLevelArray<float>& restriction() const { return symmetric ? p : rt; }
  /// Slot `slot` of the transfer weights t (p or rt): padded() floats from there.
  static const float* plane(const UninitialisedLevelArray<float>& t, std::size_t padded, int slot) {
    return t.data() + static_cast<std::size_t>(slot) * padded;
  }
  std::size_t at(int px, int py) const {
    return static_cast<std::size_t>(py) * static_cast<std::size_t>(stride) +
           static_cast<std::size_t>(px);
  }
  std::size_t padded() const { return static_cast<std::size_t>(stride) * (h + 2); }
  /// Coefficient k (kDx / kDy order, 4 = centre) of node i. One plane per k, so that a row of
  /// one coefficient is contiguous for the vector smoother (galerkin_smooth.cpp).
  float& coef(int k, std::size_t i) { return a[static_cast<std::size_t>(k) * padded() + i]; }
  float coef(int k, std::size_t i) const { return a[static_cast<std::size_t>(k) * padded() + i]; }
};

/// An inclusive rectangle of nodes in padded coordinates (GalerkinHierarchy::update).
struct CoarseBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};

/// A field on a finer level's padded grid (stride, w x h interior) that the interpolation is
/// fitted to (GalerkinHierarchy::fitTo, galerkin_fit.cpp); 0 outside the padded grid.
struct FitField {
  const double* u = nullptr;
  std::ptrdiff_t stride = 0;
  int w = 0, h = 0;
  double at(int px, int py) const {
    if (px < 0 || py < 0 || px > w + 1 || py > h + 1) return 0.0;
    const double v = u[static_cast<std::ptrdiff_t>(py) * stride + px];
    return v > 0.0 ? v : 0.0;
  }
};

/// Scratch of the setup (fine operator rows split by column parity, and a ring of 3 fine rows
/// of A P), kept by the hierarchy so that a rebuild allocates nothing. Level memory (0.5 MB at
/// 513^2): from the heap, a fresh solve's second call still first-touched it.
struct GalerkinScratch {
  LevelArray<double> ops;
  LevelArray<double> ap;
};

/// Banded LU (no pivoting: the coarse operators are diagonally dominant M-matrix-like) of the
/// coarsest level, ordered along its longer side so the band is the shorter side + 1.
struct BandedLu {
  int n = 0, band = 0;
  bool by_rows = true;            // true: index = y * w + x (w <= h); false: x * h + y
  std::vector<double> lu;         // n x (2 band + 1)
  std::vector<double> x;          // solve scratch
  std::vector<std::size_t> node;  // padded index of each unknown
};

/// Level 0 is the problem's own QLevel (held by the caller); levels() are the coarse ones,
/// finest first.
class GalerkinHierarchy {
 public:
  /// Coarsens while the longer side exceeds `coarsest_cells` and both sides are at least 2.
  GalerkinHierarchy(const QLevel& fine, int coarsest_cells, int pre_smooth, int post_smooth);
  /// The same for a new fine level, in the buffers of the levels already held (no fresh
  /// memory when the map size is unchanged: see SolverWorkspace).
  void rebuild(const QLevel& fine, int coarsest_cells, int pre_smooth, int post_smooth);
  /// The same result as rebuild(), bit for bit, when `fine` differs from the level the
  /// hierarchy was built for only in the rows of its operator inside `changed` (padded fine
  /// coordinates; same size and stencil): each level recomputes the nodes whose values can
  /// depend on those rows, then the coarsest level is refactored. Replanning after a local
  /// edit pays for the edit's neighbourhood, not for the map.
  void update(const QLevel& fine, CoarseBox changed, int pre_smooth, int post_smooth);
  /// Rebuilds every level with the interpolation fitted to the field in fine.u (each fine
  /// node's row of P scaled so that P reproduces the field there, within [1/2, 2]; the field
  /// injected onto each coarser level in turn; galerkin_fit.cpp), then R = P^T and A_c. Only
  /// for symmetric operators (R = P^T); returns false, changing nothing, otherwise. Until the
  /// next rebuild the hierarchy is fitted(), and update() may not be used on it.
  bool fitTo(const QLevel& fine);
  bool fitted() const { return fitted_; }
  /// The `coarsest_cells` the hierarchy was built with.
  int coarsestCells() const { return coarsest_cells_; }

  std::size_t size() const { return levels_.size(); }
  const GalerkinLevel& level(std::size_t i) const { return levels_[i]; }

  /// Coarse-grid correction of the fine level (Algorithm 1, lines 8-11): fine.r must hold the
  /// residual; restricts it, runs a cycle on the coarse levels and adds P e to fine.u.
  void correct(QLevel& fine);
  /// The same on the rows of `band` of the fine level only (the other rows have settled):
  /// restricts those rows' residual, cycles on the coarse rows that cover them, and adds P e
  /// to them.
  void correct(QLevel& fine, RowBand band);

  /// Visits of each coarse level per visit of the level above it: 1 is the paper's V-cycle
  /// (Algorithm 2), 2 a W-cycle (galerkin_cycle.cpp). Kept across rebuilds and updates.
  void setCoarseVisits(int visits) { visits_ = visits; }

  /// FMG start (Algorithm 1, lines 2-5): restricts the goal data to every level, solves the
  /// coarsest exactly, runs `cycles` cycles on each intermediate level from the prolonged
  /// coarser solution and sets fine.u = Dirichlet data + P u_1. `ms` receives each coarse
  /// level's time (finest coarse level first).
  void fmgStart(QLevel& fine, int cycles, std::vector<double>& ms);

 private:
  // levels_[l].u from zero or an initial guess, rhs levels_[l].f; `residual_after`: leave
  // the residual of the result in levels_[l].r.
  void cycle(std::size_t l, bool residual_after);
  // Of level l from level l + 1 (levels_[l].r holds the residual), then post-smoothing;
  // `revisit`: the W-cycle's further visits of level l + 1 (none within such a visit itself:
  // its own cycle(l + 2) has them).
  void coarseCorrection(std::size_t l, bool revisit, bool residual_after);
  void solveCoarsest();
  // Every level from the finest coarse one down, in the buffers held, then the coarsest
  // level's factors; with `fit`, P fitted to it (galerkin_fit.cpp).
  void coarsenAll(const QLevel& fine, const FitField* fit);

  std::vector<GalerkinLevel> levels_;
  std::vector<RowBand> bands_;  // the rows each coarse level works on in this cycle
  GalerkinScratch scratch_;
  BandedLu coarsest_;
  UninitialisedLevelArray<double> fit_[2];  // fitTo's field on a coarse level, two in turn
  bool fitted_ = false;
  int pre_ = 1, post_ = 1;
  int visits_ = 1;
  int coarsest_cells_ = 0;
};

// Transfers between a finer level (the padded arrays of a QLevel or GalerkinLevel, stride
// `fs`, fw x fh interior) and its coarse level. Exposed for the tests.
/// out = R fine_r on live coarse nodes, 0 elsewhere.
/// With `first`, `last`: coarse padded rows first..last only.
void galerkinRestrict(const double* fine_r, std::ptrdiff_t fs, const GalerkinLevel& coarse,
                      UninitialisedLevelArray<double>& out, int first = 1, int last = 1 << 30);
/// fine_u += P e (P is 0 on fixed fine nodes).
/// With `first`, `last`: fine padded rows first..last only. With `live` (the fine level's
/// spans, q_level.hpp): only the columns of each row that hold a free or live node.
void galerkinProlongAdd(const GalerkinLevel& coarse, const UninitialisedLevelArray<double>& e,
                        double* fine_u, std::ptrdiff_t fs, int fw, int fh, int first = 1,
                        int last = 1 << 30, const std::vector<ColumnSpan>* live = nullptr);

/// P, R and A_c = R A P of the coarse level of `fine` (the problem's level, whose operator is
/// I - W on free nodes, or a Galerkin level), built in `coarse`'s buffers (galerkin_setup.cpp).
/// With `box`, only the coarse nodes in it are recomputed and `coarse` must already be the
/// coarse level of a fine level of the same size (GalerkinHierarchy::update).
/// With `fit` (symmetric operators, whole levels only): P fitted to that field on `fine`'s
/// grid (GalerkinHierarchy::fitTo).
void coarsenQLevel(const QLevel& fine, GalerkinLevel& coarse, GalerkinScratch& scratch,
                   const CoarseBox* box, const FitField* fit = nullptr);
void coarsenGalerkin(const GalerkinLevel& fine, GalerkinLevel& coarse, GalerkinScratch& scratch,
                     const CoarseBox* box, const FitField* fit = nullptr);
/// The fit of the transfer weights of coarse row J (galerkin_fit.cpp), columns lo..hi: the
/// edge nodes' weights (fine (2I + 1, 2J) and (2I, 2J + 1)), or the cell nodes' (fine
/// (2I + 1, 2J + 1)), which are built from the edge nodes' and so come after them.
void fitEdgeWeights(UninitialisedLevelArray<float>& p, const GalerkinLevel& coarse,
                    const FitField& fit, int J, int lo, int hi);
void fitCellWeights(UninitialisedLevelArray<float>& p, const GalerkinLevel& coarse,
                    const FitField& fit, int J, int lo, int hi);
/// The same into a new level (the tests).
GalerkinLevel coarsenQLevel(const QLevel& fine);
GalerkinLevel coarsenGalerkin(const GalerkinLevel& fine);

/// Kernels of a Galerkin level (galerkin_smooth.cpp): `sweeps` lexicographic Gauss-Seidel
/// sweeps of A u = f (in one pass over memory), and r = f - A u on live nodes (0 on dead
/// nodes and ghosts).
/// With `first`, `last`: those padded rows only (the others hold their values).
void galerkinSmooth(GalerkinLevel& L, int sweeps = 1, bool then_residual = false, int first = 1,
                    int last = 1 << 30);
void galerkinResidual(GalerkinLevel& L);

void factorCoarsest(const GalerkinLevel& L, BandedLu& lu);
void solveBanded(BandedLu& lu, const UninitialisedLevelArray<double>& f,
                 UninitialisedLevelArray<double>& u);

}  // namespace hbvp::detail
