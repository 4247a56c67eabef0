#include "multigrid/hierarchy.hpp"

#include <algorithm>

#include "kernels/parallel.hpp"
#include "kernels/simd.hpp"

namespace hbvp::detail {
namespace {

using CoarseMask = PaperMultigridOptions::CoarseMask;

// Node type of coarse node (I, J) from the fine nodes under its full-weighting footprint
// (fine 2I-1..2I+1 x 2J-1..2J+1). A goal anywhere under it makes it a goal, so no goal
// vanishes on coarse grids (the FMG's coarsest solve needs one).
Node coarseNode(const QLevel& fine, int I, int J, CoarseMask mode) {
  bool goal = false, obstacle = false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const Node n = fine.node[fine.at(2 * I + dx, 2 * J + dy)];
      goal = goal || n == Node::Goal;
      obstacle = obstacle || n == Node::Obstacle;
    }
  }
  if (goal) return Node::Goal;
  if (mode == CoarseMask::Dilated) return obstacle ? Node::Obstacle : Node::Free;
  const Node centre = fine.node[fine.at(2 * I, 2 * J)];  // point injection (the paper)
  return centre == Node::Obstacle ? Node::Obstacle : Node::Free;
}

// The stencils of a non-uniform coarse level: eq. (2) for each node's direction, times the
// absorption of its extra decay kappa (ln q per cell of this level; empty `kappas`: none).
// Empty `dirs`: uniform, none.
std::vector<Stencil> levelStencils(const QLevel& L, double eps, const std::vector<Vec2>& dirs,
                                   const std::vector<double>& kappas) {
  std::vector<Stencil> out;
  if (dirs.empty()) return out;
  out.resize(L.padded());
  for (int J = 1; J <= L.h; ++J) {
    for (int I = 1; I <= L.w; ++I) {
      const std::size_t i = L.at(I, J);
      const Stencil s = stencilFor(eps, dirs[i]);
      out[i] = kappas.empty() ? s : scaled(s, absorptionFactor(kappas[i]));
    }
  }
  return out;
}

}  // namespace

std::vector<QLevel> buildHierarchy(const Problem& pb, const PaperMultigridOptions& opt) {
  std::vector<QLevel> levels;
  buildHierarchy(pb, opt, levels);
  return levels;
}

void buildHierarchy(const Problem& pb, const PaperMultigridOptions& opt,
                    std::vector<QLevel>& levels) {
  std::size_t count = 1;  // levels built so far; the rest of `levels` is spare buffers
  if (levels.empty()) levels.emplace_back();
  makeFineLevel(pb, levels[0]);
  // Padded per-node directions and cost decays kappa of the current level (non-uniform
  // problems): a coarse node takes the direction of the fine node it sits on, and twice the
  // mean kappa of its 2 x 2 block (a coarse cell spans two fine ones).
  std::vector<Vec2> dirs;
  std::vector<double> kappas;
  if (!pb.uniform()) {
    dirs.assign(levels[0].padded(), pb.direction);
    if (pb.weighted()) kappas.assign(levels[0].padded(), 0.0);
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        const std::size_t i = levels[0].at(x + 1, y + 1);
        if (!pb.direction_field.empty()) dirs[i] = pb.direction_field(x, y);
        if (pb.weighted()) kappas[i] = pb.cost_weight * pb.costs(x, y) / 252.0;
      }
    }
  }
  double eps = pb.epsilon;
  while (true) {
    const int fw = levels[count - 1].w, fh = levels[count - 1].h;
    if (std::max(fw, fh) <= opt.coarsest_cells || fw < 2 || fh < 2) break;
    if (levels.size() == count) levels.emplace_back();  // may move the levels: refs after it
    const QLevel& fine = levels[count - 1];
    QLevel& coarse = levels[count];
    allocateLevel(coarse, fw / 2, fh / 2);
    std::vector<Vec2> cdirs;
    std::vector<double> ckappas;
    if (!dirs.empty()) cdirs.assign(coarse.padded(), pb.direction);
    if (!kappas.empty()) ckappas.assign(coarse.padded(), 0.0);
    for (int J = 1; J <= coarse.h; ++J) {
      for (int I = 1; I <= coarse.w; ++I) {
        const std::size_t c = coarse.at(I, J);
        coarse.node[c] = coarseNode(fine, I, J, opt.coarse_mask);
        if (!dirs.empty()) cdirs[c] = dirs[fine.at(2 * I, 2 * J)];
        if (kappas.empty()) continue;
        const std::size_t top = fine.at(2 * I - 1, 2 * J - 1);
        const std::size_t bottom = top + static_cast<std::size_t>(fine.stride);
        ckappas[c] = 0.5 * (kappas[top] + kappas[top + 1] + kappas[bottom] + kappas[bottom + 1]);
      }
    }
    eps = std::min(2.0 * eps, kMaxCoarseEpsilon);
    finishLevel(coarse, eps, pb.direction, levelStencils(coarse, eps, cdirs, ckappas));
    ++count;
    dirs = std::move(cdirs);
    kappas = std::move(ckappas);
  }
  levels.resize(count);
}

