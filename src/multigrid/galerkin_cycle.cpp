// The V-cycle and FMG start on Galerkin coarse levels (galerkin.hpp). Everything is allocated
// by the constructor; correct() and fmgStart() allocate nothing.
#include <algorithm>
#include <chrono>

#include "multigrid/galerkin.hpp"
#include "solve/relax.hpp"

namespace hbvp::detail {

void galerkinRestrict(const double* r, std::ptrdiff_t fs, const GalerkinLevel& G,
                      std::vector<double>& out) {
  const float* t = G.rt.data();
  const std::ptrdiff_t cs = G.stride;
  auto w = [t](std::ptrdiff_t C, int slot) { return static_cast<double>(t[kTransfer * C + slot]); };
  for (int J = 1; J <= G.h; ++J) {
    for (int I = 1; I <= G.w; ++I) {
      const std::ptrdiff_t C = J * cs + I;
      const std::ptrdiff_t c = 2 * J * fs + 2 * I;  // fine node under C; its 3 x 3 footprint
      // is inside the fine padded array (2I + 1 <= fw + 1, 2J + 1 <= fh + 1).
      const double v = w(C, kCoincident) * r[c] + w(C, kH0) * r[c + 1] + w(C - 1, kH1) * r[c - 1] +
                       w(C, kV0) * r[c + fs] + w(C - cs, kV1) * r[c - fs] +
                       w(C, kD00) * r[c + fs + 1] + w(C - 1, kD10) * r[c + fs - 1] +
                       w(C - cs, kD01) * r[c - fs + 1] + w(C - cs - 1, kD11) * r[c - fs - 1];
      out[static_cast<std::size_t>(C)] = G.dinv[static_cast<std::size_t>(C)] != 0.0 ? v : 0.0;
    }
  }
}

namespace {

// u += v, or with kFloor (the solution level) u = max(u + v, u / 10): see correct().
template <bool kFloor>
inline void addTo(double& u, double v) {
  if constexpr (kFloor) {
    u = std::max(u + v, 0.1 * u);
  } else {
    u += v;
  }
}

template <bool kFloor>
void prolongAddImpl(const GalerkinLevel& G, const std::vector<double>& e, double* u,
                    std::ptrdiff_t fs, int fw, int fh) {
  const float* p = G.p.data();
  const double* E = e.data();
  const std::ptrdiff_t cs = G.stride;
  for (int Y = 1; Y <= fh; ++Y) {
    const int J = Y >> 1;
    double* row = u + Y * fs;
    const std::ptrdiff_t C0 = J * cs;
    if ((Y & 1) == 0) {
      // Fine row on coarse row J: coincident nodes (even X) and horizontal edges (odd X).
      for (int I = 1; 2 * I <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I], p[kTransfer * C + kCoincident] * E[C]);
      }
      for (int I = 0; 2 * I + 1 <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I + 1],
                      p[kTransfer * C + kH0] * E[C] + p[kTransfer * C + kH1] * E[C + 1]);
      }
    } else {
      // Fine row between coarse rows J and J + 1: vertical edges and cell centres.
      for (int I = 1; 2 * I <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I],
                      p[kTransfer * C + kV0] * E[C] + p[kTransfer * C + kV1] * E[C + cs]);
      }
      for (int I = 0; 2 * I + 1 <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        const float* w = p + kTransfer * C;
        addTo<kFloor>(row[2 * I + 1], w[kD00] * E[C] + w[kD10] * E[C + 1] + w[kD01] * E[C + cs] +
                                          w[kD11] * E[C + cs + 1]);
      }
    }
  }
}

}  // namespace

void galerkinProlongAdd(const GalerkinLevel& G, const std::vector<double>& e, double* u,
                        std::ptrdiff_t fs, int fw, int fh) {
  prolongAddImpl<false>(G, e, u, fs, fw, fh);
}

GalerkinHierarchy::GalerkinHierarchy(const QLevel& fine, int coarsest_cells, int pre_smooth,
                                     int post_smooth) {
  rebuild(fine, coarsest_cells, pre_smooth, post_smooth);
}

void GalerkinHierarchy::rebuild(const QLevel& fine, int coarsest_cells, int pre_smooth,
                                int post_smooth) {
  pre_ = pre_smooth;
  post_ = post_smooth;
  coarsest_cells_ = coarsest_cells;
  auto small = [coarsest_cells](int w, int h) {
    return std::max(w, h) <= coarsest_cells || w < 2 || h < 2;
  };
  std::size_t n = 0;
  for (int w = fine.w, h = fine.h; !small(w, h); w /= 2, h /= 2) ++n;
  levels_.resize(n);  // the levels kept are rebuilt in their own buffers
  if (n == 0) return;
  coarsenQLevel(fine, levels_[0], scratch_, nullptr);
  for (std::size_t l = 1; l < n; ++l) {
    coarsenGalerkin(levels_[l - 1], levels_[l], scratch_, nullptr);
  }
  for (std::size_t l = 0; l < n; ++l) levels_[l].b.assign(levels_[l].padded(), 0.0);
  factorCoarsest(levels_[n - 1], coarsest_);
}

