// The V-cycle and FMG start on Galerkin coarse levels (galerkin.hpp). Everything is allocated
// by the constructor; correct() and fmgStart() allocate nothing.
#include <algorithm>
#include <chrono>

#include "kernels/parallel.hpp"
#include "kernels/simd.hpp"
#include "multigrid/galerkin.hpp"
#include "qspace/relax.hpp"

namespace hbvp::detail {

namespace {

// The fine values of row `row` at columns b + 2k (odd of the node pairs), b + 2k + 1 and
// b + 2k + 2, k = 0..N-1: the 2N + 1 values from b split by shuffles.
template <class V>
struct Columns {
  V left, centre, right;
};
template <class V>
[[gnu::always_inline]] inline Columns<V> columns(const double* row, std::ptrdiff_t b) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const V A = simd::load<V>(row + b), B = simd::load<V>(row + b + kLanes);
  Columns<V> c;
  c.left = simd::shuffle<simd::Evens>(A, B);
  c.centre = simd::shuffle<simd::Odds>(A, B);
  c.right = simd::shuffle<simd::ShiftOut>(c.left, simd::splat<V>(row[b + 2 * kLanes]));
  return c;
}

// out(C) = sum of the 9 fine residuals around 2C, each weighted by the restriction slot that
// maps it to C; a vector of coarse nodes at a time (fine columns split into even and odd).
template <class V>
[[gnu::always_inline]] inline void galerkinRestrictRowsLanes(const double* r, std::ptrdiff_t fs,
                                                             const GalerkinLevel& G,
                                                             UninitialisedLevelArray<double>& out,
                                                             int first, int last) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const std::size_t n = G.padded();
  const float* t[kTransfer];
  for (int k = 0; k < kTransfer; ++k) t[k] = GalerkinLevel::plane(G.restriction(), n, k);
  auto w = [&](std::ptrdiff_t C, int slot) __attribute__((always_inline)) {
    return static_cast<double>(t[slot][C]);
  };
  auto vw = [&](std::ptrdiff_t C, int slot) __attribute__((always_inline)) {
    return simd::loadFloats<V>(t[slot] + C);
  };
  const std::ptrdiff_t cs = G.stride;
  for (int J = std::max(first, 1); J <= std::min(last, G.h); ++J) {
    // 0 on the dead ends of the row, the vectors that hold a live node in full.
    const auto [lo, end] = nodesOf(G.liveIn(J), 1, G.w + 1, kLanes);  // columns
    double* row = out.data() + J * cs;
    std::fill(row + 1, row + lo, 0.0);
    auto I = static_cast<int>(lo);
    const auto hi = static_cast<int>(end) - 1;  // the last live column
    // Coarse I .. I + N - 1 read fine columns 2I - 1 .. 2I + 2N - 1 <= 2 G.w + 1 <= fw + 1.
    for (; I + kLanes - 1 <= G.w && I <= hi; I += kLanes) {
      const std::ptrdiff_t C = J * cs + I;
      const std::ptrdiff_t b = 2 * J * fs + 2 * I - 1;
      const Columns<V> mid = columns<V>(r, b), dn = columns<V>(r, b + fs),
                       up = columns<V>(r, b - fs);
      // The scalar loop's order below.
      const V v = vw(C, kCoincident) * mid.centre + vw(C, kH0) * mid.right +
                  vw(C - 1, kH1) * mid.left + vw(C, kV0) * dn.centre + vw(C - cs, kV1) * up.centre +
                  vw(C, kD00) * dn.right + vw(C - 1, kD10) * dn.left + vw(C - cs, kD01) * up.right +
                  vw(C - cs - 1, kD11) * up.left;
      simd::store(out.data() + C, simd::load<V>(G.dinv.data() + C) != 0.0 ? v : V{});
    }
    if (I > hi) {
      std::fill(row + std::min(I, G.w + 1), row + G.w + 1, 0.0);
      continue;
    }
    for (; I <= G.w; ++I) {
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

// u += v, or with kFloor (the solution level) u = max(u + v, u / 10): see correct().
template <bool kFloor>
[[gnu::always_inline]] inline void addTo(double& u, double v) {
  if constexpr (kFloor) {
    u = std::max(u + v, 0.1 * u);
  } else {
    u += v;
  }
}
template <bool kFloor, class V>
[[gnu::always_inline]] inline void addTo(double* u, V v) {
  V x = simd::load<V>(u);
  if constexpr (kFloor) {
    const V added = x + v, floor = 0.1 * x;
    x = added < floor ? floor : added;
  } else {
    x += v;
  }
  simd::store(u, x);
}

// Fine row Y gets P e: the coincident and edge slots on a coarse row (even Y), the edge and
// centre slots between two (odd Y). 2N fine nodes X = 2c + 1 .. 2c + 2N per step: the odd X
// from coarse c .. c + N - 1, the even X from c + 1 .. c + N, interleaved by shuffles.
template <bool kFloor, class V>
[[gnu::always_inline]] inline void prolongAddImpl(const GalerkinLevel& G,
                                                  const UninitialisedLevelArray<double>& e,
                                                  double* u, std::ptrdiff_t fs, int fw, int fh,
                                                  int first, int last,
                                                  const std::vector<ColumnSpan>* live) {
  constexpr int kLanes = simd::kLanesIn<V>;
  const std::size_t n = G.padded();
  const float* p[kTransfer];
  for (int k = 0; k < kTransfer; ++k) p[k] = GalerkinLevel::plane(G.p, n, k);
  const double* E = e.data();
  const std::ptrdiff_t cs = G.stride;
  auto vp = [&](std::ptrdiff_t C, int slot) __attribute__((always_inline)) {
    return simd::loadFloats<V>(p[slot] + C);
  };
  auto store2 = [&](double* at, V odd, V even) __attribute__((always_inline)) {
    addTo<kFloor>(at, simd::shuffle<simd::Interleave<false>>(odd, even));
    addTo<kFloor>(at + kLanes, simd::shuffle<simd::Interleave<true>>(odd, even));
  };
  for (int Y = std::max(first, 1); Y <= std::min(last, fh); ++Y) {
    const int J = Y >> 1;
    double* row = u + Y * fs;
    const std::ptrdiff_t C0 = J * cs;
    // P is 0 on the fine level's fixed (dead) nodes: only the steps that hold a free one.
    const ColumnSpan span = live == nullptr ? ColumnSpan{1, fw} : spanIn(*live, Y, fw);
    if (span.lo > span.hi) continue;
    // The vector part; coarse indices up to (X + 2N - 1) / 2 <= the right ghost.
    int X = 1 + (span.lo - 1) / (2 * kLanes) * (2 * kLanes);
    const auto more = [&]() __attribute__((always_inline)) {
      return X + 2 * kLanes - 1 <= fw && X <= span.hi;
    };
    if ((Y & 1) == 0) {
      // Fine row on coarse row J: coincident nodes (even X) and horizontal edges (odd X).
      for (; more(); X += 2 * kLanes) {
        const std::ptrdiff_t C = C0 + ((X - 1) >> 1);
        const V ec = simd::load<V>(E + C), ee = simd::load<V>(E + C + 1);
        store2(row + X, vp(C, kH0) * ec + vp(C, kH1) * ee, vp(C + 1, kCoincident) * ee);
      }
      if (X > span.hi) continue;
      for (int I = (X + 1) >> 1; 2 * I <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I], p[kCoincident][C] * E[C]);
      }
      for (int I = (X - 1) >> 1; 2 * I + 1 <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I + 1], p[kH0][C] * E[C] + p[kH1][C] * E[C + 1]);
      }
    } else {
      // Fine row between coarse rows J and J + 1: vertical edges and cell centres.
      for (; more(); X += 2 * kLanes) {
        using simd::load;
        const std::ptrdiff_t C = C0 + ((X - 1) >> 1);
        const V ec = load<V>(E + C), ee = load<V>(E + C + 1);
        const V en = load<V>(E + C + cs), ene = load<V>(E + C + cs + 1);
        const V centre = vp(C, kD00) * ec + vp(C, kD10) * ee + vp(C, kD01) * en + vp(C, kD11) * ene;
        store2(row + X, centre, vp(C + 1, kV0) * ee + vp(C + 1, kV1) * ene);
      }
      if (X > span.hi) continue;
      for (int I = (X + 1) >> 1; 2 * I <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I], p[kV0][C] * E[C] + p[kV1][C] * E[C + cs]);
      }
      for (int I = (X - 1) >> 1; 2 * I + 1 <= fw; ++I) {
        const std::ptrdiff_t C = C0 + I;
        addTo<kFloor>(row[2 * I + 1], p[kD00][C] * E[C] + p[kD10][C] * E[C + 1] +
                                          p[kD01][C] * E[C + cs] + p[kD11][C] * E[C + cs + 1]);
      }
    }
  }
}

