// Galerkin coarse levels (src/multigrid/galerkin*.cpp): operator-dependent interpolation, the
// coarse operators R A P, the banded coarsest solve, and the solver built on them. Core
// tests: no files on disk.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "galerkin_driver.hpp"
#include "hbvp/solver.hpp"
#include "multigrid/galerkin.hpp"
#include "qspace/q_level.hpp"
#include "solve_oracle.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using detail::GalerkinLevel;

// An open w x h map with a goal in its corner, and optionally a wall (a full column x = wall).
Problem openProblem(int w, int h, double eps, int wall = -1) {
  OccupancyMap map;
  map.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  for (int y = 0; y < h; ++y) {
    if (wall >= 0) map.cells(wall, y) = Occupancy::Obstacle;
  }
  map.goals = {{0, 0}};
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  return makeProblem(map, {}, po);
}

float slot(const GalerkinLevel& G, const detail::UninitialisedLevelArray<float>& t, int I, int J,
           int s) {
  return GalerkinLevel::plane(t, G.padded(), s)[G.at(I, J)];
}

// Weight of transfer t (P or R of G, TransferSlot planes) between fine node (gx, gy) and
// coarse node (X, Y), all padded: read from the slot that maps that fine node to that target,
// 0 where none does. Written from the slot table of galerkin.hpp, not from the setup's code.
double transferWeight(const GalerkinLevel& G, const detail::UninitialisedLevelArray<float>& t,
                      int gx, int gy, int X, int Y) {
  const int ox = gx >> 1, oy = gy >> 1, dx = X - ox, dy = Y - oy;
  if (dx < 0 || dx > 1 || dy < 0 || dy > 1) return 0.0;
  int s = -1;
  switch ((gx & 1) + 2 * (gy & 1)) {
    case 0:
      s = dx == 0 && dy == 0 ? detail::kCoincident : -1;
      break;
    case 1:
      s = dy == 0 ? (dx == 0 ? detail::kH0 : detail::kH1) : -1;
      break;
    case 2:
      s = dx == 0 ? (dy == 0 ? detail::kV0 : detail::kV1) : -1;
      break;
    default:
      s = dx == 0 ? (dy == 0 ? detail::kD00 : detail::kD01)
                  : (dy == 0 ? detail::kD10 : detail::kD11);
  }
  return s < 0 ? 0.0 : slot(G, t, ox, oy, s);
}

// A_c = R A P, entry by entry: for each live coarse row, the triple sum over the fine nodes
// around it, with A the fine operator I - W on free nodes (rows and columns of fixed nodes
// removed), P and R as stored. The setup computes the same sums from split rows, a vector of
// nodes at a time; this is the plain definition. Odd and even sides, eps 0 and 1.3, a uniform and
// a per-cell direction.
TEST(Galerkin, CoarseOperatorIsTheTripleProduct) {
  for (const double eps : {0.0, 1.3}) {
    for (const int w : {45, 46}) {
      for (const bool field : {false, true}) {
        SCOPED_TRACE("eps " + std::to_string(eps) + ", w " + std::to_string(w) +
                     (field ? ", per-cell direction" : ""));
        Problem pb =
            testing::problemOf(testing::randomBlockMap(w, 37, 0.15, 3, 9), eps, {0.6, 0.8});
        if (field) {
          pb.direction_field = Grid<Vec2>(pb.width(), pb.height());
          for (int y = 0; y < pb.height(); ++y) {
            for (int x = 0; x < pb.width(); ++x) {
              const double a = 0.3 * x - 0.2 * y;
              pb.direction_field(x, y) = {std::cos(a), std::sin(a)};
            }
          }
        }
        const detail::QLevel L = detail::makeFineLevel(pb);
        ASSERT_EQ(L.uniform, !field);
        const GalerkinLevel G = detail::coarsenQLevel(L);
        // (I - W)(f, g) between live fine nodes.
        auto a = [&](int fx, int fy, int gx, int gy) {
          const std::size_t f = L.at(fx, fy), g = L.at(gx, gy);
          if (L.mask[f] == 0.0 || L.mask[g] == 0.0) return 0.0;
          if (f == g) return 1.0;
          const double wl = L.uniform ? L.s.left : L.wl[f], wr = L.uniform ? L.s.right : L.wr[f];
          const double wu = L.uniform ? L.s.up : L.wu[f], wd = L.uniform ? L.s.down : L.wd[f];
          if (gy == fy && gx == fx - 1) return -wl;
          if (gy == fy && gx == fx + 1) return -wr;
          if (gx == fx && gy == fy - 1) return -wu;
          if (gx == fx && gy == fy + 1) return -wd;
          return 0.0;
        };
        auto inside = [&](int x, int y) { return x >= 1 && x <= L.w && y >= 1 && y <= L.h; };
        int rows = 0;
        for (int J = 1; J <= G.h; ++J) {
          for (int I = 1; I <= G.w; ++I) {
            const std::size_t C = G.at(I, J);
            if (G.dinv[C] == 0.0) continue;
            ++rows;
            double exact[9] = {}, scale = 0.0;
            for (int fy = 2 * J - 1; fy <= 2 * J + 1; ++fy) {
              for (int fx = 2 * I - 1; fx <= 2 * I + 1; ++fx) {
                if (!inside(fx, fy)) continue;
                const double r = transferWeight(G, G.restriction(), fx, fy, I, J);
                for (int gy = fy - 1; gy <= fy + 1; ++gy) {
                  for (int gx = fx - 1; gx <= fx + 1; ++gx) {
                    if (!inside(gx, gy)) continue;
                    const double ra = r * a(fx, fy, gx, gy);
                    for (int k = 0; k < 9; ++k) {
                      exact[k] += ra * transferWeight(G, G.p, gx, gy, I + k % 3 - 1, J + k / 3 - 1);
                    }
                  }
                }
              }
            }
            for (const double v : exact) scale += std::abs(v);
            for (int k = 0; k < 9; ++k) {
              const std::size_t D = G.at(I + k % 3 - 1, J + k / 3 - 1);
              // Couplings into dead coarse nodes are dropped on purpose (galerkin.hpp).
              const double want = k != 4 && G.dinv[D] == 0.0 ? 0.0 : exact[k];
              EXPECT_NEAR(G.coef(k, C), want, 1e-6 * scale)
                  << "node " << I << "," << J << " k " << k;
            }
            EXPECT_DOUBLE_EQ(G.dinv[C], 1.0 / static_cast<double>(G.coef(4, C)));
          }
        }
        EXPECT_GT(rows, G.w * G.h / 2);
      }
    }
  }
}