namespace {

// Which coarse nodes can change when rows `fine` of the finer operator change. A_c(C) reads
// fine rows 2C - 3 .. 2C + 4 through R, A and P, and the dead-node pass one coarse node more:
// a margin of 3 bounds it. 4 for safety; Galerkin.LocalUpdateEqualsRebuild, which checks the
// result against a full rebuild for 46 edits, passes with any margin from 1.
CoarseBox coarseBoxOf(const CoarseBox& fine) {
  constexpr int kMargin = 4;
  return {(fine.x0 >> 1) - kMargin, (fine.y0 >> 1) - kMargin, (fine.x1 >> 1) + kMargin,
          (fine.y1 >> 1) + kMargin};
}

}  // namespace

void GalerkinHierarchy::update(const QLevel& fine, CoarseBox changed, int pre_smooth,
                               int post_smooth) {
  pre_ = pre_smooth;
  post_ = post_smooth;
  if (levels_.empty() || changed.x1 < changed.x0 || changed.y1 < changed.y0) return;
  CoarseBox box = coarseBoxOf(changed);
  coarsenQLevel(fine, levels_[0], scratch_, &box);
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    box = coarseBoxOf(box);
    coarsenGalerkin(levels_[l - 1], levels_[l], scratch_, &box);
  }
  factorCoarsest(levels_.back(), coarsest_);
}

// Lexicographic Gauss-Seidel (galerkin_smooth.cpp). One pass streams the 9 coefficients of each
// node once (a four-colour sweep, the 9-point analogue of red-black, reads each cache line of
// the coefficients about twice and measured 3x slower as a scalar loop).
void GalerkinHierarchy::smooth(GalerkinLevel& L) {
  galerkinSmooth(L);
}

void GalerkinHierarchy::residual(GalerkinLevel& L) {
  galerkinResidual(L);
}

void GalerkinHierarchy::solveCoarsest() {
  GalerkinLevel& L = levels_.back();
  solveBanded(coarsest_, L.f, L.u);
  for (std::size_t i = 0; i < L.u.size(); ++i) {
    if (L.dinv[i] == 0.0) L.u[i] = 0.0;
  }
}

// Algorithm 2 on coarse level l, from the u already there.
void GalerkinHierarchy::vcycle(std::size_t l) {
  if (l + 1 == levels_.size()) {
    solveCoarsest();
    return;
  }
  GalerkinLevel& L = levels_[l];
  GalerkinLevel& C = levels_[l + 1];
  for (int a = 0; a < pre_; ++a) smooth(L);
  residual(L);
  galerkinRestrict(L.r.data(), L.stride, C, C.f);
  std::fill(C.u.begin(), C.u.end(), 0.0);
  vcycle(l + 1);
  galerkinProlongAdd(C, C.u, L.u.data(), L.stride, L.w, L.h);
  for (int a = 0; a < post_; ++a) smooth(L);
}

void GalerkinHierarchy::correct(QLevel& fine) {
  GalerkinLevel& C = levels_.front();
  galerkinRestrict(fine.r.data(), fine.stride, C, C.f);
  std::fill(C.u.begin(), C.u.end(), 0.0);
  vcycle(0);
  // The correction is accurate in absolute terms, but far from the goal q is smaller than its
  // error, and a plain add leaves q < 0 there. q > 0 on every reachable cell is what the
  // relative criterion (and ln q) needs, so a correction may shrink q at most tenfold; near
  // convergence corrections are small relative to q and the floor never acts.
  prolongAddImpl<true>(C, C.u, fine.u.data(), fine.stride, fine.w, fine.h);
}

void GalerkinHierarchy::fmgStart(QLevel& fine, int cycles, std::vector<double>& ms) {
  using Clock = std::chrono::steady_clock;
  ms.assign(levels_.size(), 0.0);
  const std::size_t n = fine.padded();
  for (std::size_t i = 0; i < n; ++i) fine.u[i] = fine.node[i] == Node::Goal ? 1.0 : 0.0;
  // The goal data as a right-hand side on every level: b_0 = W u_goal on free fine nodes (the
  // residual of u = Dirichlet data), b_{l+1} = R b_l.
  detail::residual(fine);
  galerkinRestrict(fine.r.data(), fine.stride, levels_[0], levels_[0].b);
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    galerkinRestrict(levels_[l - 1].b.data(), levels_[l - 1].stride, levels_[l], levels_[l].b);
  }
  auto t = Clock::now();
  auto lap = [&t](double& out) {
    const auto now = Clock::now();
    out = std::chrono::duration<double>(now - t).count() * 1e3;
    t = now;
  };
  GalerkinLevel& last = levels_.back();
  last.f = last.b;  // same size: copies, never allocates
  solveCoarsest();  // Algorithm 1, line 2
  lap(ms.back());
  for (std::size_t l = levels_.size() - 1; l-- > 0;) {
    GalerkinLevel& L = levels_[l];
    GalerkinLevel& C = levels_[l + 1];
    std::fill(L.u.begin(), L.u.end(), 0.0);
    galerkinProlongAdd(C, C.u, L.u.data(), L.stride, L.w, L.h);  // line 5
    L.f = L.b;
    for (int j = 0; j < cycles; ++j) vcycle(l);
    lap(ms[l]);
  }
  GalerkinLevel& C = levels_.front();
  galerkinProlongAdd(C, C.u, fine.u.data(), fine.stride, fine.w, fine.h);
  for (double& v : fine.u) v = std::max(v, 0.0);
}

}  // namespace hbvp::detail