template <class V>
[[gnu::always_inline]] inline void prolongFloorRowsLanes(const GalerkinLevel& G,
                                                         const UninitialisedLevelArray<double>& e,
                                                         double* u, std::ptrdiff_t fs, int fw,
                                                         int fh, int first, int last,
                                                         const std::vector<ColumnSpan>* live) {
  prolongAddImpl<true, V>(G, e, u, fs, fw, fh, first, last, live);
}

template <class V>
[[gnu::always_inline]] inline void galerkinProlongAddRowsLanes(
    const GalerkinLevel& G, const UninitialisedLevelArray<double>& e, double* u, std::ptrdiff_t fs,
    int fw, int fh, int first, int last, const std::vector<ColumnSpan>* live) {
  prolongAddImpl<false, V>(G, e, u, fs, fw, fh, first, last, live);
}

HBVP_SIMD_KERNEL(void, prolongFloorRows,
                 (const GalerkinLevel& G, const UninitialisedLevelArray<double>& e, double* u,
                  std::ptrdiff_t fs, int fw, int fh, int first, int last,
                  const std::vector<ColumnSpan>* live),
                 (G, e, u, fs, fw, fh, first, last, live))
HBVP_SIMD_KERNEL(void, galerkinRestrictRows,
                 (const double* r, std::ptrdiff_t fs, const GalerkinLevel& G,
                  UninitialisedLevelArray<double>& out, int first, int last),
                 (r, fs, G, out, first, last))