// In the open, operator-dependent interpolation of I - W (eps = 0) is bilinear interpolation.
TEST(Galerkin, InterpolationIsBilinearInTheOpen) {
  const detail::QLevel fine = detail::makeFineLevel(openProblem(33, 33, 0.0));
  const GalerkinLevel G = detail::coarsenQLevel(fine);
  ASSERT_EQ(G.w, 16);
  for (int J = 4; J <= 12; J += 4) {
    for (int I = 4; I <= 12; I += 4) {
      EXPECT_FLOAT_EQ(slot(G, G.p, I, J, detail::kCoincident), 1.0f);
      for (int s : {detail::kH0, detail::kH1, detail::kV0, detail::kV1})
        EXPECT_FLOAT_EQ(slot(G, G.p, I, J, s), 0.5f);
      for (int s : {detail::kD00, detail::kD10, detail::kD01, detail::kD11})
        EXPECT_FLOAT_EQ(slot(G, G.p, I, J, s), 0.25f);
    }
  }
}

// Next to a wall a fine node takes less of the coarse correction than bilinear would give it:
// the fine node at padded x = 2I + 1 beside the wall at padded x = 2I + 2 (map column 2I + 1).
TEST(Galerkin, InterpolationAbsorbsNextToAWall) {
  const int I = 8;
  const detail::QLevel fine = detail::makeFineLevel(openProblem(33, 33, 0.0, 2 * I + 1));
  const GalerkinLevel G = detail::coarsenQLevel(fine);
  const float to_west = slot(G, G.p, I, 8, detail::kH0);
  const float to_east = slot(G, G.p, I, 8, detail::kH1);
  EXPECT_FLOAT_EQ(to_east, 0.0f);  // the coarse node on the wall gets nothing
  EXPECT_GT(to_west, 0.0f);
  EXPECT_LT(to_west + to_east, 1.0f);
  // The coarse node on the wall has no fine unknown under it: dead.
  EXPECT_EQ(G.dinv[G.at(I + 1, 8)], 0.0);
  EXPECT_GT(G.dinv[G.at(I, 8)], 0.0);
}

// R A P of the 5-point I - W (eps = 0) with bilinear P and R = P^T is the classical 9-point
// Galerkin stencil of the Laplacian: [-1 -2 -1; -2 12 -2; -1 -2 -1] / 16.
TEST(Galerkin, CoarseOperatorIsTheClassicalNinePointStencil) {
  const detail::QLevel fine = detail::makeFineLevel(openProblem(33, 33, 0.0));
  const GalerkinLevel G = detail::coarsenQLevel(fine);
  const float expect[9] = {-1.f / 16, -2.f / 16, -1.f / 16, -2.f / 16, 12.f / 16,
                           -2.f / 16, -1.f / 16, -2.f / 16, -1.f / 16};
  const std::size_t C = G.at(8, 8);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(G.coef(k, C), expect[k], 1e-7) << "slot " << k;
}

// For eps = 0, R = P^T and A is symmetric, so every coarse operator is symmetric; with
// eps > 0 they are not, but every live node keeps a positive diagonal. Three levels each.
TEST(Galerkin, CoarseOperatorsSymmetricForEpsZeroAndPositiveDiagonals) {
  for (double eps : {0.0, 1.5}) {
    const detail::QLevel fine = detail::makeFineLevel(
        testing::problemOf(testing::randomBlockMap(65, 65, 0.2, 3, 1), eps, {0.8, 0.6}));
    GalerkinLevel G = detail::coarsenQLevel(fine);
    for (int level = 0; level < 3; ++level) {
      int live = 0;
      for (int J = 1; J <= G.h; ++J) {
        for (int I = 1; I <= G.w; ++I) {
          const std::size_t C = G.at(I, J);
          if (G.dinv[C] == 0.0) continue;
          ++live;
          EXPECT_GT(G.coef(4, C), 0.0f) << "eps " << eps << " level " << level;
          if (eps != 0.0) continue;
          for (int k = 0; k < 9; ++k) {
            const std::size_t D =
                C + static_cast<std::size_t>((k % 3 - 1) + (k / 3 - 1) * G.stride);
            EXPECT_NEAR(G.coef(k, C), G.coef((8 - k), D), 1e-6 * G.coef(4, C))
                << "level " << level << " at " << I << "," << J << " slot " << k;
          }
        }
      }
      EXPECT_GT(live, 0);
      G = detail::coarsenGalerkin(G);
    }
  }
}

