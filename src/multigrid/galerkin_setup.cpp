// Setup of the Galerkin coarse levels (galerkin.hpp): operator-dependent interpolation and the
// coarse operators R A P. Runs once per solve (the coarsest level's banded LU is in
// banded_lu.cpp).
//
// A vector of coarse nodes at a time (simd.hpp: 8, 4 or 2). For coarse column I, the fine nodes of
// its footprint are 2I - 1, 2I and 2I + 1, whose column parities do not depend on I: every product
// of R, A and P has the same shape at every coarse node, and reads R and P at coarse offsets and A
// at fine offsets that are the same for all lanes. So each fine row of the operator is split once
// by column parity (galerkin_rows.cpp), and everything else runs on contiguous coarse-indexed rows.
// The row tails take the same templates with one lane (double), the same operations in the same
// order, so a node's values do not depend on where its row's vectors start: a box update
// (GalerkinHierarchy::update) matches a full rebuild bit for bit. As a scalar loop node by node,
// this setup took 64 ns per fine node on a 513^2 random map (half of a fresh paper-mode solve), and
// it also needed a shortcut for open nodes (whose neighbourhood is all free) to be affordable on
// large maps. See docs/numerics.md.
#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "multigrid/galerkin.hpp"
#include "multigrid/galerkin_rows.hpp"