// Full weighting R = [1 2 1; 2 4 2; 1 2 1] / 16 (times the factor 4 of the coarse scaling),
// separated: each fine column of the three rows under coarse row J blended first,
// v(x) = r(x, 2J - 1) + 2 r(x, 2J) + r(x, 2J + 1), then f(I) = (v(2I - 1) + 2 v(2I) +
// v(2I + 1)) / 4 for a vector of coarse nodes at a time (the even and odd v split by shuffles).
namespace {

template <class V>
[[gnu::always_inline]] inline void restrictRowsLanes(const QLevel& fine, QLevel& coarse, int lo,
                                                     int hi) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const double* r = fine.r.data();
  const std::ptrdiff_t s = fine.stride;
  for (int J = lo; J <= hi; ++J) {
    const double* mid = r + fine.at(0, 2 * J);
    auto v = [&](std::ptrdiff_t x) __attribute__((always_inline)) {
      return mid[x - s] + 2.0 * mid[x] + mid[x + s];
    };
    auto vv = [&](std::ptrdiff_t x) __attribute__((always_inline)) {
      return simd::load<V>(mid + x - s) + 2.0 * simd::load<V>(mid + x) + simd::load<V>(mid + x + s);
    };
    double* f = coarse.f.data() + coarse.at(0, J);
    const double* m = coarse.mask.data() + coarse.at(0, J);
    int I = 1;
    // Coarse I .. I + N - 1 read fine x = 2I - 1 .. 2I + 2N - 1 <= 2 coarse.w + 1 <= fine.w + 1.
    for (; I + kLanes - 1 <= coarse.w; I += kLanes) {
      const std::ptrdiff_t x = 2 * I - 1;
      const V A = vv(x), B = vv(x + kLanes);
      const V even = simd::shuffle<simd::Evens>(A, B);
      const V odd = simd::shuffle<simd::Odds>(A, B);
      const V next = simd::shuffle<simd::ShiftOut>(even, simd::splat<V>(v(x + 2 * kLanes)));
      simd::store(f + I, simd::load<V>(m + I) * (0.25 * (even + 2.0 * odd + next)));
    }
    for (; I <= coarse.w; ++I) {
      const std::ptrdiff_t x = 2 * I;
      f[I] = m[I] * (0.25 * (v(x - 1) + 2.0 * v(x) + v(x + 1)));
    }
  }
}

// Bilinear P (eq. (8)), row by row: the coarse rows under fine row Y blended first,
// t(I) = wa e(I, Y/2) + wb e(I, Y/2 + 1), then v(X) = (t(X/2) + t((X+1)/2)) / 2, which is t
// itself at even X. 2N fine nodes per step from N + 1 t values: the averages of neighbouring
// t for the odd X, interleaved with t for the even X.
template <class V>
[[gnu::always_inline]] inline void prolongRowsLanes(const QLevel& coarse, QLevel& fine, int lo,
                                                    int hi) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const double* e = coarse.u.data();
  for (int Y = lo; Y <= hi; ++Y) {
    // Fine row Y lies on coarse row Y/2 (even) or between rows (Y-1)/2 and (Y+1)/2 (odd).
    const double* ea = e + coarse.at(0, Y >> 1);
    const double* eb = e + coarse.at(0, (Y + 1) >> 1);
    const double wa = (Y & 1) ? 0.5 : 1.0;
    const double wb = (Y & 1) ? 0.5 : 0.0;
    double* u = fine.u.data() + fine.at(0, Y);
    const double* m = fine.mask.data() + fine.at(0, Y);
    auto t = [&](int I) __attribute__((always_inline)) {
      return wa * ea[I] + wb * eb[I];
    };
    const V va = simd::splat<V>(wa), vb = simd::splat<V>(wb);
    int X = 1;
    // 2N fine nodes X .. X + 2N - 1 (X odd) from t(c) .. t(c + N), c = (X - 1) / 2; c + N is
    // at most the right ghost of the coarse row.
    for (; X + 2 * kLanes - 1 <= fine.w; X += 2 * kLanes) {
      using simd::load;
      const int c = (X - 1) >> 1;
      const V T = va * load<V>(ea + c) + vb * load<V>(eb + c);
      const V Tn = va * load<V>(ea + c + 1) + vb * load<V>(eb + c + 1);
      const V avg = 0.5 * (T + Tn);  // odd X; even X take Tn
      const V lo = simd::shuffle<simd::Interleave<false>>(avg, Tn);
      const V hi = simd::shuffle<simd::Interleave<true>>(avg, Tn);
      simd::store(u + X, load<V>(u + X) + load<V>(m + X) * lo);
      simd::store(u + X + kLanes, load<V>(u + X + kLanes) + load<V>(m + X + kLanes) * hi);
    }
    for (; X <= fine.w; ++X) {
      const double v = 0.5 * (t(X >> 1) + t((X + 1) >> 1));  // I0 == I1 for even X
      u[X] += m[X] * v;
    }
  }
}

HBVP_SIMD_KERNEL(void, restrictRows, (const QLevel& fine, QLevel& coarse, int lo, int hi),
                 (fine, coarse, lo, hi))
HBVP_SIMD_KERNEL(void, prolongRows, (const QLevel& coarse, QLevel& fine, int lo, int hi),
                 (coarse, fine, lo, hi))

}  // namespace

// Each coarse row of the restriction, and each fine row of the interpolation, reads the other
// level only: a band of rows per thread (parallel.hpp).
void restrictResidual(const QLevel& fine, QLevel& coarse) {
  forRows(1, coarse.h, static_cast<std::size_t>(4 * coarse.stride),
          [&](int, int, int lo, int hi) { restrictRows(fine, coarse, lo, hi); });
}
void prolongAdd(const QLevel& coarse, QLevel& fine) {
  forRows(1, fine.h, static_cast<std::size_t>(fine.stride),
          [&](int, int, int lo, int hi) { prolongRows(coarse, fine, lo, hi); });
}

void prolongSolution(const QLevel& coarse, QLevel& fine) {
  const std::size_t n = fine.padded();
  for (std::size_t i = 0; i < n; ++i) fine.u[i] = fine.node[i] == Node::Goal ? 1.0 : 0.0;
  prolongAdd(coarse, fine);
}

}  // namespace hbvp::detail