// For eps = 0 the levels keep no restriction of their own (R = P^T, GalerkinLevel::symmetric).
// The shortcut must change nothing: the construction on A^T, forced by marking the same fine
// level non-symmetric, gives R equal to P and the same coarse operators, bit for bit, on every
// level; with eps > 0 the levels store an R that differs from P.
TEST(Galerkin, SymmetricLevelsShareTheirTransfers) {
  detail::QLevel fine = detail::makeFineLevel(
      testing::problemOf(testing::randomBlockMap(97, 81, 0.2, 3, 2), 0.0, {0.8, 0.6}));
  GalerkinLevel shared = detail::coarsenQLevel(fine);
  fine.epsilon = 1e-300;  // the weights stay 1/4: only the symmetry shortcut is off
  GalerkinLevel full = detail::coarsenQLevel(fine);
  for (int level = 0; level < 3; ++level) {
    ASSERT_TRUE(shared.symmetric);
    EXPECT_TRUE(shared.rt.empty());
    EXPECT_EQ(&shared.restriction(), &shared.p);
    ASSERT_FALSE(full.symmetric);
    EXPECT_EQ(full.rt, full.p) << "level " << level;
    EXPECT_EQ(shared.p, full.p) << "level " << level;
    EXPECT_EQ(shared.a, full.a) << "level " << level;
    EXPECT_EQ(shared.dinv, full.dinv) << "level " << level;
    shared = detail::coarsenGalerkin(shared);
    full = detail::coarsenGalerkin(full);
  }
  const detail::QLevel perturbed = detail::makeFineLevel(
      testing::problemOf(testing::randomBlockMap(97, 81, 0.2, 3, 2), 1.0, {0.8, 0.6}));
  const GalerkinLevel G = detail::coarsenQLevel(perturbed);
  EXPECT_FALSE(G.symmetric);
  EXPECT_EQ(&G.restriction(), &G.rt);
  EXPECT_NE(G.rt, G.p);
}

// The vector kernels of a Galerkin level (galerkin_smooth.cpp) against plain loops over the 9
// coefficients: one lexicographic Gauss-Seidel sweep and the residual, on levels whose rows are
// shorter and longer than one vector, for random u and f; several sweeps in one pass against
// the sweeps in turn.
TEST(Galerkin, SmoothAndResidualMatchPlainLoops) {
  for (const auto& [w, h] : {std::pair{9, 7}, std::pair{34, 18}, std::pair{70, 41}}) {
    const detail::QLevel fine = detail::makeFineLevel(
        testing::problemOf(testing::randomBlockMap(w, h, 0.15, 3, 9), 0.8, {0.6, 0.8}));
    GalerkinLevel G = detail::coarsenQLevel(fine);
    std::mt19937_64 rng(static_cast<std::uint64_t>(w));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) {
        const std::size_t C = G.at(I, J);
        const bool live = G.dinv[C] != 0.0;
        G.u[C] = live ? unit(rng) : 0.0;
        G.f[C] = live ? unit(rng) : 0.0;
      }
    }
    auto au = [&](const detail::UninitialisedLevelArray<double>& u, std::size_t C,
                  bool with_west_and_centre) {
      double sum = 0.0;
      for (int k = 0; k < 9; ++k) {
        if (!with_west_and_centre && (k == 3 || k == 4)) continue;
        const std::size_t D = C + static_cast<std::size_t>((k % 3 - 1) + (k / 3 - 1) * G.stride);
        sum += G.coef(k, C) * u[D];
      }
      return sum;
    };
    detail::galerkinResidual(G);
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) {
        const std::size_t C = G.at(I, J);
        const double want = G.dinv[C] != 0.0 ? G.f[C] - au(G.u, C, true) : 0.0;
        ASSERT_NEAR(G.r[C], want, 1e-13) << w << "x" << h << " at " << I << "," << J;
      }
    }
    detail::UninitialisedLevelArray<double> ref = G.u;
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) {
        const std::size_t C = G.at(I, J);
        const double rest = G.f[C] - au(ref, C, false);
        ref[C] = (rest - G.coef(3, C) * ref[C - 1]) * G.dinv[C];
      }
    }
    const GalerkinLevel before = G;
    detail::galerkinSmooth(G);
    double diff = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) diff = std::max(diff, std::abs(G.u[i] - ref[i]));
    EXPECT_LT(diff, 1e-13) << w << "x" << h;
    // Several sweeps in one pass (rows pipelined) equal the sweeps one after the other.
    for (const int sweeps : {2, 3, 4}) {
      GalerkinLevel one = before, fused = before;
      for (int k = 0; k < sweeps; ++k) detail::galerkinSmooth(one);
      detail::galerkinSmooth(fused, sweeps);
      EXPECT_EQ(fused.u, one.u) << w << "x" << h << ", " << sweeps << " sweeps";
    }
    // The smoothing that ends with the residual (the cycle's pre-smoothing) gives the same bits
    // as the sweeps and then the residual.
    for (const int sweeps : {0, 1, 3, 4}) {
      GalerkinLevel ref = before, fused = before;
      std::fill(fused.r.begin(), fused.r.end(), -7.0);  // every interior row is written
      detail::galerkinSmooth(ref, sweeps);
      detail::galerkinResidual(ref);
      detail::galerkinSmooth(fused, sweeps, true);
      EXPECT_EQ(fused.u, ref.u) << w << "x" << h << ", " << sweeps << " sweeps";
      for (int y = 1; y <= G.h; ++y) {
        for (int x = 1; x <= G.w; ++x) {
          ASSERT_EQ(fused.r[G.at(x, y)], ref.r[G.at(x, y)])
              << w << "x" << h << ", " << sweeps << " sweeps, at " << x << "," << y;
        }
      }
    }
  }
}