namespace hbvp::detail {
namespace {

using namespace galerkin_rows;

// A fine level for coarsen(): its size and its rows. kNine: its operator has corner
// couplings (a Galerkin level; the problem's own level is 5-point).
template <class Level, bool kNineSlots>
struct Fine {
  const Level& L;
  static constexpr bool kNine = kNineSlots;
  int w() const { return L.w; }
  int h() const { return L.h; }
  /// A = A^T: eps = 0 on the problem's level (uniform weights 1/4 whatever the direction), or
  /// its gauged stencil (q_level.hpp, Gauge), inherited by R A P with R = P^T.
  bool symmetric() const {
    if constexpr (std::is_same_v<Level, QLevel>) {
      return L.epsilon == 0.0 || L.gauge.drift();
    } else {
      return L.symmetric;
    }
  }
  void gather(int y, int parity, int lo, int hi, const OpRow& a, const OpRow* at) const {
    gatherOpRow(L, y, parity, lo, hi, a, at);
  }
};

// Doubles per scratch row of a coarse row of stride cs: a whole number of vectors, and never a
// multiple of 2 KiB. Rows a multiple of 4 KiB apart share the L1 cache's sets, and the kernels
// below stream up to 40 of them at once: at Milan_1_1024's stride (514) the first coarsening
// took 29 ns per fine node, against 18-25 on the other large maps.
std::size_t rowLength(std::ptrdiff_t cs) {
  constexpr std::size_t kLanes = simd::kMaxLanes;
  std::size_t len = (static_cast<std::size_t>(cs) + kLanes - 1) / kLanes * kLanes + kLanes;
  if (len % 256 == 0) len += kLanes;
  return len;
}

// The transfer planes of a coarse level (p or rt), offset to coarse row J.
struct TransferRow {
  float* t[kTransfer];
  TransferRow(UninitialisedLevelArray<float>& v, std::size_t plane, std::ptrdiff_t row) {
    for (int k = 0; k < kTransfer; ++k) t[k] = v.data() + static_cast<std::size_t>(k) * plane + row;
  }
};

// Pass 1 of the interpolation on coarse row J: the coincident weight (fine (2I, 2J)) and the
// edge weights, of a fine node between two coarse nodes on a coarse row (fine (2I + 1, 2J):
// `even1`) or column (fine (2I, 2J + 1): `odd0`), its stencil collapsed onto that line.
template <bool kNine, class V>
[[gnu::always_inline]] inline void edgeWeights(const OpRow& even0, const OpRow& even1,
                                               const OpRow& odd0, const TransferRow& w,
                                               std::ptrdiff_t I) {
  auto op = [I](const OpRow& r, int k) __attribute__((always_inline)) {
    return !kNine && isCorner(k) ? V{} : ld<V>(r.k[k] + I);
  };
  stf(w.t[kCoincident] + I, ifPositive(op(even0, kLive), V{} + 1.0));
  // Side s of the collapsed stencil: slots s * along + t * across, t = 0..2.
  auto line = [&](const OpRow& r, int along, int across, int s0, int s1)
      __attribute__((always_inline)) {
    auto side = [&](int s) __attribute__((always_inline)) {
      return op(r, s * along) + op(r, s * along + across) + op(r, s * along + 2 * across);
    };
    const V centre = side(1), live = op(r, kLive);
    stf(w.t[s0] + I, ifBothPositive(centre, live, -side(0) / centre));
    stf(w.t[s1] + I, ifBothPositive(centre, live, -side(2) / centre));
  };
  line(even1, 1, 3, kH0, kH1);
  line(odd0, 3, 1, kV0, kV1);
}

// Pass 2 on coarse row J: a fine node in a coarse cell (fine (2I + 1, 2J + 1): `odd1`) takes
// the stencil-weighted mean of its already interpolated neighbours: the corners are coincident
// nodes of C, C + 1, C + cs, C + cs + 1, the sides edge nodes.
template <bool kNine, class V>
[[gnu::always_inline]] inline void cellWeights(const OpRow& odd1, const TransferRow& w,
                                               std::ptrdiff_t cs, std::ptrdiff_t I) {
  auto a = [&](int k) __attribute__((always_inline)) {
    return !kNine && isCorner(k) ? V{} : ld<V>(odd1.k[k] + I);
  };
  auto t = [&](int slot, std::ptrdiff_t d) __attribute__((always_inline)) {
    return ldf<V>(w.t[slot] + I + d);
  };
  const V centre = a(4), live = a(kLive);
  auto weight = [&](V d) __attribute__((always_inline)) {
    return ifBothPositive(centre, live, -d / centre);
  };
  const V d00 = a(0) * t(kCoincident, 0) + a(1) * t(kH0, 0) + a(3) * t(kV0, 0);
  const V d10 = a(2) * t(kCoincident, 1) + a(1) * t(kH1, 0) + a(5) * t(kV0, 1);
  const V d01 = a(6) * t(kCoincident, cs) + a(7) * t(kH0, cs) + a(3) * t(kV1, 0);
  const V d11 = a(8) * t(kCoincident, cs + 1) + a(7) * t(kH1, cs) + a(5) * t(kV1, 1);
  stf(w.t[kD00] + I, weight(d00));
  stf(w.t[kD10] + I, weight(d10));
  stf(w.t[kD01] + I, weight(d01));
  stf(w.t[kD11] + I, weight(d11));
}

template <class V>
[[gnu::always_inline]] inline void edgeRowLanes(const OpRow& even0, const OpRow& even1,
                                                const OpRow& odd0, const TransferRow& w, bool nine,
                                                int lo, int hi) {
  auto run = [&]<bool kNine>() __attribute__((always_inline)) {
    lanes<V>(
        lo, hi, [&](auto v, std::ptrdiff_t I) __attribute__((always_inline)) {
          edgeWeights<kNine, decltype(v)>(even0, even1, odd0, w, I);
        });
  };
  nine ? run.template operator()<true>() : run.template operator()<false>();
}

HBVP_SIMD_KERNEL(void, edgeRow,
                 (const OpRow& even0, const OpRow& even1, const OpRow& odd0, const TransferRow& w,
                  bool nine, int lo, int hi),
                 (even0, even1, odd0, w, nine, lo, hi))

template <class V>
[[gnu::always_inline]] inline void cellRowLanes(const OpRow& odd1, const TransferRow& w,
                                                std::ptrdiff_t cs, bool nine, int lo, int hi) {
  auto run = [&]<bool kNine>() __attribute__((always_inline)) {
    lanes<V>(
        lo, hi, [&](auto v, std::ptrdiff_t I) __attribute__((always_inline)) {
          cellWeights<kNine, decltype(v)>(odd1, w, cs, I);
        });
  };
  nine ? run.template operator()<true>() : run.template operator()<false>();
}

HBVP_SIMD_KERNEL(void, cellRow,
                 (const OpRow& odd1, const TransferRow& w, std::ptrdiff_t cs, bool nine, int lo,
                  int hi),
                 (odd1, w, cs, nine, lo, hi))

// The keys of (A P)(f, .) that can be non-zero at a fine node of parity (PX, PY), as bits:
// the others are neither stored nor read (their products with R would add +0, which leaves a
// sum unchanged, as no sum here is -0).
constexpr unsigned usedKeys(int PX, int PY, bool nine) {
  unsigned m = 0;
  for (int k = 0; k < 9; ++k) {
    if (!nine && isCorner(k)) continue;
    const int gx = PX + kDx(k), gy = PY + kDy(k);
    const int key = ((gy >> 1) + 1) * 4 + ((gx >> 1) + 1);
    m |= 1u << key;
    if (gx & 1) m |= 1u << (key + 1);
    if (gy & 1) m |= 1u << (key + 4);
    if ((gx & 1) && (gy & 1)) m |= 1u << (key + 5);
  }
  return m;
}

// A P on fine row y, at the fine nodes of column parity PX (index I: fine 2I + PX) and row
// parity PY = y & 1. (A P)(f, D) is non-zero only for coarse D within two of f's owner
// (fx >> 1, fy >> 1): 16 keys, D - owner + 1 in {0..3}^2. Neighbour k of f lies at owner
// offset ((PX + dx) >> 1, (PY + dy) >> 1) with parity ((PX + dx) & 1, (PY + dy) & 1), so its
// prolongation slots and their keys are constants. `p`: the prolongation planes at f's owner
// row; kNine: the fine operator has corner couplings (a Galerkin level).
template <int PX, int PY, bool kNine, class V>
[[gnu::always_inline]] inline void apNodes(const OpRow& a, const float* const* p, std::ptrdiff_t cs,
                                           double* const* out, std::ptrdiff_t I) {
  // Key by key, each summing its terms in slot order: one accumulator live at a time (16 of
  // them spilled on AVX2, where a vector of 8 doubles takes 2 of its 16 registers).
  unroll<16>([&](auto key) __attribute__((always_inline)) {
    constexpr int K = decltype(key)::value;
    if constexpr ((usedKeys(PX, PY, kNine) >> K) & 1u) {
      V acc{};
      unroll<9>([&](auto slot) __attribute__((always_inline)) {
        constexpr int k = decltype(slot)::value;
        if constexpr (kNine || !isCorner(k)) {
          constexpr int gx = PX + kDx(k), gy = PY + kDy(k);
          constexpr int ox = gx >> 1, oy = gy >> 1;  // owner offset, -1..1
          constexpr int base = (oy + 1) * 4 + (ox + 1);
          // The prolongation slot of neighbour k towards key K, if any.
          constexpr int s = (gx & 1) == 0 && (gy & 1) == 0 ? (K == base ? kCoincident : -1)
                            : (gy & 1) == 0                ? (K == base       ? kH0
                                                              : K == base + 1 ? kH1
                                                                              : -1)
                            : (gx & 1) == 0                ? (K == base       ? kV0
                                                              : K == base + 4 ? kV1
                                                                              : -1)
                                                           : (K == base       ? kD00
                                                              : K == base + 1 ? kD10
                                                              : K == base + 4 ? kD01
                                                              : K == base + 5 ? kD11
                                                                              : -1);
          if constexpr (s >= 0) {
            acc += ld<V>(a.k[k] + I) * ldf<V>(p[s] + oy * cs + ox + I);
          }
        }
      });
      st(out[K] + I, acc);
    }
  });
}

template <int PX, int PY, bool kNine, class V>
[[gnu::always_inline]] inline void apRowAt(const OpRow& a, const float* const* p, std::ptrdiff_t cs,
                                           double* const* out, int lo, int hi) {
  lanes<V>(
      lo, hi, [&](auto v, std::ptrdiff_t I) __attribute__((always_inline)) {
        apNodes<PX, PY, kNine, decltype(v)>(a, p, cs, out, I);
      });
}

// Both column parities of fine row y: odd ones over [lo - 1, hi], even ones over [lo, hi]
// (coarse columns lo..hi read fine columns 2 lo - 1 .. 2 hi + 1).
template <class V>
[[gnu::always_inline]] inline void apRowLanes(const OpRow& even, const OpRow& odd,
                                              const float* const* p, std::ptrdiff_t cs,
                                              double* const* out_even, double* const* out_odd,
                                              int y, bool nine, int lo, int hi) {
  auto run = [&]<bool kNine>() __attribute__((always_inline)) {
    if (y & 1) {
      apRowAt<0, 1, kNine, V>(even, p, cs, out_even, lo, hi);
      apRowAt<1, 1, kNine, V>(odd, p, cs, out_odd, lo - 1, hi);
    } else {
      apRowAt<0, 0, kNine, V>(even, p, cs, out_even, lo, hi);
      apRowAt<1, 0, kNine, V>(odd, p, cs, out_odd, lo - 1, hi);
    }
  };
  nine ? run.template operator()<true>() : run.template operator()<false>();
}

HBVP_SIMD_KERNEL(void, apRow,
                 (const OpRow& even, const OpRow& odd, const float* const* p, std::ptrdiff_t cs,
                  double* const* out_even, double* const* out_odd, int y, bool nine, int lo,
                  int hi),
                 (even, odd, p, cs, out_even, out_odd, y, nine, lo, hi))

// A_c(C, C + e) = sum over the 9 fine nodes f = 2C + (a, b) of R(C, f) (A P)(f, C + e). f's
// A P row: fine row 2J + b, column parity of 2I + a at index I - 1 (a = -1) or I, with key
// e + 1 + (C - owner(f)). A row whose centre does not dominate 1e-6 of its sum is dead, and
// so is one whose centre is below kLiveCentre (the coefficients are stored as float).
constexpr double kLiveCentre = 1e-30;
struct RapArgs {
  const float* rt[kTransfer];  // restriction planes at coarse row J
  const double* ap[3][2][16];  // A P of fine rows 2J - 1 .. 2J + 1, parity, key
  float* a[9];                 // coefficient planes at coarse row J
  double* dinv;                // at coarse row J
  std::ptrdiff_t cs;
};

template <bool kNine, class V>
[[gnu::always_inline]] inline void rapNodes(const RapArgs& g, std::ptrdiff_t I) {
  const std::ptrdiff_t cs = g.cs;
  auto r = [&](int slot, std::ptrdiff_t d) __attribute__((always_inline)) {
    return ldf<V>(g.rt[slot] + I + d);
  };
  // Restriction weight of fine 2C + (a, b), index (b + 1) * 3 + (a + 1).
  const V rw[9] = {r(kD11, -cs - 1), r(kV1, -cs), r(kD01, -cs), r(kH1, -1), r(kCoincident, 0),
                   r(kH0, 0),        r(kD10, -1), r(kV0, 0),    r(kD00, 0)};
  // Output by output, each summing over the fine nodes in (b, a) order.
  V acc[9];
  unroll<9>([&](auto e) __attribute__((always_inline)) {
    constexpr int ey = decltype(e)::value / 3, ex = decltype(e)::value % 3;
    V sum{};
    unroll<3>([&](auto bb) __attribute__((always_inline)) {
      constexpr int b = decltype(bb)::value - 1;
      constexpr int sy = b < 0 ? 2 : 1;
      unroll<3>([&](auto aa) __attribute__((always_inline)) {
        constexpr int a = decltype(aa)::value - 1;
        constexpr int sx = a < 0 ? 2 : 1;
        constexpr int parity = a == 0 ? 0 : 1;
        constexpr int key = (ey + sy - 1) * 4 + (ex + sx - 1);
        if constexpr ((usedKeys(parity, b != 0, kNine) >> key) & 1u) {
          sum += rw[(b + 1) * 3 + (a + 1)] * ld<V>(g.ap[b + 1][parity][key] + I + (a < 0 ? -1 : 0));
        }
      });
    });
    acc[decltype(e)::value] = sum;
  });
  V sum = V{} + 0.0;
  for (const V& v : acc) sum += magnitude(v);
  // Dead too where the centre is below kLiveCentre: such a row's coefficients are float
  // subnormals or 0, and 1 / centre would reach 1e44 or infinity.
  const V relative = 1e-6 * sum;
  const V bound = relative < kLiveCentre ? V{} + kLiveCentre : relative;
  for (int k = 0; k < 9; ++k) stf(g.a[k] + I, ifGreater(acc[4], bound, acc[k]));
  st(g.dinv + I, ifGreater(acc[4], bound, 1.0 / roundToFloat(acc[4])));
}

template <class V>
[[gnu::always_inline]] inline void rapRowLanes(const RapArgs& g, bool nine, int lo, int hi) {
  auto run = [&]<bool kNine>() __attribute__((always_inline)) {
    lanes<V>(
        lo, hi, [&](auto v, std::ptrdiff_t I) __attribute__((always_inline)) {
          rapNodes<kNine, decltype(v)>(g, I);
        });
  };
  nine ? run.template operator()<true>() : run.template operator()<false>();
}

HBVP_SIMD_KERNEL(void, rapRow, (const RapArgs& g, bool nine, int lo, int hi), (g, nine, lo, hi))

// Dead nodes keep a zero correction: on coarse row J, columns lo..hi, drop every coupling
// into one. Plane by plane, so that it runs on vectors (as a scalar loop over nodes and
// slots it was 15% of the first coarsening).
template <class V>
[[gnu::always_inline]] inline void dropDeadCouplingsLanes(GalerkinLevel& G, int J, int lo, int hi) {
  const std::size_t n = G.padded();
  const std::ptrdiff_t row = J * G.stride;
  for (int k = 0; k < 9; ++k) {
    if (k == 4) continue;
    float* a = G.a.data() + static_cast<std::size_t>(k) * n + row;
    const double* d = G.dinv.data() + row + kDx(k) + kDy(k) * G.stride;
    for (std::ptrdiff_t I = lo; I <= hi; ++I) a[I] = d[I] == 0.0 ? 0.0f : a[I];
  }
}

HBVP_SIMD_KERNEL(void, dropDeadCouplings, (GalerkinLevel & G, int J, int lo, int hi),
                 (G, J, lo, hi))

// P, R and A_c = R A P into G's own buffers (a hierarchy rebuilt for a map of the same size
// reuses them). `box`: only the coarse nodes in it are recomputed (GalerkinHierarchy::update);
// null: all of them.
//
// The interpolation is operator-dependent (Dendy's black-box multigrid): a fine node on a
// coarse line takes the weights of its stencil collapsed onto that line, a fine node in a
// coarse cell the stencil-weighted mean of its already interpolated neighbours. Near a wall
// the weights sum to less than 1, which is the absorption the coarse grid could not see. P
// from the rows of A, R from the same construction on those of A^T (the operator is
// non-symmetric for eps > 0).
//
// One pass over the fine rows, each gathered once (it was twice, for P and for A P; the two
// gathers were a quarter of the first coarsening): step J gathers fine rows 2J and 2J + 1, takes
// the edge weights of coarse row J and the cell weights of row J - 1 (they read the edge weights of
// row J), and then A P and A_c of coarse row J - 1, whose fine rows 2J - 3 .. 2J - 1 read P up to
// the edge weights of row J and the cell weights of row J - 1.
//
// With `fit` (a whole symmetric level), each row of P is fitted to that field as soon as it is
// built (galerkin_fit.cpp): the edge weights of row J before the cell weights of row J - 1,
// which are built from them, and both before A P reads them.
template <class FineLevel>
void coarsen(const FineLevel& F, GalerkinLevel& G, GalerkinScratch& scratch, const CoarseBox* box,
             const FitField* fit) {
  const bool whole = box == nullptr;
  if (whole) {
    G.w = F.w() / 2;
    G.h = F.h() / 2;
    G.stride = G.w + 2;
    G.symmetric = F.symmetric();
  }
  const std::size_t n = G.padded();
  const std::ptrdiff_t cs = G.stride;
  // A box update (GalerkinHierarchy::update) is for the same stencil: the same symmetry.
  const int transfers = G.symmetric ? 1 : 2;  // p, and rt unless R = P^T
  if (whole) {
    sizeWithZeroGhosts(G.p, G, kTransfer);  // written below on nodes 0..w, 0..h
    if (G.symmetric) {
      G.rt.clear();  // a level reused from a non-symmetric problem keeps only the capacity
    } else {
      sizeWithZeroGhosts(G.rt, G, kTransfer);
    }
    sizeWithZeroGhosts(G.a, G, 9);  // rapRow writes every interior node
    sizeWithZeroGhosts(G.dinv, G);
    for (UninitialisedLevelArray<double>* v : {&G.u, &G.f, &G.r}) sizeWithZeroGhosts(*v, G);
  }
  const CoarseBox all{0, 0, G.w + 1, G.h + 1};
  const CoarseBox& B = whole ? all : *box;
  // The transfer weights recomputed: the box's nodes from row and column 0.
  const int PI0 = std::max(B.x0, 0), PI1 = std::min(B.x1, G.w);
  const int PJ0 = std::max(B.y0, 0), PJ1 = std::min(B.y1, G.h);
  // The rows of A_c recomputed: the box's interior nodes. Each is written in full below.
  const int I0 = std::max(B.x0, 1), I1 = std::min(B.x1, G.w);
  const int J0 = std::max(B.y0, 1), J1 = std::min(B.y1, G.h);
  if (PI0 > PI1 || PJ0 > PJ1) return;
  const bool rap = I0 <= I1 && J0 <= J1;
  if (!whole || !G.symmetric) fit = nullptr;
  // Gathered: what both need (A P of coarse column I reads fine column 2I - 1, and of coarse
  // row J0 fine row 2 J0 - 1).
  const int lo = rap ? I0 - 1 : PI0, hi = PI1;
  const int first = rap ? J0 - 1 : PJ0;
  // For steps J and J - 1, A and A^T: four parity rows each, (2J, even), (2J, odd),
  // (2J + 1, even), (2J + 1, odd). A ring of 3 fine rows of A P (coarse row J reads fine rows
  // 2J - 1 .. 2J + 1), each 2 parities x 16 keys.
  const std::size_t len = rowLength(cs);
  scratch.ops.resize(2 * 2 * 4 * kRowPlanes * len);
  scratch.ap.resize(3 * 2 * 16 * len);
  auto row = [&](int J, int t, int r) {
    OpRow o;
    double* base = scratch.ops.data() +
                   static_cast<std::size_t>((((J & 1) * 2 + t) * 4 + r) * kRowPlanes) * len;
    for (int k = 0; k < kRowPlanes; ++k) o.k[k] = base + static_cast<std::size_t>(k) * len;
    return o;
  };
  auto apPlanes = [&](int y, int par, auto* out) {
    double* base = scratch.ap.data() + static_cast<std::size_t>(((y % 3) * 2 + par) * 16) * len;
    for (int key = 0; key < 16; ++key) out[key] = base + static_cast<std::size_t>(key) * len;
  };
  auto fillRow = [&](int y) {
    const float* p[kTransfer];
    for (int k = 0; k < kTransfer; ++k) {
      p[k] = G.p.data() + static_cast<std::size_t>(k) * n + (y >> 1) * cs;
    }
    double* out[2][16];
    apPlanes(y, 0, out[0]);
    apPlanes(y, 1, out[1]);
    apRow(row(y >> 1, 0, (y & 1) * 2), row(y >> 1, 0, (y & 1) * 2 + 1), p, cs, out[0], out[1], y,
          FineLevel::kNine, I0, I1);
  };
  RapArgs g;
  g.cs = cs;
  auto rapAt = [&](int J) {
    const std::ptrdiff_t at = J * cs;
    for (int k = 0; k < kTransfer; ++k) {
      g.rt[k] = G.restriction().data() + static_cast<std::size_t>(k) * n + at;
    }
    for (int k = 0; k < 9; ++k) g.a[k] = G.a.data() + static_cast<std::size_t>(k) * n + at;
    g.dinv = G.dinv.data() + at;
    for (int b = 0; b < 3; ++b) {
      for (int par = 0; par < 2; ++par) apPlanes(2 * J - 1 + b, par, g.ap[b][par]);
    }
    rapRow(g, FineLevel::kNine, I0, I1);
  };
  UninitialisedLevelArray<float>* out[2] = {&G.p, &G.rt};
  for (int J = first; J <= PJ1 + 1; ++J) {
    if (J <= PJ1) {
      for (int r = 0; r < 4; ++r) {
        const OpRow at = row(J, 1, r);
        F.gather(2 * J + (r >> 1), r & 1, lo, hi, row(J, 0, r), transfers == 2 ? &at : nullptr);
      }
    }
    if (J >= PJ0 && J <= PJ1) {
      for (int t = 0; t < transfers; ++t) {
        edgeRow(row(J, t, 0), row(J, t, 1), row(J, t, 2), TransferRow(*out[t], n, J * cs),
                FineLevel::kNine, PI0, PI1);
      }
      if (fit != nullptr) fitEdgeWeights(G.p, G, *fit, J, PI0, PI1);
    }
    if (J > PJ0) {
      for (int t = 0; t < transfers; ++t) {
        cellRow(row(J - 1, t, 3), TransferRow(*out[t], n, (J - 1) * cs), cs, FineLevel::kNine, PI0,
                PI1);
      }
      if (fit != nullptr) fitCellWeights(G.p, G, *fit, J - 1, PI0, PI1);
    }
    if (!rap) continue;
    if (J == J0) fillRow(2 * J0 - 1);
    if (J - 1 >= J0 && J - 1 <= J1) {
      fillRow(2 * J - 2);
      fillRow(2 * J - 1);
      rapAt(J - 1);
      // Row J - 2 reads dinv on rows J - 3 .. J - 1, now all final: dropped while its rows
      // are still in cache (a pass of its own after the loop was 3% of willow_garage's solve).
      if (J - 2 >= J0) dropDeadCouplings(G, J - 2, I0, I1);
    }
  }
  if (!rap) return;
  dropDeadCouplings(G, J1, I0, I1);
  if (whole) G.live.clear();
  liveColumns(G.dinv.data(), cs, G.w, G.h, J0, J1, G.live);
}

}  // namespace

void coarsenQLevel(const QLevel& fine, GalerkinLevel& coarse, GalerkinScratch& scratch,
                   const CoarseBox* box, const FitField* fit) {
  coarsen(Fine<QLevel, false>{fine}, coarse, scratch, box, fit);
}

void coarsenGalerkin(const GalerkinLevel& fine, GalerkinLevel& coarse, GalerkinScratch& scratch,
                     const CoarseBox* box, const FitField* fit) {
  coarsen(Fine<GalerkinLevel, true>{fine}, coarse, scratch, box, fit);
}

GalerkinLevel coarsenQLevel(const QLevel& fine) {
  GalerkinLevel G;
  GalerkinScratch scratch;
  coarsenQLevel(fine, G, scratch, nullptr);
  return G;
}

GalerkinLevel coarsenGalerkin(const GalerkinLevel& fine) {
  GalerkinLevel G;
  GalerkinScratch scratch;
  coarsenGalerkin(fine, G, scratch, nullptr);
  return G;
}

}  // namespace hbvp::detail