HBVP_SIMD_KERNEL(void, galerkinProlongAddRows,
                 (const GalerkinLevel& G, const UninitialisedLevelArray<double>& e, double* u,
                  std::ptrdiff_t fs, int fw, int fh, int first, int last,
                  const std::vector<ColumnSpan>* live),
                 (G, e, u, fs, fw, fh, first, last, live))

// Each coarse row of R r, and each fine row of P e, is computed from the other level alone:
// a band of rows per thread (parallel.hpp).
void prolongFloor(const GalerkinLevel& G, const UninitialisedLevelArray<double>& e, double* u,
                  std::ptrdiff_t fs, int fw, int fh, int first, int last,
                  const std::vector<ColumnSpan>* live) {
  forRows(std::max(first, 1), std::min(last, fh), static_cast<std::size_t>(fs),
          [&](int, int, int lo, int hi) { prolongFloorRows(G, e, u, fs, fw, fh, lo, hi, live); });
}

}  // namespace

void galerkinRestrict(const double* r, std::ptrdiff_t fs, const GalerkinLevel& G,
                      UninitialisedLevelArray<double>& out, int first, int last) {
  forRows(std::max(first, 1), std::min(last, G.h), static_cast<std::size_t>(4 * G.stride),
          [&](int, int, int lo, int hi) { galerkinRestrictRows(r, fs, G, out, lo, hi); });
}
void galerkinProlongAdd(const GalerkinLevel& G, const UninitialisedLevelArray<double>& e, double* u,
                        std::ptrdiff_t fs, int fw, int fh, int first, int last,
                        const std::vector<ColumnSpan>* live) {
  forRows(
      std::max(first, 1), std::min(last, fh), static_cast<std::size_t>(fs),
      [&](int, int, int lo, int hi) { galerkinProlongAddRows(G, e, u, fs, fw, fh, lo, hi, live); });
}

namespace {

// v = 0 on padded rows first..last of an array of row stride `stride`, clipped to rows lo..hi.
void zeroRows(double* v, std::ptrdiff_t stride, int first, int last, int lo, int hi) {
  first = std::max(first, lo);
  last = std::min(last, hi);
  if (first <= last) std::fill(v + first * stride, v + (last + 1) * stride, 0.0);
}

}  // namespace

GalerkinHierarchy::GalerkinHierarchy(const QLevel& fine, int coarsest_cells, int pre_smooth,
                                     int post_smooth) {
  rebuild(fine, coarsest_cells, pre_smooth, post_smooth);
}