// The smoother, the residual and the restriction skip the dead nodes at the ends of each row
// (ColumnSpan): the same bits as the whole rows (a level without spans), the dead ends of u
// and r set to 0 as the whole rows leave them. A second level down reads a first level's
// spans.
TEST(Galerkin, RowsDeadEndsSkippedGiveTheSameBits) {
  for (const auto& [w, h] : {std::pair{41, 30}, std::pair{90, 57}}) {
    for (double eps : {0.0, 0.8}) {
      const detail::QLevel fine = detail::makeFineLevel(
          testing::problemOf(testing::marginMap(w, h, static_cast<std::uint64_t>(h)), eps));
      const GalerkinLevel first = detail::coarsenQLevel(fine);
      const GalerkinLevel second = detail::coarsenGalerkin(first);
      for (const GalerkinLevel* built : {&first, &second}) {
        GalerkinLevel spans = *built;
        // On the first level whole blocks of 8 are skipped; on the small second one, any node.
        const int skip = built == &first ? 8 : 0;
        int trimmed = 0;
        for (int J = 1; J <= spans.h; ++J) {
          const detail::ColumnSpan c = spans.liveIn(J);
          for (int I = 1; I <= spans.w; ++I) {
            if (I < c.lo || I > c.hi) {
              ASSERT_EQ(spans.dinv[spans.at(I, J)], 0.0) << I << "," << J;
            }
          }
          trimmed += c.lo > c.hi || c.lo > 1 + skip || c.hi < spans.w - skip;
        }
        EXPECT_GT(trimmed, spans.h / 4) << w << "x" << h << ", skip " << skip;
        std::mt19937_64 rng(static_cast<std::uint64_t>(w));
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        for (int J = 1; J <= spans.h; ++J) {
          for (int I = 1; I <= spans.w; ++I) {
            const std::size_t C = spans.at(I, J);
            // Dead nodes hold a stale correction, as after a prolongation: the smoother sets 0.
            spans.u[C] = unit(rng);
            spans.f[C] = spans.dinv[C] != 0.0 ? unit(rng) : 0.0;
          }
        }
        GalerkinLevel whole = spans;
        whole.live.clear();  // liveIn: every row in full
        std::fill(spans.r.begin(), spans.r.end(), -7.0);
        std::fill(whole.r.begin(), whole.r.end(), -7.0);
        detail::galerkinSmooth(spans, 3, true);
        detail::galerkinSmooth(whole, 3, true);
        EXPECT_EQ(spans.u, whole.u) << w << "x" << h;
        EXPECT_EQ(spans.r, whole.r) << w << "x" << h;
        detail::galerkinSmooth(spans, 1);
        detail::galerkinSmooth(whole, 1);
        detail::galerkinResidual(spans);
        detail::galerkinResidual(whole);
        EXPECT_EQ(spans.u, whole.u) << w << "x" << h;
        EXPECT_EQ(spans.r, whole.r) << w << "x" << h;
      }
      // The restriction onto the first level, from a fine residual that is 0 on fixed nodes.
      detail::UninitialisedLevelArray<double> r(fine.padded(), 0.0);
      std::mt19937_64 rng(static_cast<std::uint64_t>(w + h));
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      for (std::size_t i = 0; i < r.size(); ++i) r[i] = fine.mask[i] * unit(rng);
      GalerkinLevel whole = first;
      whole.live.clear();
      detail::UninitialisedLevelArray<double> a(first.padded(), -7.0), b(first.padded(), -7.0);
      detail::galerkinRestrict(r.data(), fine.stride, first, a);
      detail::galerkinRestrict(r.data(), fine.stride, whole, b);
      EXPECT_EQ(a, b) << w << "x" << h;
      // The prolongations onto the fine level and onto the first, whose fixed (dead) nodes P
      // leaves as they are, within the target's spans only.
      detail::UninitialisedLevelArray<double> e1(first.padded(), 0.0), e2(second.padded(), 0.0);
      for (std::size_t i = 0; i < e1.size(); ++i) e1[i] = first.dinv[i] != 0.0 ? unit(rng) : 0.0;
      for (std::size_t i = 0; i < e2.size(); ++i) e2[i] = second.dinv[i] != 0.0 ? unit(rng) : 0.0;
      detail::UninitialisedLevelArray<double> ua = fine.u, ub = fine.u;
      detail::galerkinProlongAdd(first, e1, ua.data(), fine.stride, fine.w, fine.h, 1, fine.h,
                                 &fine.live);
      detail::galerkinProlongAdd(first, e1, ub.data(), fine.stride, fine.w, fine.h);
      EXPECT_EQ(ua, ub) << w << "x" << h;
      detail::UninitialisedLevelArray<double> la = e1, lb = e1;
      detail::galerkinProlongAdd(second, e2, la.data(), first.stride, first.w, first.h, 1, first.h,
                                 &first.live);
      detail::galerkinProlongAdd(second, e2, lb.data(), first.stride, first.w, first.h);
      EXPECT_EQ(la, lb) << w << "x" << h;
    }
  }
}

