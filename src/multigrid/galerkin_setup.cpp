// Setup of the Galerkin coarse levels (galerkin.hpp): operator-dependent interpolation and the
// coarse operators R A P, node by node. Runs once per solve. The shortcut for open nodes is in
// galerkin_open.cpp, the coarsest level's banded LU in banded_lu.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "multigrid/galerkin.hpp"

namespace hbvp::detail {
namespace {

// A fine level seen through two callables: op(i, k) is the coupling of live node i to its
// neighbour in slot k (0 whenever that neighbour is fixed, dead or a ghost), live(i) whether
// node i is an unknown.
template <class Op, class Live>
struct FineView {
  int w, h;
  std::ptrdiff_t s;
  Op op;
  Live live;
  bool inside(int x, int y) const { return x >= 1 && x <= w && y >= 1 && y <= h; }
  std::ptrdiff_t at(int x, int y) const { return static_cast<std::ptrdiff_t>(y) * s + x; }
  std::ptrdiff_t off(int k) const { return kDx(k) + kDy(k) * s; }
};

// Weights of fine node (x, y), which lies between two coarse nodes on a coarse line, towards
// them: its stencil collapsed onto the line. Slot s * along + t * across is the t-th coupling
// of side s (0: towards w0, 1: on the line, 2: towards w1); along = 1, across = 3 for a
// coarse row, the other way round for a column.
template <class View>
void lineWeights(const View& F, int x, int y, int along, int across, float& w0, float& w1) {
  if (!F.inside(x, y) || !F.live(F.at(x, y))) return;
  const std::ptrdiff_t f = F.at(x, y);
  auto side = [&](int s) {
    return F.op(f, s * along) + F.op(f, s * along + across) + F.op(f, s * along + 2 * across);
  };
  const double centre = side(1);
  if (centre > 0.0) {
    w0 = static_cast<float>(-side(0) / centre);
    w1 = static_cast<float>(-side(2) / centre);
  }
}

// The kTransfer slots of one coarse node in the slot planes of a transfer vector.
template <class T>  // float or const float
struct TransferRef {
  T* at;              // slot 0 of the node
  std::size_t plane;  // floats per slot plane
  T& operator[](int slot) const { return at[static_cast<std::size_t>(slot) * plane]; }
};

// Operator-dependent interpolation (Dendy's black-box multigrid): a fine node on a coarse
// line takes the weights of its stencil collapsed onto that line, a fine node in a coarse
// cell the stencil-weighted mean of its already interpolated neighbours. Near a wall the
// weights sum to less than 1, which is the absorption the coarse grid could not see.
template <class View>
void interpolation(const View& F, int cw, int ch, std::ptrdiff_t cs, const CoarseBox& box,
                   bool whole, LevelArray<float>& p, const std::uint8_t* open,
                   const std::array<float, kTransfer>& open_p) {
  // Pass 1 writes the coincident and edge slots, pass 2 the centre slots from them.
  const int I0 = std::max(box.x0, 0), I1 = std::min(box.x1, cw);
  const int J0 = std::max(box.y0, 0), J1 = std::min(box.y1, ch);
  const std::size_t plane = static_cast<std::size_t>(cs) * static_cast<std::size_t>(ch + 2);
  if (whole) p.assign(static_cast<std::size_t>(kTransfer) * plane, 0.0f);
  auto slot = [&](std::ptrdiff_t C) { return TransferRef<float>{p.data() + C, plane}; };
  for (int J = J0; J <= J1; ++J) {
    for (int I = I0; I <= I1; ++I) {
      const TransferRef<float> w = slot(J * cs + I);
      if (open != nullptr && open[J * cs + I]) {
        for (int k = 0; k < kTransfer; ++k) w[k] = open_p[static_cast<std::size_t>(k)];
        continue;
      }
      if (!whole) {
        for (int k = 0; k < kTransfer; ++k) w[k] = 0.0f;
      }
      const int X = 2 * I, Y = 2 * J;
      if (F.inside(X, Y) && F.live(F.at(X, Y))) w[kCoincident] = 1.0f;
      lineWeights(F, X + 1, Y, 1, 3, w[kH0], w[kH1]);  // on coarse row J
      lineWeights(F, X, Y + 1, 3, 1, w[kV0], w[kV1]);  // on coarse column I
    }
  }
  for (int J = J0; J <= J1; ++J) {
    for (int I = I0; I <= I1; ++I) {
      const std::ptrdiff_t C = J * cs + I;
      const int X = 2 * I + 1, Y = 2 * J + 1;
      if (open != nullptr && open[C]) continue;  // all slots written in pass 1
      if (!F.inside(X, Y) || !F.live(F.at(X, Y))) continue;
      const std::ptrdiff_t f = F.at(X, Y);
      const double centre = F.op(f, 4);
      if (!(centre > 0.0)) continue;
      const TransferRef<float> c = slot(C);
      const TransferRef<float> e = slot(C + 1);
      const TransferRef<float> n = slot(C + cs);
      const TransferRef<float> ne = slot(C + cs + 1);
      // Neighbours of the cell-centre node: corners are coincident nodes, sides are edges.
      const double d00 = F.op(f, 0) * c[kCoincident] + F.op(f, 1) * c[kH0] + F.op(f, 3) * c[kV0];
      const double d10 = F.op(f, 2) * e[kCoincident] + F.op(f, 1) * c[kH1] + F.op(f, 5) * e[kV0];
      const double d01 = F.op(f, 6) * n[kCoincident] + F.op(f, 7) * n[kH0] + F.op(f, 3) * c[kV1];
      const double d11 = F.op(f, 8) * ne[kCoincident] + F.op(f, 7) * n[kH1] + F.op(f, 5) * e[kV1];
      const TransferRef<float> w = slot(C);
      w[kD00] = static_cast<float>(-d00 / centre);
      w[kD10] = static_cast<float>(-d10 / centre);
      w[kD01] = static_cast<float>(-d01 / centre);
      w[kD11] = static_cast<float>(-d11 / centre);
    }
  }
}

// Prolongation of fine node g = (gx, gy) as a 2 x 2 block of weights towards the coarse nodes
// owner(g) + (dx, dy), owner(g) = (gx >> 1, gy >> 1), dx, dy in {0, 1}, index dy * 2 + dx; 0
// where g's parity has no such target. A fixed shape keeps the R A P loops free of branches.
using PBlock = std::array<float, 4>;
inline PBlock pblock(const float* p, std::size_t plane, std::ptrdiff_t cs, int gx, int gy) {
  const TransferRef<const float> o{p + (gy >> 1) * cs + (gx >> 1), plane};
  switch ((gx & 1) + 2 * (gy & 1)) {
    case 0:
      return {o[kCoincident], 0.0f, 0.0f, 0.0f};
    case 1:
      return {o[kH0], o[kH1], 0.0f, 0.0f};
    case 2:
      return {o[kV0], 0.0f, o[kV1], 0.0f};
    default:
      return {o[kD00], o[kD10], o[kD01], o[kD11]};
  }
}

// The 9 restriction weights from fine nodes 2C + (a, b) to coarse node C, index
// (b + 1) * 3 + (a + 1), a, b in {-1, 0, 1}.
inline void restrictionWeights(const float* rt, std::size_t plane, std::ptrdiff_t C,
                               std::ptrdiff_t cs, double r[9]) {
  auto at = [&](std::ptrdiff_t o, int s) {
    return static_cast<double>(
        rt[static_cast<std::size_t>(s) * plane + static_cast<std::size_t>(o)]);
  };
  r[0] = at(C - cs - 1, kD11);
  r[1] = at(C - cs, kV1);
  r[2] = at(C - cs, kD01);
  r[3] = at(C - 1, kH1);
  r[4] = at(C, kCoincident);
  r[5] = at(C, kH0);
  r[6] = at(C - 1, kD10);
  r[7] = at(C, kV0);
  r[8] = at(C, kD00);
}

// Calls f(std::integral_constant<int, k>) for k = 0..8: the stencil slot is a compile-time
// constant in the body, so View::op's switch folds away.
template <class F>
inline void forEachSlot(F&& f) {
  [&]<int... K>(std::integer_sequence<int, K...>) {
    (f(std::integral_constant<int, K>{}), ...);
  }
  (std::make_integer_sequence<int, 9>{});
}

// Into G's own buffers (a hierarchy rebuilt for a map of the same size reuses them). `box`:
// only the coarse nodes in it are recomputed (GalerkinHierarchy::update); null: all of them.
// `open`: flags of the coarse nodes that take the values `ov` (null: none).
template <class View>
void coarsen(const View& F, GalerkinLevel& G, GalerkinScratch& scratch, const CoarseBox* box,
             const std::uint8_t* open, const GalerkinScratch::OpenValues* ov) {
  const bool whole = box == nullptr;
  if (whole) {
    G.w = F.w / 2;
    G.h = F.h / 2;
    G.stride = G.w + 2;
  }
  const std::size_t n = G.padded();
  const std::ptrdiff_t cs = G.stride;
  const CoarseBox all{0, 0, G.w + 1, G.h + 1};
  const CoarseBox& B = whole ? all : *box;
  static const GalerkinScratch::OpenValues kNone;
  const GalerkinScratch::OpenValues& values = ov != nullptr ? *ov : kNone;
  interpolation(F, G.w, G.h, cs, B, whole, G.p, open, values.p);
  // R from the same construction on A^T: a^T(i, k) = a(i + off_k, 8 - k).
  auto opT = [&F](std::ptrdiff_t i, int k) {
    if (k == 4) return F.op(i, 4);
    const std::ptrdiff_t j = i + F.off(k);
    return F.live(j) ? F.op(j, 8 - k) : 0.0;
  };
  const FineView<decltype(opT), decltype(F.live)> FT{F.w, F.h, F.s, opT, F.live};
  interpolation(FT, G.w, G.h, cs, B, whole, G.rt, open, values.rt);

  // The rows of A_c recomputed: the box's interior nodes.
  const int I0 = std::max(B.x0, 1), I1 = std::min(B.x1, G.w);
  const int J0 = std::max(B.y0, 1), J1 = std::min(B.y1, G.h);
  if (whole) {
    G.a.assign(9 * n, 0.0f);
    G.dinv.assign(n, 0.0);
    for (LevelArray<double>* v : {&G.u, &G.f, &G.r}) v->assign(n, 0.0);
  } else {
    for (int J = J0; J <= J1; ++J) {
      for (int I = I0; I <= I1; ++I) {
        const std::size_t C = G.at(I, J);
        for (int k = 0; k < 9; ++k) G.coef(k, C) = 0.0f;
        G.dinv[C] = 0.0;
      }
    }
  }
  if (I0 > I1 || J0 > J1) return;
  // A_c = R (A P), one fine row of A P at a time. (A P)(f, D) is non-zero only for D within
  // two coarse nodes of f's owner (fx >> 1, fy >> 1): a row holds 16 values per fine node,
  // keyed by D - owner(f) + 1 in {0..3}^2. Coarse row J reads fine rows 2J - 1 .. 2J + 1 of
  // A P, and fine row fy of A P the prolongation blocks of rows fy - 1 .. fy + 1: two rings
  // of 3 rows.
  constexpr int kKeys = 16;
  const std::size_t row_len = static_cast<std::size_t>(kKeys) * static_cast<std::size_t>(F.s);
  scratch.ap.resize(3 * row_len);  // every row is filled before it is read
  scratch.pblocks.resize(3 * static_cast<std::size_t>(F.s));
  PBlock* pring = scratch.pblocks.data();
  auto apRow = [&](int fy) {
    return scratch.ap.data() + static_cast<std::size_t>(fy % 3) * row_len;
  };
  auto pRow = [&](int gy) { return pring + static_cast<std::size_t>(gy % 3) * F.s; };
  // Fine columns of A P that coarse columns I0..I1 read, and the prolongation blocks they use.
  const int fx0 = 2 * I0 - 1, fx1 = std::min(2 * I1 + 1, F.w + 1);
  auto fillP = [&](int gy) {
    PBlock* row = pRow(gy);
    for (int gx = fx0 - 1; gx <= std::min(fx1 + 1, F.w + 1); ++gx) {
      row[gx] = pblock(G.p.data(), G.padded(), cs, gx, gy);
    }
  };
  // Fine node (fx, fy) of parity (PX, PY): the owner offsets of its neighbours are constants,
  // so its 16 values accumulate in registers rather than through memory (with the scratch
  // kept between rebuilds: a 513^2 hierarchy's setup went from 20.4 to 17.4 ms).
  auto node = [&]<int PX, int PY>(int fx, int fy, const PBlock* const* prow, double* out) {
    const std::ptrdiff_t f = F.at(fx, fy);
    double acc[kKeys] = {};
    forEachSlot([&](auto slot) {
      constexpr int k = decltype(slot)::value;
      const double c = F.op(f, k);
      if (c == 0.0) return;  // folds away for the 5-point fine operator's corners
      constexpr int ox = ((PX + kDx(k)) >> 1) + 1, oy = ((PY + kDy(k)) >> 1) + 1;
      const PBlock& b = prow[kDy(k) + 1][fx + kDx(k)];
      acc[oy * 4 + ox] += c * b[0];
      acc[oy * 4 + ox + 1] += c * b[1];
      acc[(oy + 1) * 4 + ox] += c * b[2];
      acc[(oy + 1) * 4 + ox + 1] += c * b[3];
    });
    std::copy(acc, acc + kKeys, out);
  };
  auto fillRow = [&](int fy) {
    double* row = apRow(fy);
    if (fy < 1 || fy > F.h) {
      std::fill(row + kKeys * fx0, row + kKeys * (fx1 + 1), 0.0);
      return;
    }
    const PBlock* prow[3] = {pRow(fy - 1), pRow(fy), pRow(fy + 1)};
    // Fine node (fx, fy) feeds coarse nodes (fx >> 1 .. (fx + 1) >> 1, the same in y); open
    // ones do not read it.
    auto unread = [&](int fx) {
      if (open == nullptr) return false;
      for (int J = fy >> 1; J <= (fy + 1) >> 1; ++J) {
        for (int I = fx >> 1; I <= (fx + 1) >> 1; ++I) {
          if (!open[J * cs + I]) return false;
        }
      }
      return true;
    };
    for (int fx = fx0; fx <= fx1; ++fx) {
      double* out = row + kKeys * fx;
      if (unread(fx)) continue;
      if (fx < 1 || fx > F.w || !F.live(F.at(fx, fy))) {
        std::fill(out, out + kKeys, 0.0);
        continue;
      }
      if (fy & 1) {
        (fx & 1) ? node.template operator()<1, 1>(fx, fy, prow, out)
                 : node.template operator()<0, 1>(fx, fy, prow, out);
      } else {
        (fx & 1) ? node.template operator()<1, 0>(fx, fy, prow, out)
                 : node.template operator()<0, 0>(fx, fy, prow, out);
      }
    }
  };
  fillP(2 * J0 - 2);
  fillP(2 * J0 - 1);
  fillP(2 * J0);
  fillRow(2 * J0 - 1);
  for (int J = J0; J <= J1; ++J) {
    for (int fy = 2 * J; fy <= 2 * J + 1; ++fy) {
      fillP(fy + 1);  // rows fy - 1 .. fy + 1 are in the ring
      fillRow(fy);
    }
    for (int I = I0; I <= I1; ++I) {
      const std::ptrdiff_t C = J * cs + I;
      if (open != nullptr && open[C]) {
        const auto c = static_cast<std::size_t>(C);
        for (int k = 0; k < 9; ++k) G.coef(k, c) = values.a[static_cast<std::size_t>(k)];
        G.dinv[c] = values.dinv;
        continue;
      }
      double r[9];
      restrictionWeights(G.rt.data(), G.padded(), C, cs, r);
      double acc[9] = {};
      for (int b = -1; b <= 1; ++b) {
        const double* row = apRow(2 * J + b);
        // owner(2J - 1) = J - 1, owner(2J) = owner(2J + 1) = J: the key of coarse offset e
        // from C is e + 1 + (C - owner(f)).
        const int sy = b < 0 ? 2 : 1;
        for (int a = -1; a <= 1; ++a) {
          const double w = r[(b + 1) * 3 + (a + 1)];
          const double* ap = row + kKeys * (2 * I + a);
          const int sx = a < 0 ? 2 : 1;
          for (int ey = 0; ey < 3; ++ey) {
            for (int ex = 0; ex < 3; ++ex) {
              acc[ey * 3 + ex] += w * ap[(ey + sy - 1) * 4 + (ex + sx - 1)];
            }
          }
        }
      }
      double sum = 0.0;
      for (double v : acc) sum += std::abs(v);
      if (acc[4] > 1e-6 * sum) {
        const auto c = static_cast<std::size_t>(C);
        for (int k = 0; k < 9; ++k) G.coef(k, c) = static_cast<float>(acc[k]);
        G.dinv[c] = 1.0 / static_cast<double>(G.coef(4, c));
      }
    }
  }
  // Dead nodes keep a zero correction: drop every coupling into them.
  for (int J = J0; J <= J1; ++J) {
    for (int I = I0; I <= I1; ++I) {
      const std::ptrdiff_t C = J * cs + I;
      for (int k = 0; k < 9; ++k) {
        const std::ptrdiff_t D = C + kDx(k) + kDy(k) * cs;
        if (k != 4 && G.dinv[static_cast<std::size_t>(D)] == 0.0) {
          G.coef(k, static_cast<std::size_t>(C)) = 0.0f;
        }
      }
    }
  }
}

}  // namespace

void coarsenQLevelNodes(const QLevel& L, GalerkinLevel& G, GalerkinScratch& scratch,
                        const CoarseBox* box, const std::uint8_t* open,
                        const GalerkinScratch::OpenValues* ov) {
  const std::ptrdiff_t s = L.stride;
  const double* m = L.mask.data();
  auto live = [m](std::ptrdiff_t i) { return m[i] != 0.0; };
  // (I - W) on free nodes: centre 1, side k the negated weight of eq. (2) towards a free node.
  auto op = [&L, m, s](std::ptrdiff_t i, int k) -> double {
    const bool u = L.uniform;
    switch (k) {
      case 4:
        return 1.0;
      case 3:
        return -(u ? L.s.left : L.wl[i]) * m[i - 1];
      case 5:
        return -(u ? L.s.right : L.wr[i]) * m[i + 1];
      case 1:
        return -(u ? L.s.up : L.wu[i]) * m[i - s];
      case 7:
        return -(u ? L.s.down : L.wd[i]) * m[i + s];
      default:
        return 0.0;
    }
  };
  const FineView<decltype(op), decltype(live)> F{L.w, L.h, s, op, live};
  coarsen(F, G, scratch, box, open, ov);
}

void coarsenGalerkinNodes(const GalerkinLevel& L, GalerkinLevel& G, GalerkinScratch& scratch,
                          const CoarseBox* box, const std::uint8_t* open,
                          const GalerkinScratch::OpenValues* ov) {
  const double* d = L.dinv.data();
  auto live = [d](std::ptrdiff_t i) { return d[i] != 0.0; };
  auto op = [&L](std::ptrdiff_t i, int k) {
    return static_cast<double>(L.coef(k, static_cast<std::size_t>(i)));
  };
  const FineView<decltype(op), decltype(live)> F{L.w, L.h, L.stride, op, live};
  coarsen(F, G, scratch, box, open, ov);
}

}  // namespace hbvp::detail