void GalerkinHierarchy::rebuild(const QLevel& fine, int coarsest_cells, int pre_smooth,
                                int post_smooth) {
  pre_ = pre_smooth;
  post_ = post_smooth;
  coarsest_cells_ = coarsest_cells;
  fitted_ = false;
  auto small = [coarsest_cells](int w, int h) {
    return std::max(w, h) <= coarsest_cells || w < 2 || h < 2;
  };
  std::size_t n = 0;
  for (int w = fine.w, h = fine.h; !small(w, h); w /= 2, h /= 2) ++n;
  levels_.resize(n);  // the levels kept are rebuilt in their own buffers
  bands_.resize(n);
  if (n == 0) return;
  coarsenAll(fine, nullptr);
}

void GalerkinHierarchy::coarsenAll(const QLevel& fine, const FitField* fit) {
  FitField t = fit != nullptr ? *fit : FitField{};
  coarsenQLevel(fine, levels_[0], scratch_, nullptr, fit);
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const GalerkinLevel& C = levels_[l - 1];
    if (fit != nullptr) {
      // The field on level l - 1: injection (coarse node I sits on fine node 2I).
      UninitialisedLevelArray<double>& next = fit_[l & 1];
      next.resize(C.padded());  // written below on every node FitField::at reads
      // FitField::at(2I, 2J) without its bounds test per node: nodes past t's padded grid get
      // 0, the others max(u, 0) (the loop through at() was 1.5% of willow_garage's solve).
      for (int J = 0; J <= C.h + 1; ++J) {
        double* out = next.data() + C.at(0, J);
        const int inside = 2 * J <= t.h + 1 ? std::min(C.w + 1, (t.w + 1) / 2) : -1;
        const double* in = t.u + static_cast<std::ptrdiff_t>(2 * J) * t.stride;
        for (int I = 0; I <= inside; ++I) out[I] = in[2 * I] > 0.0 ? in[2 * I] : 0.0;
        for (int I = inside + 1; I <= C.w + 1; ++I) out[I] = 0.0;
      }
      t = FitField{next.data(), C.stride, C.w, C.h};
    }
    coarsenGalerkin(C, levels_[l], scratch_, nullptr, fit != nullptr ? &t : nullptr);
  }
  for (GalerkinLevel& L : levels_) sizeWithZeroGhosts(L.b, L);
  factorCoarsest(levels_.back(), coarsest_);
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

void GalerkinHierarchy::solveCoarsest() {
  GalerkinLevel& L = levels_.back();
  solveBanded(coarsest_, L.f, L.u);
  for (std::size_t i = 0; i < L.u.size(); ++i) {
    if (L.dinv[i] == 0.0) L.u[i] = 0.0;
  }
}

// Algorithm 2 on coarse level l, from the u already there. With visits_ = 2 it is a W-cycle:
// level l + 1 takes a second iteration from the correction its first visit left, and as the
// first visit's post-smoothing serves as the second one's pre-smoothing, the second visit is a
// coarse correction and post-smoothing only. (The textbook W-cycle, pre-smoothing included,
// measured the same cycle counts on the shared maps and cost more.)
// The smoother is lexicographic Gauss-Seidel (galerkin_smooth.cpp): one pass streams the 9
// coefficients of each node once. A four-colour sweep (parallel with the same bits) ran as
// fast per sweep once vectorised, but changed the cycle counts for 5% more time on one core
// over the map families (docs/notes/numerics-experiments.md). Each residual is taken in the
// pass of the smoothing before it.
// `residual_after`: leave the residual of the final u in L.r (a revisit follows).
void GalerkinHierarchy::cycle(std::size_t l, bool residual_after) {
  if (l + 1 == levels_.size()) {
    solveCoarsest();  // never revisited: a revisit needs a level below
    return;
  }
  galerkinSmooth(levels_[l], pre_, true, bands_[l].first, bands_[l].last);
  coarseCorrection(l, true, residual_after);
}