// The vector transfers (galerkin_cycle.cpp) against the slot weights applied per node:
// restriction of a random fine residual and prolongation of a random coarse correction.
TEST(Galerkin, TransfersMatchPlainLoops) {
  for (const auto& [w, h] : {std::pair{9, 7}, std::pair{37, 18}, std::pair{70, 41}}) {
    const detail::QLevel fine = detail::makeFineLevel(
        testing::problemOf(testing::randomBlockMap(w, h, 0.15, 3, 4), 0.8, {0.6, 0.8}));
    const GalerkinLevel G = detail::coarsenQLevel(fine);
    std::mt19937_64 rng(static_cast<std::uint64_t>(h));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    detail::UninitialisedLevelArray<double> r(fine.padded(), 0.0), e(G.padded(), 0.0),
        u(fine.padded(), 0.0);
    for (int y = 1; y <= fine.h; ++y) {
      for (int x = 1; x <= fine.w; ++x) {
        r[fine.at(x, y)] = fine.mask[fine.at(x, y)] * unit(rng);
        u[fine.at(x, y)] = unit(rng);
      }
    }
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) e[G.at(I, J)] = G.dinv[G.at(I, J)] != 0.0 ? unit(rng) : 0.0;
    }
    auto R = [&](int I, int J, int s) {
      return static_cast<double>(slot(G, G.restriction(), I, J, s));
    };
    auto P = [&](int I, int J, int s) { return static_cast<double>(slot(G, G.p, I, J, s)); };
    auto rf = [&](int x, int y) { return r[fine.at(x, y)]; };
    detail::UninitialisedLevelArray<double> out(G.padded(), 0.0);
    detail::galerkinRestrict(r.data(), fine.stride, G, out);
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) {
        const int X = 2 * I, Y = 2 * J;
        const double v =
            R(I, J, detail::kCoincident) * rf(X, Y) + R(I, J, detail::kH0) * rf(X + 1, Y) +
            R(I - 1, J, detail::kH1) * rf(X - 1, Y) + R(I, J, detail::kV0) * rf(X, Y + 1) +
            R(I, J - 1, detail::kV1) * rf(X, Y - 1) + R(I, J, detail::kD00) * rf(X + 1, Y + 1) +
            R(I - 1, J, detail::kD10) * rf(X - 1, Y + 1) +
            R(I, J - 1, detail::kD01) * rf(X + 1, Y - 1) +
            R(I - 1, J - 1, detail::kD11) * rf(X - 1, Y - 1);
        const double want = G.dinv[G.at(I, J)] != 0.0 ? v : 0.0;
        ASSERT_NEAR(out[G.at(I, J)], want, 1e-13) << w << "x" << h << " at " << I << "," << J;
      }
    }
    const detail::UninitialisedLevelArray<double> before = u;
    detail::galerkinProlongAdd(G, e, u.data(), fine.stride, fine.w, fine.h);
    auto E = [&](int I, int J) { return e[G.at(I, J)]; };
    for (int Y = 1; Y <= fine.h; ++Y) {
      for (int X = 1; X <= fine.w; ++X) {
        const int I = X / 2, J = Y / 2;
        double v = 0.0;
        if (X % 2 == 0 && Y % 2 == 0) {
          v = P(I, J, detail::kCoincident) * E(I, J);
        } else if (Y % 2 == 0) {
          v = P(I, J, detail::kH0) * E(I, J) + P(I, J, detail::kH1) * E(I + 1, J);
        } else if (X % 2 == 0) {
          v = P(I, J, detail::kV0) * E(I, J) + P(I, J, detail::kV1) * E(I, J + 1);
        } else {
          v = P(I, J, detail::kD00) * E(I, J) + P(I, J, detail::kD10) * E(I + 1, J) +
              P(I, J, detail::kD01) * E(I, J + 1) + P(I, J, detail::kD11) * E(I + 1, J + 1);
        }
        const std::size_t i = fine.at(X, Y);
        ASSERT_NEAR(u[i], before[i] + v, 1e-13) << w << "x" << h << " at " << X << "," << Y;
      }
    }
  }
}

// The coarsest solve is exact: A u = f to rounding, for a random right-hand side.
TEST(Galerkin, BandedLuSolvesTheCoarsestLevel) {
  for (const auto& [w, h] : {std::pair{40, 18}, std::pair{18, 40}}) {
    const detail::QLevel fine = detail::makeFineLevel(
        testing::problemOf(testing::randomBlockMap(w, h, 0.15, 3, 5), 0.5, {0.6, 0.8}));
    GalerkinLevel G = detail::coarsenQLevel(fine);
    detail::BandedLu lu;
    detail::factorCoarsest(G, lu);
    detail::UninitialisedLevelArray<double> f(G.padded(), 0.0), u(G.padded(), 0.0);
    for (int J = 1; J <= G.h; ++J)
      for (int I = 1; I <= G.w; ++I)
        f[G.at(I, J)] = G.dinv[G.at(I, J)] != 0.0 ? std::sin(3.0 * I + 7.0 * J) : 0.0;
    detail::solveBanded(lu, f, u);
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) {
        const std::size_t C = G.at(I, J);
        if (G.dinv[C] == 0.0) continue;
        double au = 0.0;
        for (int k = 0; k < 9; ++k) {
          const std::size_t D = C + static_cast<std::size_t>((k % 3 - 1) + (k / 3 - 1) * G.stride);
          au += G.coef(k, C) * u[D];
        }
        EXPECT_NEAR(au, f[C], 1e-10) << w << "x" << h << " at " << I << "," << J;
      }
    }
  }
}

SolverOptions galerkin(StopCriterion c, double tol) {
  SolverOptions o;
  o.method = Method::HbvpPaper;
  o.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Galerkin;
  o.paper.coarsest_cells = 8;
  o.paper.max_cycles = 100;
  o.criterion = c;
  o.tolerance = tol;
  return o;
}

// The V-cycles of an unperturbed random map: the update falls every cycle, and faster than
// with dilated coarse masks.
TEST(Galerkin, ConvergesFasterThanDilatedMasks) {
  const Problem pb = testing::problemOf(testing::randomBlockMap(257, 257, 0.2, 6, 11), 0.0, {1, 0});
  const Solution g = solve(pb, galerkin(StopCriterion::UpdateMaxNorm, 1e-12));
  ASSERT_TRUE(g.report.converged());
  for (std::size_t i = 1; i < g.report.history.size(); ++i)
    EXPECT_LT(g.report.history[i], g.report.history[i - 1]) << "cycle " << i;
  SolverOptions d = galerkin(StopCriterion::UpdateMaxNorm, 1e-12);
  d.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Dilated;
  const Solution s = solve(pb, d);
  ASSERT_TRUE(s.report.converged());
  EXPECT_LT(g.report.iterations, s.report.iterations);
  EXPECT_EQ(g.report.levels, s.report.levels);
  EXPECT_EQ(g.report.per_level.size(), static_cast<std::size_t>(g.report.levels));
  // per_level is coarsest first: the finest entry holds the fine cycles.
  EXPECT_EQ(g.report.per_level.back().iterations, g.report.iterations);
  EXPECT_EQ(g.report.per_level.back().width, pb.width());
  EXPECT_GT(g.report.per_level.back().time_ms, 0.0);
}

// The relative criterion: every reachable cell meets it, for eps in {0, 0.5, 1.5}, and the
// field agrees with a direct sparse solve.
TEST(Galerkin, RelativeResidualAndAgreementWithSparseLu) {
  for (double eps : {0.0, 0.5, 1.5}) {
    const Problem pb =
        testing::problemOf(testing::randomBlockMap(61, 47, 0.2, 4, 17), eps, {0.6, -0.8});
    const Solution s = solve(pb, galerkin(StopCriterion::RelativeResidual, 1e-10));
    ASSERT_TRUE(s.report.converged()) << "eps " << eps;
    EXPECT_LE(s.report.max_relative_residual, 2e-10) << "eps " << eps;
    const Grid<double> exact = testing::directSolveQ(pb);
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        const double q = std::exp(s.field.log_q(x, y));
        EXPECT_NEAR(q, exact(x, y), 1e-9 * std::max(exact(x, y), 1e-300) + 1e-300)
            << "eps " << eps << " at " << x << "," << y;
      }
    }
  }
}

// PaperMultigridOptions::coarse_sweeps: the coarse levels' own sweep count, the level being solved
// keeps alpha_1 and alpha_2. With alpha_1 = alpha_2 = k, coarse_sweeps = k is the solve of
// coarse_sweeps = 0 (Algorithm 2 as written) bit for bit; with the paper's 3 and 4 it is a
// different solve that reaches the same field. The default solver's q-space attempt relaxes
// its coarse levels alpha_1 and alpha_2 times whatever coarse_sweeps says.
TEST(Galerkin, CoarseSweepsSetTheCoarseLevelsOnly) {
  const Problem pb = testing::problemOf(testing::randomBlockMap(129, 97, 0.2, 4, 5));
  auto run = [&](int pre, int post, int coarse) {
    SolverOptions o = galerkin(StopCriterion::UpdateMaxNorm, 1e-10);
    o.paper.pre_smooth = pre;
    o.paper.post_smooth = post;
    o.paper.coarse_sweeps = coarse;
    const Solution s = solve(pb, o);
    EXPECT_TRUE(s.report.converged()) << pre << "/" << post << ", coarse " << coarse;
    return s;
  };
  const Solution as_written = run(2, 2, 0), own = run(2, 2, 2);
  EXPECT_EQ(as_written.report.history, own.report.history);
  EXPECT_EQ(as_written.field.log_q.values(), own.field.log_q.values());

  const Solution paper = run(3, 4, 0), fewer = run(3, 4, 1);
  EXPECT_NE(paper.report.history, fewer.report.history);
  double worst = 0.0;
  for (std::size_t i = 0; i < paper.field.log_q.size(); ++i) {
    const double a = paper.field.log_q.values()[i], b = fewer.field.log_q.values()[i];
    if (std::isfinite(a)) worst = std::max(worst, std::abs(std::exp(a) - std::exp(b)));
  }
  EXPECT_LE(worst, 1e-8);

  SolverOptions d;
  const Solution plain = solve(pb, d);
  d.paper.coarse_sweeps = 7;
  const Solution seven = solve(pb, d);
  ASSERT_EQ(plain.report.path, SolvePath::QSpaceFmg);
  EXPECT_EQ(plain.field.log_q.values(), seven.field.log_q.values());

  d.paper.coarse_sweeps = -1;
  EXPECT_THROW(d.validate(), InputError);
  d.paper.coarse_sweeps = 101;
  try {
    d.validate();
    FAIL() << "coarse_sweeps = 101 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("paper.coarse_sweeps = 101"), std::string::npos);
  }
}