void GalerkinHierarchy::coarseCorrection(std::size_t l, bool revisit, bool residual_after) {
  GalerkinLevel& L = levels_[l];
  GalerkinLevel& C = levels_[l + 1];
  const RowBand lb = bands_[l], cb = bands_[l + 1];
  galerkinRestrict(L.r.data(), L.stride, C, C.f, cb.first, cb.last);  // L.r: L.u's residual
  zeroRows(C.u.data(), C.stride, cb.first - 1, cb.last + 1, 0, C.h + 1);
  // The coarsest level was solved exactly: a second visit needs a level below C.
  const bool again = revisit && visits_ > 1 && l + 2 < levels_.size();
  cycle(l + 1, again);
  for (int v = 1; again && v < visits_; ++v) coarseCorrection(l + 1, false, v + 1 < visits_);
  galerkinProlongAdd(C, C.u, L.u.data(), L.stride, L.w, L.h, lb.first, lb.last, &L.live);
  galerkinSmooth(L, post_, residual_after, lb.first, lb.last);
}

void GalerkinHierarchy::correct(QLevel& fine) {
  correct(fine, RowBand::all(fine.h));
}

void GalerkinHierarchy::correct(QLevel& fine, RowBand band) {
  // Band mode (fmg_linear.cpp, "Cycles on the rows still moving"): each coarse level works on
  // the rows that cover the band of the level above (the 3 x 3 footprint of R and P), and
  // holds a zero correction outside them. The residual rows just outside a band, which the
  // restriction reads, are zeroed: those nodes have settled. The whole map: the same passes
  // as always.
  const bool whole = band.covers(fine.h);
  RowBand above = band;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const GalerkinLevel& C = levels_[l];
    bands_[l] =
        whole ? RowBand::all(C.h)
              : RowBand{std::max(1, above.first / 2 - 1), std::min(C.h, (above.last + 1) / 2 + 1)};
    above = bands_[l];
  }
  if (!whole) {
    const auto clearAround = [](double* r, std::ptrdiff_t stride, int h, RowBand b) {
      zeroRows(r, stride, b.first - 3, b.first - 1, 1, h);
      zeroRows(r, stride, b.last + 1, b.last + 3, 1, h);
    };
    clearAround(fine.r.data(), fine.stride, fine.h, band);
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
      clearAround(levels_[l].r.data(), levels_[l].stride, levels_[l].h, bands_[l]);
    }
    GalerkinLevel& last = levels_.back();  // solved whole: no stale rows in its f
    std::fill(last.f.begin(), last.f.end(), 0.0);
  }
  GalerkinLevel& C = levels_.front();
  galerkinRestrict(fine.r.data(), fine.stride, C, C.f, bands_[0].first, bands_[0].last);
  zeroRows(C.u.data(), C.stride, bands_[0].first - 1, bands_[0].last + 1, 0, C.h + 1);
  cycle(0, false);
  // The correction is accurate in absolute terms, but far from the goal q is smaller than its
  // error, and a plain add leaves q < 0 there. q > 0 on every reachable cell is what the
  // relative criterion (and ln q) needs, so a correction may shrink q at most tenfold; near
  // convergence corrections are small relative to q and the floor never acts.
  prolongFloor(C, C.u, fine.u.data(), fine.stride, fine.w, fine.h, band.first, band.last,
               &fine.live);
}

void GalerkinHierarchy::fmgStart(QLevel& fine, int cycles, std::vector<double>& ms) {
  using Clock = std::chrono::steady_clock;
  ms.assign(levels_.size(), 0.0);
  for (std::size_t l = 0; l < levels_.size(); ++l) bands_[l] = RowBand::all(levels_[l].h);
  // Goals keep their Dirichlet value (1, or 1 / g with a gauge: q_level.hpp), the rest is 0.
  // The goal data as a right-hand side on every level: b_0 = W u_goal on free fine nodes (the
  // residual of u = Dirichlet data), b_{l+1} = R b_l.
  residualOfGoalData(fine);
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
    galerkinProlongAdd(C, C.u, L.u.data(), L.stride, L.w, L.h, 1, L.h, &L.live);  // line 5
    L.f = L.b;
    for (int j = 0; j < cycles; ++j) cycle(l, false);
    lap(ms[l]);
  }
  GalerkinLevel& C = levels_.front();
  galerkinProlongAdd(C, C.u, fine.u.data(), fine.stride, fine.w, fine.h, 1, fine.h, &fine.live);
  for (double& v : fine.u) v = std::max(v, 0.0);
}

}  // namespace hbvp::detail