// A local update after an edit gives the hierarchy a full rebuild would, bit for bit: every
// level's P, R, A_c and inverse diagonal, and (through one coarse-grid correction, which ends
// in the coarsest level's banded LU) the refactored coarsest level. Edits: obstacle and free
// rectangles inside the map, on its borders and corners, one cell, and a goal cell moved.
TEST(Galerkin, LocalUpdateEqualsRebuild) {
  struct Edit {
    int x0, y0, x1, y1;
    Occupancy to;
  };
  std::vector<Edit> edits = {
      {40, 30, 47, 36, Occupancy::Obstacle}, {0, 0, 5, 4, Occupancy::Free},
      {90, 60, 94, 66, Occupancy::Obstacle}, {17, 22, 17, 22, Occupancy::Obstacle},
      {60, 0, 75, 3, Occupancy::Free},       {0, 40, 2, 66, Occupancy::Obstacle}};
  std::mt19937 rng(5);
  for (int k = 0; k < 40; ++k) {
    const int x = static_cast<int>(rng() % 96), y = static_cast<int>(rng() % 67);
    const int sx = static_cast<int>(rng() % 4), sy = static_cast<int>(rng() % 4);
    edits.push_back({x, y, x + sx, y + sy, k % 2 ? Occupancy::Free : Occupancy::Obstacle});
  }
  for (const double eps : {0.0, 1.0}) {
    for (const int w : {95, 96}) {
      OccupancyMap map = testing::randomBlockMap(w, 67, 0.2, 4, 23);
      const Problem first = testing::problemOf(map, eps, {0.6, 0.8});
      detail::QLevel fine = detail::makeFineLevel(first);
      detail::GalerkinHierarchy updated(fine, 8, 2, 2);
      for (const Edit& e : edits) {
        for (int y = e.y0; y <= std::min(e.y1, 66); ++y) {
          for (int x = e.x0; x <= std::min(e.x1, w - 1); ++x) map.cells(x, y) = e.to;
        }
        map.cells[map.goals[0]] = Occupancy::Free;
        const Problem next = testing::problemOf(map, eps, {0.6, 0.8});
        // The rows of the fine operator that changed: the edited nodes and their neighbours.
        detail::makeFineLevel(next, fine);
        updated.update(fine, {e.x0, e.y0, std::min(e.x1, w - 1) + 2, std::min(e.y1, 66) + 2}, 2, 2);
        const detail::GalerkinHierarchy rebuilt(fine, 8, 2, 2);
        ASSERT_EQ(updated.size(), rebuilt.size());
        for (std::size_t l = 0; l < rebuilt.size(); ++l) {
          const GalerkinLevel& a = updated.level(l);
          const GalerkinLevel& b = rebuilt.level(l);
          EXPECT_EQ(a.p, b.p) << "P, level " << l << ", edit at " << e.x0 << "," << e.y0;
          EXPECT_EQ(a.restriction(), b.restriction())
              << "R, level " << l << ", edit at " << e.x0 << "," << e.y0;
          EXPECT_EQ(a.a, b.a) << "A_c, level " << l << ", edit at " << e.x0 << "," << e.y0;
          EXPECT_EQ(a.dinv, b.dinv) << "level " << l << ", edit at " << e.x0 << "," << e.y0;
          for (int J = 1; J <= a.h; ++J) {
            ASSERT_EQ(a.liveIn(J).lo, b.liveIn(J).lo) << "level " << l << ", row " << J;
            ASSERT_EQ(a.liveIn(J).hi, b.liveIn(J).hi) << "level " << l << ", row " << J;
          }
        }
        detail::QLevel fa = fine, fb = fine;
        for (std::size_t i = 0; i < fa.r.size(); ++i) fa.r[i] = fb.r[i] = fine.mask[i] * 1e-3;
        detail::GalerkinHierarchy ua = updated, rb = rebuilt;
        ua.correct(fa);
        rb.correct(fb);
        EXPECT_EQ(fa.u, fb.u) << "correction after the edit at " << e.x0 << "," << e.y0;
      }
    }
  }
}

// Rooms of 15 x 15 cells behind doors one cell wide, the goal in a corner room.
Problem roomsProblem(int rooms) {
  const int n = 16 * rooms + 1;
  OccupancyMap map;
  map.cells = Grid<Occupancy>(n, n, Occupancy::Free);
  for (int k = 0; k < n; k += 16) {
    for (int t = 0; t < n; ++t) map.cells(k, t) = map.cells(t, k) = Occupancy::Obstacle;
  }
  for (int r = 0; r < rooms; ++r) {
    for (int k = 16; k < n - 1; k += 16) {
      const int d = 16 * r + 4 + (k / 16 + r) % 8;  // doors at varying offsets
      map.cells(k, d) = map.cells(d, k) = Occupancy::Free;
    }
  }
  map.goals = {{3, 3}};
  return makeProblem(map, {});
}

// W-cycles (GalerkinHierarchy::setCoarseVisits(2), the default solver's attempts) converge to
// the field of V-cycles. That they need fewer cycles shows on the shared maps
// (test_solve_shared_maps), not on regular rooms like these, where both take the same count.
TEST(Galerkin, WCyclesReachTheVCycleField) {
  const Problem pb = roomsProblem(8);
  detail::QLevel v = detail::makeFineLevel(pb);
  detail::QLevel w = v;
  const int v_cycles = testing::galerkinCyclesToRelative(v, 1, 1e-9);
  const int w_cycles = testing::galerkinCyclesToRelative(w, 2, 1e-9);
  ASSERT_GT(v_cycles, 0);
  ASSERT_GT(w_cycles, 0);
  double worst = 0.0;  // relative difference: q spans many decades behind the doors
  for (std::size_t i = 0; i < v.u.size(); ++i) {
    if (v.mask[i] != 0.0) worst = std::max(worst, std::abs(v.u[i] - w.u[i]) / v.u[i]);
  }
  EXPECT_LE(worst, 1e-7);
}

// Cycles on a band of rows (the rows whose nodes still move, fmg_linear.cpp): rooms behind
// doors settle room by room, so the last cycles need only the rows of the deepest rooms. They
// reach the field of whole cycles, in about as many cycles, and leave the rows outside the
// band alone.
TEST(Galerkin, CyclesOnARowBandReachTheWholeCyclesField) {
  const Problem pb = roomsProblem(8);
  detail::QLevel whole = detail::makeFineLevel(pb);
  detail::QLevel band = whole;
  const int whole_cycles = testing::galerkinCyclesToRelative(whole, 2, 1e-9);
  const testing::BandCycles b = testing::galerkinBandCyclesToRelative(band, 2, 1e-9, 4);
  ASSERT_GT(whole_cycles, 0);
  ASSERT_GT(b.cycles, 0);
  EXPECT_GT(b.band_cycles, 0);  // the test exercises the band (2 of 18 cycles here)
  EXPECT_LE(b.cycles, whole_cycles + 2);
  double worst = 0.0;
  for (std::size_t i = 0; i < whole.u.size(); ++i) {
    if (whole.mask[i] != 0.0)
      worst = std::max(worst, std::abs(whole.u[i] - band.u[i]) / whole.u[i]);
  }
  EXPECT_LE(worst, 1e-7);
  // One band cycle changes no row outside the band.
  detail::QLevel once = band;
  for (std::size_t i = 0; i < once.u.size(); ++i) once.u[i] *= 1.0 + 1e-3 * once.mask[i];
  const detail::QLevel before = once;
  const detail::RowBand rows{40, 70};
  detail::GalerkinHierarchy H(once, 8, 3, 4);
  H.setCoarseVisits(2);
  detail::redBlackSweepThenResidual(once, false, 3, 0.0, rows);
  H.correct(once, rows);
  detail::redBlackSweepRows(once, false, 4, rows);
  for (int py = 0; py <= once.h + 1; ++py) {
    if (py >= rows.first && py <= rows.last) continue;
    for (int px = 0; px <= once.w + 1; ++px) {
      ASSERT_EQ(once.u[once.at(px, py)], before.u[once.at(px, py)]) << px << "," << py;
    }
  }
}

// P fitted to a field (GalerkinHierarchy::fitTo, galerkin_fit.cpp) reproduces it at every fine
// node where the plain P's shortfall is within the clamp [1/2, 2], and scales the plain P by
// the clamp elsewhere; R stays P^T.
TEST(Galerkin, FittedInterpolationReproducesTheField) {
  const Problem pb = roomsProblem(3);
  const detail::QLevel fine = detail::makeFineLevel(pb);
  // A field that falls by e^-0.3 a cell along x and rises along y, on every node.
  std::vector<double> t(fine.padded());
  for (int py = 0; py <= fine.h + 1; ++py) {
    for (int px = 0; px <= fine.w + 1; ++px) t[fine.at(px, py)] = std::exp(-0.3 * px + 0.1 * py);
  }
  const detail::FitField fit{t.data(), fine.stride, fine.w, fine.h};
  detail::GalerkinScratch scratch;
  detail::GalerkinLevel plain, fitted;
  detail::coarsenQLevel(fine, plain, scratch, nullptr);
  detail::coarsenQLevel(fine, fitted, scratch, nullptr, &fit);
  ASSERT_TRUE(fitted.symmetric);
  // P t_c on the fine nodes, t_c the field at the coarse nodes (injection).
  auto prolong = [&](const GalerkinLevel& G) {
    detail::UninitialisedLevelArray<double> tc(G.padded(), 0.0);
    for (int J = 1; J <= G.h; ++J) {
      for (int I = 1; I <= G.w; ++I) tc[G.at(I, J)] = t[fine.at(2 * I, 2 * J)];
    }
    std::vector<double> out(fine.padded(), 0.0);
    detail::galerkinProlongAdd(G, tc, out.data(), fine.stride, fine.w, fine.h);
    return out;
  };
  const std::vector<double> p0 = prolong(plain), p1 = prolong(fitted);
  int exact = 0, clamped = 0;
  for (int py = 1; py <= fine.h; ++py) {
    for (int px = 1; px <= fine.w; ++px) {
      const std::size_t i = fine.at(px, py);
      if (fine.mask[i] == 0.0 || !(p0[i] > 0.0)) continue;
      const double shortfall = t[i] / p0[i];
      if (shortfall > 0.51 && shortfall < 1.96) {
        EXPECT_NEAR(p1[i] / t[i], 1.0, 1e-6) << px << "," << py;
        ++exact;
      } else if (shortfall > 2.04 || shortfall < 0.49) {
        EXPECT_NEAR(p1[i] / p0[i], shortfall > 1.0 ? 2.0 : 0.5, 1e-6) << px << "," << py;
        ++clamped;
      }
    }
  }
  EXPECT_GT(exact, fine.w * fine.h / 2);
  EXPECT_GT(clamped, 0);  // next to walls the plain P absorbs more than a factor of 2
  EXPECT_EQ(&fitted.restriction(), &fitted.p);
}

// Fitted to a field of relative residual 0.1, the coarse levels settle the rooms behind the
// doors (q down to 4e-43 here; 18 cycles -> 12) in fewer cycles, and reach the same field.
TEST(Galerkin, FittedInterpolationSettlesDeepRoomsInFewerCycles) {
  const Problem pb = roomsProblem(8);
  detail::QLevel plain = detail::makeFineLevel(pb);
  detail::QLevel fitted = plain;
  const int plain_cycles = testing::galerkinCyclesToRelative(plain, 2, 1e-9);
  const int fitted_cycles = testing::galerkinCyclesToRelative(fitted, 2, 1e-9, 0.1);
  ASSERT_GT(plain_cycles, 0);
  ASSERT_GT(fitted_cycles, 0);
  EXPECT_LT(fitted_cycles, plain_cycles);
  double worst = 0.0;
  for (std::size_t i = 0; i < plain.u.size(); ++i) {
    if (plain.mask[i] != 0.0) {
      worst = std::max(worst, std::abs(plain.u[i] - fitted.u[i]) / plain.u[i]);
    }
  }
  EXPECT_LE(worst, 1e-7);
}

}  // namespace
}  // namespace hbvp
