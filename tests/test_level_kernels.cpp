// The vector kernels of a QLevel (qspace/red_black_sweep.cpp, qspace/level_kernels.cpp) against
// plain scalar loops, on levels whose rows are shorter than, equal to and longer than one
// vector, with uniform and per-node stencils, with and without a right-hand side. Core tests:
// no files on disk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hbvp/reachability.hpp"
#include "kernels/simd.hpp"
#include "logspace/log_residual.hpp"
#include "multigrid/hierarchy.hpp"
#include "qspace/relax.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using detail::QLevel;

// A random-block level with eps = 1.2 (so left and right weights differ), random u in [0, 1)
// on free nodes and random f; per-node weights when `per_node`.
QLevel randomLevel(int w, int h, bool per_node, std::uint64_t seed) {
  Problem pb = testing::problemOf(testing::randomBlockMap(w, h, 0.15, 2, seed), 1.2, {0.6, 0.8});
  if (per_node) {
    pb.direction_field = Grid<Vec2>(w, h);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double a = angle(rng);
        pb.direction_field(x, y) = {std::cos(a), std::sin(a)};
      }
    }
  }
  QLevel L = detail::makeFineLevel(pb);
  EXPECT_EQ(L.uniform, !per_node);
  L.f.assign(L.padded(), 0.0);  // a level with a right-hand side, as a coarse level has
  std::mt19937_64 rng(seed + 17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < L.padded(); ++i) {
    if (L.mask[i] != 0.0) L.u[i] = unit(rng);
    L.f[i] = L.mask[i] * (unit(rng) - 0.5) * 0.1;
  }
  return L;
}

template <class A, class B>
double maxDifference(const A& a, const B& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

double neighbourSum(const QLevel& L, std::size_t i) {
  const std::size_t s = static_cast<std::size_t>(L.stride);
  if (L.uniform) {
    return L.s.left * L.u[i - 1] + L.s.right * L.u[i + 1] + L.s.up * L.u[i - s] +
           L.s.down * L.u[i + s];
  }
  return L.wl[i] * L.u[i - 1] + L.wr[i] * L.u[i + 1] + L.wu[i] * L.u[i - s] + L.wd[i] * L.u[i + s];
}

const std::vector<std::pair<int, int>> kSizes = {{1, 1},  {3, 5},   {7, 4},  {8, 8},  {9, 3},
                                                 {16, 9}, {17, 17}, {31, 6}, {64, 5}, {65, 33}};

// Rounding differences only, should the compiler contract a * b + c into one FMA in one of the
// two (hbvp_core is built without; this test's own scalar loops may be built with).
constexpr double kRounding = 1e-14;

// The scalar red-black kernel that the vector one replaces.
double scalarSweep(QLevel& L, bool rhs, bool norm) {
  using detail::kernel::sweepRedBlack;
  if (L.uniform) {
    if (rhs) return norm ? sweepRedBlack<true, true, true>(L) : sweepRedBlack<true, true, false>(L);
    return norm ? sweepRedBlack<true, false, true>(L) : sweepRedBlack<true, false, false>(L);
  }
  if (rhs) return norm ? sweepRedBlack<false, true, true>(L) : sweepRedBlack<false, true, false>(L);
  return norm ? sweepRedBlack<false, false, true>(L) : sweepRedBlack<false, false, false>(L);
}

TEST(LevelKernels, RedBlackSweepMatchesTheScalarKernel) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      const QLevel start = randomLevel(w, h, per_node, static_cast<std::uint64_t>(w * 100 + h));
      const bool any_free =
          std::any_of(start.mask.begin(), start.mask.end(), [](double m) { return m != 0.0; });
      for (bool rhs : {false, true}) {
        QLevel vec = start;
        QLevel ref = start;
        for (int sweep = 0; sweep < 4; ++sweep) {
          const bool norm = sweep % 2 == 0;
          const double nv = detail::redBlackSweep(vec, rhs, norm);
          const double nr = scalarSweep(ref, rhs, norm);
          EXPECT_NEAR(nv, nr, kRounding) << w << "x" << h << " per_node " << per_node;
          if (norm) {
            EXPECT_EQ(nv > 0.0, any_free) << w << "x" << h;
          } else {
            EXPECT_EQ(nv, 0.0);
          }
        }
        EXPECT_LE(maxDifference(vec.u, ref.u), kRounding) << w << "x" << h;
        // Fixed nodes and the ghost border are never written.
        for (std::size_t i = 0; i < vec.padded(); ++i) {
          if (start.mask[i] == 0.0) {
            ASSERT_EQ(vec.u[i], start.u[i]) << i;
          }
        }
      }
    }
  }
}

// Several sweeps in one pass (each sweep two rows behind the previous one) are the sweeps one
// after the other; the norm is the last sweep's.
TEST(LevelKernels, PipelinedSweepsMatchSweepsInTurn) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      const QLevel start = randomLevel(w, h, per_node, static_cast<std::uint64_t>(w + 31 * h));
      for (bool rhs : {false, true}) {
        for (int sweeps : {2, 3, 4, 7}) {
          QLevel vec = start;
          QLevel ref = start;
          const double nv = detail::redBlackSweep(vec, rhs, true, sweeps);
          double nr = 0.0;
          for (int k = 0; k < sweeps; ++k) nr = scalarSweep(ref, rhs, true);
          EXPECT_NEAR(nv, nr, kRounding) << w << "x" << h << " sweeps " << sweeps;
          EXPECT_LE(maxDifference(vec.u, ref.u), kRounding)
              << w << "x" << h << " sweeps " << sweeps;
          QLevel times = start;
          detail::relaxTimes<false>(times, detail::Order::RedBlack, rhs ? 0 : sweeps);
          if (!rhs) {
            EXPECT_EQ(times.u, vec.u);
          }
        }
      }
    }
  }
}

// The smoothing pass that ends with the residual (the pre-smoothing of a cycle) gives the
// same bits as the sweeps and the residual one after the other, for 0 to 4 sweeps, with and
// without the drop of converged nodes; residualOfRows leaves the rows outside its range alone.
TEST(LevelKernels, SweepThenResidualEqualsSweepsAndResidualInTurn) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      const QLevel start = randomLevel(w, h, per_node, static_cast<std::uint64_t>(5 * w + h));
      for (bool rhs : {false, true}) {
        for (int sweeps : {0, 1, 2, 3, 4}) {
          for (double drop : {0.0, 0.1}) {
            QLevel fused = start;
            QLevel ref = start;
            std::fill(fused.r.begin(), fused.r.end(), -7.0);  // every interior row is written
            detail::redBlackSweepThenResidual(fused, rhs, sweeps, drop);
            if (sweeps > 0) detail::redBlackSweep(ref, rhs, false, sweeps);
            drop > 0.0 ? detail::residualDroppingConverged(ref, drop) : detail::residual(ref);
            EXPECT_EQ(fused.u, ref.u) << w << "x" << h << " sweeps " << sweeps;
            for (int py = 1; py <= h; ++py) {
              for (int px = 1; px <= w; ++px) {
                const std::size_t i = ref.at(px, py);
                ASSERT_EQ(fused.r[i], ref.r[i])
                    << w << "x" << h << " sweeps " << sweeps << " rhs " << rhs << " drop " << drop
                    << " at " << px << "," << py;
              }
            }
          }
        }
      }
      QLevel part = start;
      std::fill(part.r.begin(), part.r.end(), -7.0);
      detail::residualOfRows(part, 0, 2, 0.0);  // clipped to rows 1 and 2
      QLevel full = start;
      detail::residual(full);
      for (int py = 1; py <= h; ++py) {
        for (int px = 1; px <= w; ++px) {
          const std::size_t i = full.at(px, py);
          ASSERT_EQ(part.r[i], py <= 2 ? full.r[i] : -7.0) << w << "x" << h << " row " << py;
        }
      }
    }
  }
}

// One colour of one row by the scalar kernel.
void colourRow(QLevel& L, bool rhs, int py, int colour) {
  using detail::kernel::sweepColourRow;
  using detail::kernel::Weights;
  if (L.uniform) {
    const Weights<true> w(L);
    rhs ? sweepColourRow<true, true, false>(L, w, py, colour)
        : sweepColourRow<true, false, false>(L, w, py, colour);
  } else {
    const Weights<false> w(L);
    rhs ? sweepColourRow<false, true, false>(L, w, py, colour)
        : sweepColourRow<false, false, false>(L, w, py, colour);
  }
}

// A band of rows: the sweeps relax exactly the band's rows, one full sweep after the other
// as the scalar kernel would on those rows alone, and leave every other row as it was; the
// pass that ends with the residual gives the same u and the band's residual rows.
TEST(LevelKernels, SweepsOnARowBandRelaxOnlyThoseRows) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      const QLevel start = randomLevel(w, h, per_node, static_cast<std::uint64_t>(7 * w + h));
      const detail::RowBand band{std::max(1, h / 3), std::max(1, h - h / 4)};
      for (bool rhs : {false, true}) {
        for (int sweeps : {1, 2, 4}) {
          QLevel vec = start;
          detail::redBlackSweepRows(vec, rhs, sweeps, band);
          QLevel ref = start;
          for (int k = 0; k < sweeps; ++k) {
            for (int colour : {0, 1}) {
              for (int py = band.first; py <= band.last; ++py) colourRow(ref, rhs, py, colour);
            }
          }
          EXPECT_LE(maxDifference(vec.u, ref.u), kRounding) << w << "x" << h << " " << sweeps;
          for (int py = 0; py <= h + 1; ++py) {
            if (py >= band.first && py <= band.last) continue;
            for (int px = 0; px <= w + 1; ++px) {
              const std::size_t i = vec.at(px, py);
              ASSERT_EQ(vec.u[i], start.u[i]) << w << "x" << h << " row " << py;
            }
          }
          QLevel fused = start;
          std::fill(fused.r.begin(), fused.r.end(), -7.0);
          detail::redBlackSweepThenResidual(fused, rhs, sweeps, 0.0, band);
          EXPECT_EQ(fused.u, vec.u) << w << "x" << h;
          QLevel res = vec;
          detail::residual(res);
          for (int py = 1; py <= h; ++py) {
            const bool in = py >= band.first && py <= band.last;
            for (int px = 1; px <= w; ++px) {
              const std::size_t i = res.at(px, py);
              ASSERT_EQ(fused.r[i], in ? res.r[i] : -7.0) << w << "x" << h << " row " << py;
            }
          }
        }
      }
    }
  }
}

TEST(LevelKernels, ResidualIsFMinusTheOperator) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      QLevel L = randomLevel(w, h, per_node, static_cast<std::uint64_t>(w + 7 * h));
      detail::residual(L);
      for (int py = 1; py <= L.h; ++py) {
        for (int px = 1; px <= L.w; ++px) {
          const std::size_t i = L.at(px, py);
          const double want = L.mask[i] * (neighbourSum(L, i) + L.f[i] - L.u[i]);
          ASSERT_NEAR(L.r[i], want, kRounding) << w << "x" << h << " at " << px << "," << py;
        }
      }
    }
  }
}

// The FMG start's right-hand side (galerkin_cycle.cpp, fmgStart): residualOfGoalData evaluates
// only the rows beside a goal, and must give the bits of residual() after resetting u to the
// goal data, with goals in one row, in rows far apart, at the map's edges and with a gauge.
TEST(LevelKernels, ResidualOfGoalDataEqualsTheFullResidual) {
  for (const auto& [w, h] : kSizes) {
    for (int layout = 0; layout < 4; ++layout) {
      OccupancyMap m = testing::randomBlockMap(w, h, 0.15, 2, static_cast<std::uint64_t>(w + h));
      m.goals.clear();
      const std::vector<Cell> spots[4] = {{{w / 2, h / 2}},
                                          {{0, 0}, {w - 1, h - 1}},
                                          {{w / 3, h / 4}, {w / 3 + 1, h / 4}, {w - 1, h / 2}},
                                          {{w / 2, 0}}};
      for (Cell c : spots[layout]) {
        c = {std::min(c.x, w - 1), std::min(c.y, h - 1)};
        m.cells[c] = Occupancy::Free;
        m.goals.push_back(c);
      }
      const Problem pb = testing::problemOf(m, layout == 2 ? 1.2 : 0.0, {0.6, 0.8});
      const std::optional<detail::Gauge> gauge = detail::symmetricGauge(pb);
      QLevel a = detail::makeFineLevel(pb);
      if (layout == 2 && gauge) detail::makeFineLevel(pb, a, &*gauge);
      std::mt19937_64 rng(static_cast<std::uint64_t>(7 * w + h + layout));
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (std::size_t i = 0; i < a.padded(); ++i) {
        if (a.mask[i] != 0.0) a.u[i] = unit(rng);  // a previous solve's field
        if (a.mask[i] != 0.0) a.r[i] = unit(rng);
      }
      QLevel b = a;
      detail::residualOfGoalData(a);
      for (std::size_t i = 0; i < b.padded(); ++i) {
        if (b.node[i] != Node::Goal) b.u[i] = 0.0;
      }
      detail::residual(b);
      for (std::size_t i = 0; i < a.padded(); ++i) {
        ASSERT_EQ(a.u[i], b.u[i]) << w << "x" << h << " layout " << layout << " at " << i;
        ASSERT_EQ(a.r[i], b.r[i]) << w << "x" << h << " layout " << layout << " at " << i;
        ASSERT_EQ(std::signbit(a.r[i]), std::signbit(b.r[i]));
      }
    }
  }
}

// Bilinear prolongation (eq. (8)) of a random coarse field onto the free nodes of the fine

// The residual that the default solver passes to its coarse levels: r where |r| >= drop u,
// 0 where the node is converged far below the tolerance (fmg_linear.cpp, kDropBelow). The
// random u and f give both cases on every level; the drop is chosen so that about half the
// free nodes are dropped.
TEST(LevelKernels, ResidualDroppingConvergedZeroesOnlyConvergedNodes) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      QLevel L = randomLevel(w, h, per_node, static_cast<std::uint64_t>(3 * w + h));
      const double drop = 0.1;
      detail::residualDroppingConverged(L, drop);
      int kept = 0, dropped = 0;
      for (int py = 1; py <= L.h; ++py) {
        for (int px = 1; px <= L.w; ++px) {
          const std::size_t i = L.at(px, py);
          const double full = L.mask[i] * (neighbourSum(L, i) + L.f[i] - L.u[i]);
          if (std::abs(full) < drop * L.u[i] - kRounding) {
            ASSERT_EQ(L.r[i], 0.0) << w << "x" << h << " at " << px << "," << py;
            dropped += L.mask[i] != 0.0;
          } else if (std::abs(full) > drop * L.u[i] + kRounding) {
            ASSERT_NEAR(L.r[i], full, kRounding) << w << "x" << h << " at " << px << "," << py;
            kept += L.mask[i] != 0.0;
          }
        }
      }
      if (w * h >= 64) {
        EXPECT_GT(kept, 0) << w << "x" << h;
        EXPECT_GT(dropped, 0) << w << "x" << h;
      }
    }
  }
}
// level, against the interpolation written out per fine node.
TEST(LevelKernels, ProlongationIsBilinear) {
  for (const auto& [w, h] : kSizes) {
    if (w < 2 || h < 2) continue;
    QLevel fine = randomLevel(w, h, false, static_cast<std::uint64_t>(5 * w + h));
    QLevel coarse = detail::allocateLevel(w / 2, h / 2);
    std::mt19937_64 rng(static_cast<std::uint64_t>(h));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int J = 1; J <= coarse.h; ++J) {
      for (int I = 1; I <= coarse.w; ++I) coarse.u[coarse.at(I, J)] = unit(rng);
    }
    const auto before = fine.u;
    detail::prolongAdd(coarse, fine);
    auto e = [&](int I, int J) { return coarse.u[coarse.at(I, J)]; };
    for (int Y = 1; Y <= fine.h; ++Y) {
      for (int X = 1; X <= fine.w; ++X) {
        // Fine (X, Y) lies at coarse (X / 2, Y / 2); half-way between coarse nodes when odd.
        const int I0 = X / 2, I1 = (X + 1) / 2, J0 = Y / 2, J1 = (Y + 1) / 2;
        const double v = 0.25 * (e(I0, J0) + e(I1, J0) + e(I0, J1) + e(I1, J1));
        const std::size_t i = fine.at(X, Y);
        ASSERT_NEAR(fine.u[i], before[i] + fine.mask[i] * v, kRounding)
            << w << "x" << h << " at " << X << "," << Y;
      }
    }
  }
}

// Full-weighting restriction of a random fine residual, times the coarse scaling 4, on the
// coarse free nodes, against the 3 x 3 stencil written out.
TEST(LevelKernels, RestrictionIsFullWeighting) {
  for (const auto& [w, h] : kSizes) {
    if (w < 2 || h < 2) continue;
    QLevel fine = randomLevel(w, h, false, static_cast<std::uint64_t>(w + 3 * h));
    detail::residual(fine);  // random r on free nodes, 0 on fixed nodes and ghosts
    Problem pb = testing::problemOf(testing::randomBlockMap(w / 2, h / 2, 0.2, 1, 3));
    QLevel coarse = detail::makeFineLevel(pb);  // a coarse level with fixed nodes of its own
    coarse.f.assign(coarse.padded(), 0.0);      // and its right-hand side (hierarchy.cpp)
    detail::restrictResidual(fine, coarse);
    auto r = [&](int X, int Y) { return fine.r[fine.at(X, Y)]; };
    for (int J = 1; J <= coarse.h; ++J) {
      for (int I = 1; I <= coarse.w; ++I) {
        const int X = 2 * I, Y = 2 * J;
        const double sum = 4.0 * r(X, Y) +
                           2.0 * (r(X - 1, Y) + r(X + 1, Y) + r(X, Y - 1) + r(X, Y + 1)) +
                           r(X - 1, Y - 1) + r(X + 1, Y - 1) + r(X - 1, Y + 1) + r(X + 1, Y + 1);
        const std::size_t c = coarse.at(I, J);
        ASSERT_NEAR(coarse.f[c], coarse.mask[c] * 0.25 * sum, kRounding)
            << w << "x" << h << " at " << I << "," << J;
      }
    }
  }
}

TEST(LevelKernels, RelativeResidualCountsAndMaximum) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      QLevel L = randomLevel(w, h, per_node, static_cast<std::uint64_t>(3 * w + h));
      // Some free reachable nodes underflowed, some overshot below 0, one is tiny.
      int k = 0;
      for (std::size_t i = 0; i < L.padded(); ++i) {
        if (!L.reach[i] || L.node[i] != Node::Free) continue;
        if (k % 7 == 3) L.u[i] = 0.0;
        if (k % 11 == 5) L.u[i] = -1e-9;
        if (k == 1) L.u[i] = 1e-300;
        ++k;
      }
      detail::RelativeResidual want;
      for (int py = 1; py <= L.h; ++py) {
        for (int px = 1; px <= L.w; ++px) {
          const std::size_t i = L.at(px, py);
          if (!L.reach[i]) continue;
          if (!(L.u[i] > 0.0)) {
            ++(L.u[i] < 0.0 ? want.negative : want.underflowed);
            continue;
          }
          want.max = std::max(want.max, std::abs(neighbourSum(L, i) - L.u[i]) / L.u[i]);
          want.min_q = std::min(want.min_q, L.u[i]);
        }
      }
      const detail::RelativeResidual got = detail::relativeResidual(L);
      EXPECT_EQ(got.underflowed, want.underflowed) << w << "x" << h;
      EXPECT_EQ(got.negative, want.negative) << w << "x" << h;
      EXPECT_EQ(got.min_q, want.min_q) << w << "x" << h;
      EXPECT_NEAR(got.max, want.max, kRounding * std::max(1.0, want.max)) << w << "x" << h;
    }
  }
}

// The sweeps and the passes that read or write a whole row skip the fixed nodes at the ends
// of each row (ColumnSpan): the same bits as the whole rows, which a level without spans takes.
TEST(LevelKernels, RowsFixedEndsSkippedGiveTheSameBits) {
  for (const auto& [w, h] : {std::pair{37, 29}, std::pair{70, 41}}) {
    for (double eps : {0.0, 1.2}) {
      QLevel spans = detail::makeFineLevel(
          testing::problemOf(testing::marginMap(w, h, static_cast<std::uint64_t>(w)), eps));
      std::mt19937_64 rng(static_cast<std::uint64_t>(h));
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      spans.f.assign(spans.padded(), 0.0);
      for (std::size_t i = 0; i < spans.padded(); ++i) {
        if (spans.mask[i] != 0.0) spans.u[i] = unit(rng);
        spans.f[i] = spans.mask[i] * (unit(rng) - 0.5) * 0.1;
      }
      // The spans are those of the free nodes, and the margins make some rows shorter.
      int trimmed = 0;
      for (int py = 1; py <= h; ++py) {
        const detail::ColumnSpan c = spans.liveIn(py);
        for (int px = 1; px <= w; ++px) {
          const bool free = spans.mask[spans.at(px, py)] != 0.0;
          if (px < c.lo || px > c.hi) {
            ASSERT_FALSE(free) << px << "," << py;
          }
        }
        if (c.lo <= c.hi) {
          EXPECT_NE(spans.mask[spans.at(c.lo, py)], 0.0);
          EXPECT_NE(spans.mask[spans.at(c.hi, py)], 0.0);
        }
        trimmed += c.lo > c.hi || c.lo > 8 || c.hi < w - 8;
      }
      EXPECT_GT(trimmed, h / 2);
      QLevel whole = spans;
      whole.live.clear();  // liveIn: every row in full
      for (bool rhs : {false, true}) {
        QLevel a = spans, b = whole;
        EXPECT_EQ(detail::redBlackSweep(a, rhs, true, 3), detail::redBlackSweep(b, rhs, true, 3));
        EXPECT_EQ(a.u, b.u);
        std::fill(a.r.begin(), a.r.end(), -7.0);
        std::fill(b.r.begin(), b.r.end(), -7.0);
        detail::redBlackSweepThenResidual(a, rhs, 2, rhs ? 0.0 : 0.05);
        detail::redBlackSweepThenResidual(b, rhs, 2, rhs ? 0.0 : 0.05);
        EXPECT_EQ(a.u, b.u);
        EXPECT_EQ(a.r, b.r);
        const detail::RelativeResidual ra = detail::relativeResidual(a, 1e-3);
        const detail::RelativeResidual rb = detail::relativeResidual(b, 1e-3);
        EXPECT_EQ(ra.max, rb.max);
        EXPECT_EQ(ra.min_q, rb.min_q);
        EXPECT_EQ(ra.active.first, rb.active.first);
        EXPECT_EQ(ra.active.last, rb.active.last);
      }
    }
  }
}

// The finest level stores no right-hand side (it is 0): its residual passes, fused with the
// sweeps or not, give the bits of the same level with f = 0 stored.
TEST(LevelKernels, FinestLevelHoldsNoRightHandSide) {
  for (const auto& [w, h] : kSizes) {
    QLevel none = detail::makeFineLevel(
        testing::problemOf(testing::randomBlockMap(w, h, 0.15, 2, 5), 1.2, {0.6, 0.8}));
    EXPECT_TRUE(none.f.empty()) << w << "x" << h;
    std::mt19937_64 rng(static_cast<std::uint64_t>(w + h));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t i = 0; i < none.padded(); ++i) {
      if (none.mask[i] != 0.0) none.u[i] = unit(rng);
    }
    QLevel zero = none;
    zero.f.assign(zero.padded(), 0.0);
    for (double drop : {0.0, 0.05}) {
      QLevel a = none, b = zero;
      detail::redBlackSweepThenResidual(a, false, 2, drop);
      detail::redBlackSweepThenResidual(b, false, 2, drop);
      EXPECT_EQ(a.u, b.u) << w << "x" << h;
      EXPECT_EQ(a.r, b.r) << w << "x" << h;
      detail::residualOfRows(a, 1, h, drop);
      detail::residualOfRows(b, 1, h, drop);
      EXPECT_EQ(a.r, b.r) << w << "x" << h;
    }
  }
}

// The rows of the nodes still moving: every row holding a free reachable node whose relative
// residual is at least the mark, or whose q is not positive, lies between active.first and
// active.last, and those two rows hold one.
TEST(LevelKernels, RelativeResidualFindsTheRowsStillMoving) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      QLevel L = randomLevel(w, h, per_node, static_cast<std::uint64_t>(11 * w + h));
      for (double mark : {0.0, 0.05, 0.3, 1e9}) {
        int first = 1 << 30, last = -1;
        for (int py = 1; py <= L.h; ++py) {
          for (int px = 1; px <= L.w; ++px) {
            const std::size_t i = L.at(px, py);
            if (!L.reach[i]) continue;
            const bool moving =
                !(L.u[i] > 0.0) || !(std::abs(neighbourSum(L, i) - L.u[i]) / L.u[i] < mark);
            if (moving) {
              first = std::min(first, py);
              last = py;
            }
          }
        }
        const detail::RelativeResidual got = detail::relativeResidual(L, mark);
        EXPECT_EQ(got.active.first, first) << w << "x" << h << " mark " << mark;
        EXPECT_EQ(got.active.last, last) << w << "x" << h << " mark " << mark;
      }
    }
  }
}

TEST(LevelKernels, RelativeResidualAndChangeReportNaN) {
  QLevel L = randomLevel(33, 9, false, 5);
  L.prev = L.u;
  std::size_t free_node = 0;
  for (std::size_t i = 0; i < L.padded(); ++i) {
    if (L.reach[i] && L.node[i] == Node::Free) free_node = i;
  }
  ASSERT_NE(free_node, 0u);
  L.u[free_node - 1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(detail::relativeResidual(L).max));
  EXPECT_TRUE(std::isnan(detail::takeChange(L)));
  // The scalar path of maxRelativeResidual (taken where q is below 1e-290): the NaN stays the
  // result when nodes after it have residuals of their own.
  L.u[free_node - 1] = L.u[free_node];
  std::size_t early = 0;  // a free node read by its free right neighbour, early in the scan
  for (std::size_t i = 0; i + 1 < L.padded() && early == 0; ++i) {
    if (L.reach[i] && L.node[i] == Node::Free && L.reach[i + 1] && L.node[i + 1] == Node::Free) {
      early = i;
    }
  }
  ASSERT_NE(early, 0u);
  ASSERT_LT(early + 2, free_node - 1);
  L.u[early] = std::numeric_limits<double>::quiet_NaN();
  L.u[free_node] = 1e-300;  // the last free node: a large residual of its own
  EXPECT_TRUE(std::isnan(detail::maxRelativeResidual(L)));
}

TEST(LevelKernels, TakeChangeIsTheMaxUpdateAndCopies) {
  for (const auto& [w, h] : kSizes) {
    QLevel L = randomLevel(w, h, false, static_cast<std::uint64_t>(w * h));
    const auto old = L.u;
    L.prev = old;
    std::mt19937_64 rng(static_cast<std::uint64_t>(w));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    double want = 0.0;
    for (double& v : L.u) {
      const double d = unit(rng) * 1e-3;
      v += d;
      want = std::max(want, std::abs(d));
    }
    const double got = detail::takeChange(L);
    EXPECT_NEAR(got, want, 1e-15) << w << "x" << h;
    EXPECT_EQ(L.prev, L.u);
  }
}

// The post-smoothing pass that ends with both norms of a cycle gives the same u, prev, update
// norm, relative residual, counts, band and rows above as the sweeps, takeChange and
// relativeResidual one after the other; with zero and negative q (before any sweep) and NaN.
TEST(LevelKernels, SweepThenNormsEqualsSweepsAndNormsInTurn) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      QLevel start = randomLevel(w, h, per_node, static_cast<std::uint64_t>(7 * w + h));
      std::mt19937_64 rng(static_cast<std::uint64_t>(31 * w + h));
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      start.prev = start.u;
      for (std::size_t i = 0; i < start.padded(); ++i) {
        if (start.mask[i] == 0.0) continue;
        start.prev[i] += unit(rng) - 0.5;
        const double r = unit(rng);
        if (r < 0.05) start.u[i] = 0.0;
        if (r > 0.95) start.u[i] = -start.u[i];
      }
      for (int sweeps : {0, 1, 3, 4}) {
        for (bool nan : {false, true}) {
          QLevel fused = start;
          if (nan) fused.u[fused.at((w + 1) / 2, (h + 1) / 2)] = std::nan("");
          QLevel ref = fused;
          std::vector<int> rows_fused{-1}, rows_ref;
          const detail::CycleNorms c =
              detail::redBlackSweepThenNorms(fused, sweeps, 0.05, 0.02, &rows_fused);
          detail::relaxTimes<false>(ref, detail::Order::RedBlack, sweeps);
          const double update = detail::takeChange(ref);
          const detail::RelativeResidual rr = detail::relativeResidual(ref, 0.05, 0.02, &rows_ref);
          const std::string at = std::to_string(w) + "x" + std::to_string(h) + " sweeps " +
                                 std::to_string(sweeps) + (nan ? " NaN" : "");
          ASSERT_EQ(std::isnan(c.update), std::isnan(update)) << at;
          ASSERT_EQ(std::isnan(c.residual.max), std::isnan(rr.max)) << at;
          if (!nan) {
            EXPECT_EQ(c.update, update) << at;
            EXPECT_EQ(c.residual.max, rr.max) << at;
          }
          const std::size_t bytes = ref.padded() * sizeof(double);  // bits: NaN != NaN
          EXPECT_EQ(std::memcmp(fused.u.data(), ref.u.data(), bytes), 0) << at;
          EXPECT_EQ(std::memcmp(fused.prev.data(), ref.prev.data(), bytes), 0) << at;
          EXPECT_EQ(c.residual.underflowed, rr.underflowed) << at;
          EXPECT_EQ(c.residual.negative, rr.negative) << at;
          EXPECT_EQ(c.residual.above, rr.above) << at;
          EXPECT_EQ(c.residual.min_q, rr.min_q) << at;
          EXPECT_EQ(c.residual.active.first, rr.active.first) << at;
          EXPECT_EQ(c.residual.active.last, rr.active.last) << at;
          EXPECT_EQ(rows_fused, rows_ref) << at;
        }
      }
    }
  }
}

// f.template operator()<V>() for the vector type of every width that the kernels are built
// for (simd.hpp). Built here for the baseline, where GCC lowers the wider ones generically:
// the same results, as every lane does the same operations.
template <class F>
void forEachWidth(F&& f) {
  f.template operator()<detail::simd::Vec<2>>();
  f.template operator()<detail::simd::Vec<4>>();
  f.template operator()<detail::simd::Vec<8>>();
}

// Units in the last place of |x|: the spacing of doubles there.
double ulp(double x) {
  const double a = std::abs(x);
  return std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
}

TEST(LevelKernels, VectorLogIsWithinTwoUlpOfStdLog) {
  std::vector<double> xs = {1.0,
                            0.5,
                            2.0,
                            0.7071067811865475,
                            0.7071067811865476,
                            1.4142135623730950,
                            1.4142135623730951,
                            1.4142135623730954,
                            std::nextafter(1.0, 0.0),
                            std::nextafter(1.0, 2.0),
                            std::numeric_limits<double>::min(),
                            std::nextafter(std::numeric_limits<double>::min(), 0.0),
                            std::numeric_limits<double>::denorm_min(),
                            1e-310,
                            1e-300};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-744.0, 0.5);  // e^-744: subnormal
  std::uniform_real_distribution<double> near_one(-1e-6, 1e-6);
  for (int k = 0; k < 40000; ++k) xs.push_back(std::exp(exponent(rng)));
  for (int k = 0; k < 4000; ++k) xs.push_back(1.0 + near_one(rng));
  while (xs.size() % detail::simd::kMaxLanes != 0) xs.push_back(1.0);
  forEachWidth([&]<class V>() {
    constexpr int kLanes = detail::simd::kLanesIn<V>;
    for (std::size_t i = 0; i < xs.size(); i += kLanes) {
      const V got = detail::simd::log(detail::simd::load<V>(xs.data() + i));
      for (int k = 0; k < kLanes; ++k) {
        const double x = xs[i + static_cast<std::size_t>(k)], want = std::log(x);
        // std::log is within an ulp of the exact value; simd::log claims 2.
        ASSERT_LE(std::abs(got[k] - want), 3.0 * ulp(want)) << "x = " << x << ", " << kLanes;
      }
    }
  });
}

TEST(LevelKernels, VectorExpIsWithinTwoUlpOfStdExp) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> xs = {0.0,
                            -0.0,
                            1.0,
                            -1.0,
                            0.34657359027997264,
                            -0.34657359027997264,
                            709.0,
                            709.78,
                            -708.0,
                            -740.0,
                            -744.4,
                            -745.1,
                            1e-17,
                            -1e-17,
                            -1e-300};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> wide(-745.1, 709.7);  // below -708.4: subnormal
  std::uniform_real_distribution<double> near_zero(-1e-3, 1e-3);
  for (int k = 0; k < 40000; ++k) xs.push_back(wide(rng));
  for (int k = 0; k < 4000; ++k) xs.push_back(near_zero(rng));
  while (xs.size() % detail::simd::kMaxLanes != 0) xs.push_back(0.0);
  const std::vector<double> edges = {
      -kInf, -1e4, -1080.0, 710.0, 1e4, kInf, std::numeric_limits<double>::quiet_NaN(), 0.0};
  forEachWidth([&]<class V>() {
    constexpr int kLanes = detail::simd::kLanesIn<V>;
    for (std::size_t i = 0; i < xs.size(); i += kLanes) {
      const V got = detail::simd::exp(detail::simd::load<V>(xs.data() + i));
      for (int k = 0; k < kLanes; ++k) {
        const double x = xs[i + static_cast<std::size_t>(k)], want = std::exp(x);
        // std::exp is within an ulp of the exact value; simd::exp claims 2.
        ASSERT_LE(std::abs(got[k] - want), 3.0 * ulp(want)) << "x = " << x << ", " << kLanes;
      }
    }
    std::vector<double> got(edges.size());
    for (std::size_t i = 0; i < edges.size(); i += kLanes) {
      detail::simd::store(got.data() + i, detail::simd::exp(detail::simd::load<V>(&edges[i])));
    }
    for (int k = 0; k < 3; ++k) EXPECT_EQ(got[k], 0.0) << "x = " << edges[k];
    for (int k = 3; k < 6; ++k) EXPECT_EQ(got[k], kInf) << "x = " << edges[k];
    EXPECT_TRUE(std::isnan(got[6]));
    EXPECT_EQ(got[7], 1.0);
  });
}

// The lane helpers against their definitions, lane by lane, at every width.
TEST(LevelKernels, LaneHelpersAtEveryWidth) {
  namespace simd = detail::simd;
  forEachWidth([]<class V>() {
    constexpr int n = simd::kLanesIn<V>;
    std::vector<double> a(2 * n), b(n);
    for (int k = 0; k < 2 * n; ++k) a[k] = 10.0 + k;
    for (int k = 0; k < n; ++k) b[k] = 100.0 + k;
    const V lo = simd::load<V>(a.data()), hi = simd::load<V>(a.data() + n);
    const V nb = simd::load<V>(b.data());
    const V evens = simd::shuffle<simd::Evens>(lo, hi), odds = simd::shuffle<simd::Odds>(lo, hi);
    const V left = simd::shuffle<simd::ShiftIn<1>>(nb, lo);
    const V right = simd::shuffle<simd::ShiftOut>(lo, nb);
    const V low = simd::shuffle<simd::Interleave<false>>(lo, nb);
    const V high = simd::shuffle<simd::Interleave<true>>(lo, nb);
    const V last = simd::shuffle<simd::Last>(lo, lo);
    const V even = simd::evenLanes<V>(), iota = simd::iota<V>();
    std::vector<unsigned char> bytes(n);
    for (int k = 0; k < n; ++k) bytes[k] = static_cast<unsigned char>(k % 3 == 0 ? 0 : 7 * k + 1);
    const auto flags = simd::loadFlags<V>(bytes.data());
    const auto values = simd::loadBytes<V>(bytes.data());
    for (int k = 0; k < n; ++k) {
      SCOPED_TRACE(::testing::Message() << n << " lanes, lane " << k);
      EXPECT_EQ(evens[k], a[2 * k]);
      EXPECT_EQ(odds[k], a[2 * k + 1]);
      EXPECT_EQ(left[k], k == 0 ? b[n - 1] : a[k - 1]);
      EXPECT_EQ(right[k], k == n - 1 ? b[0] : a[k + 1]);
      EXPECT_EQ(low[k], k % 2 == 0 ? a[k / 2] : b[k / 2]);
      EXPECT_EQ(high[k], k % 2 == 0 ? a[n / 2 + k / 2] : b[n / 2 + k / 2]);
      EXPECT_EQ(last[k], a[n - 1]);
      EXPECT_EQ(even[k], k % 2 == 0 ? 1.0 : 0.0);
      EXPECT_EQ(iota[k], k);
      EXPECT_EQ(flags[k], bytes[k] != 0 ? -1 : 0);
      EXPECT_EQ(values[k], bytes[k]);
    }
    EXPECT_FALSE(simd::anyLane(flags == 5));
    EXPECT_TRUE(simd::anyLane(flags == 0));
  });
}

// hbvp::maxRelativeResidual as plain scalar loops: every free cell with a finite ln q.
double scalarLogResidual(const Problem& pb, const Grid<double>& l) {
  const int w = pb.width(), h = pb.height();
  auto at = [&](int x, int y) {
    return (x < 0 || y < 0 || x >= w || y >= h) ? -std::numeric_limits<double>::infinity()
                                                : l(x, y);
  };
  double worst = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (pb.nodes(x, y) != Node::Free || !std::isfinite(l(x, y))) continue;
      const Stencil s = pb.stencil(x, y);
      const double c = l(x, y);
      const double sum = s.left * std::exp(at(x - 1, y) - c) +
                         s.right * std::exp(at(x + 1, y) - c) + s.up * std::exp(at(x, y - 1) - c) +
                         s.down * std::exp(at(x, y + 1) - c);
      worst = std::max(worst, std::abs(sum - 1.0));
    }
  }
  return worst;
}

TEST(LevelKernels, LogResidualMatchesTheScalarLoops) {
  for (const auto& [w, h] : kSizes) {
    for (bool per_node : {false, true}) {
      const auto seed = static_cast<std::uint64_t>(7 * w + h);
      Problem pb =
          testing::problemOf(testing::randomBlockMap(w, h, 0.15, 2, seed), 1.2, {0.6, 0.8});
      if (per_node) pb.direction_field = Grid<Vec2>(w, h, Vec2{0.0, -1.0});
      // ln q falling away from the corner, with noise, some free cells cut off (-inf) and the
      // cell of largest residual anywhere, borders included.
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> noise(-0.2, 0.2);
      std::uniform_int_distribution<int> cut(0, 19);
      Grid<double> l(w, h, -std::numeric_limits<double>::infinity());
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          if (pb.nodes(x, y) == Node::Goal) l(x, y) = 0.0;
          if (pb.nodes(x, y) == Node::Free && cut(rng) != 0) l(x, y) = -0.5 * (x + y) + noise(rng);
        }
      }
      const double want = scalarLogResidual(pb, l);
      EXPECT_NEAR(detail::logRelativeResidual(pb, l), want, 1e-14 * std::max(1.0, want))
          << w << " x " << h << (per_node ? ", per-cell direction" : "");
      // A NaN read by a free cell is the result, wherever it lies; a NaN of the cell itself is
      // skipped like an unreached cell.
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x + 1 < w; ++x) {
          if (pb.nodes(x, y) != Node::Free || !std::isfinite(l(x, y))) continue;
          Grid<double> bad = l;
          bad(x + 1, y) = std::numeric_limits<double>::quiet_NaN();
          EXPECT_TRUE(std::isnan(detail::logRelativeResidual(pb, bad))) << x << ", " << y;
        }
      }
    }
  }
}

TEST(LevelKernels, ToFieldIsLnQOnReachedCells) {
  for (const auto& [w, h] : kSizes) {
    QLevel L = randomLevel(w, h, false, static_cast<std::uint64_t>(5 * w + h));
    // Some reached nodes underflowed to 0, some overshot below 0, some are subnormal.
    int k = 0;
    for (std::size_t i = 0; i < L.padded(); ++i) {
      if (L.node[i] != Node::Free) continue;
      if (k % 7 == 3) L.u[i] = 0.0;
      if (k % 11 == 5) L.u[i] = -1e-9;
      if (k % 13 == 2) L.u[i] = 3e-320;
      ++k;
    }
    const Field f = detail::toField(L);
    ASSERT_EQ(f.width(), w);
    ASSERT_EQ(f.height(), h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = L.at(x + 1, y + 1);
        const double got = f.log_q(x, y);
        if (L.node[i] == Node::Goal) {
          EXPECT_EQ(got, 0.0);
        } else if (!L.reach[i] || !(L.u[i] > 0.0)) {
          EXPECT_EQ(got, -std::numeric_limits<double>::infinity()) << x << "," << y;
        } else {
          const double want = std::log(L.u[i]);
          EXPECT_LE(std::abs(got - want), 3.0 * ulp(want)) << x << "," << y;
        }
      }
    }
  }
}

// The warm start's u from a field: e^(min(ln q, 0) - ln g) on free nodes, within 2 ulp of
// std::exp (relative 1e-12 with a gauge, whose ln g is summed in another order), fixed nodes
// untouched; -inf gives 0, ln q > 0 gives q = 1.
TEST(LevelKernels, StartFromFieldIsEOfLnQOnFreeNodes) {
  for (const bool gauged : {false, true}) {
    for (const auto& [w, h] : kSizes) {
      QLevel L = randomLevel(w, h, false, static_cast<std::uint64_t>(3 * w + h));
      if (gauged) L.gauge = {0.37, -0.21, w / 2.0 + 1.0, h / 2.0 + 1.0};
      Field f{Grid<double>(w, h, 0.0)};
      std::mt19937_64 rng(static_cast<std::uint64_t>(w * h + 1));
      std::uniform_real_distribution<double> lnq(-760.0, 0.5);
      int k = 0;
      for (double& v : f.log_q.values()) {
        v = k % 9 == 4 ? -std::numeric_limits<double>::infinity() : lnq(rng);
        ++k;
      }
      const std::vector<double> before(L.u.begin(), L.u.end());
      detail::startFromField(L, f);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const std::size_t i = L.at(x + 1, y + 1);
          if (L.mask[i] == 0.0) {
            EXPECT_EQ(L.u[i], before[i]) << x << "," << y;
            continue;
          }
          const double want =
              std::exp(std::min(f.log_q(x, y), 0.0) - L.gauge.logAt(x + 1.0, y + 1.0));
          const double tol = std::max(gauged ? 1e-12 * want : 0.0, 2.0 * ulp(want));
          EXPECT_LE(std::abs(L.u[i] - want), tol) << x << "," << y << " gauged " << gauged;
        }
      }
    }
  }
}

TEST(LevelKernels, ReachabilityMatchesTheProblemsFloodFill) {
  // Dense blocks leave pockets cut off from the goal; two goals, one of them in a pocket of
  // its own on some seeds.
  // Then sparse blocks on narrow maps: long free runs, read eight nodes a word, and rows
  // narrower than a word.
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const bool dense = seed <= 12;
    const int w = dense ? 20 + static_cast<int>(seed) * 7 : static_cast<int>(seed) - 12;
    const int h = dense ? 9 + static_cast<int>(seed) * 3 : 11;
    Problem pb =
        testing::problemOf(testing::randomBlockMap(w, h, dense ? 0.45 : 0.1, dense ? 3 : 2, seed));
    pb.nodes(static_cast<int>(seed) % w, h - 1) = Node::Goal;
    const QLevel L = detail::makeFineLevel(pb);
    const Grid<std::uint8_t> want = reachableFromGoals(pb);
    long long reached = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = L.at(x + 1, y + 1);
        const bool free_reached = want(x, y) != 0 && pb.nodes(x, y) == Node::Free;
        ASSERT_EQ(L.reach[i] != 0, free_reached) << "seed " << seed << " at " << x << "," << y;
        reached += free_reached;
      }
    }
    EXPECT_GT(reached, 0) << "seed " << seed;
  }
}

TEST(LevelKernels, LevelArraysOfTwoMiBAndMoreAreHugePageAligned) {
  for (const std::size_t n : {std::size_t{10}, std::size_t{100000}, std::size_t{131072},
                              std::size_t{400000}, std::size_t{3000000}}) {
    detail::LevelArray<double> a(n, 1.5);
    const auto address = reinterpret_cast<std::uintptr_t>(a.data());
    if (n * sizeof(double) >= (std::size_t{2} << 20)) {
      EXPECT_EQ(address % (std::size_t{2} << 20), 0u) << n;
    }
    a.resize(2 * n, 2.5);  // reallocates: the old block is freed with its own size
    EXPECT_EQ(a[n - 1], 1.5);
    EXPECT_EQ(a[2 * n - 1], 2.5);
    const detail::LevelArray<double> copy = a;
    EXPECT_EQ(copy, a);
  }
}

// Arrays from 16 KiB to just under 2 MiB share 2 MiB slabs (level_memory.cpp): each is
// 64-byte aligned, none overlaps another, contents survive the allocation and release of
// others, and the memory of freed slabs is reused. (Under AddressSanitizer every array has an
// allocation of its own, so that its bounds are checked.)
TEST(LevelKernels, SlabArraysAreDisjointAlignedAndReused) {
  std::mt19937 rng(9);
  std::vector<detail::LevelArray<std::uint32_t>> live;
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 60; ++k) {
      const std::size_t n = 4096 + rng() % 520000;  // 16 KiB .. about 2 MiB of uint32
      live.emplace_back(n, static_cast<std::uint32_t>(live.size()));
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(live.back().data()) % 64, 0u) << n;
    }
    // Free every other array, then check what remains and that no two arrays overlap.
    for (std::size_t i = live.size(); i-- > 0;) {
      if (i % 2 == 1) live.erase(live.begin() + static_cast<std::ptrdiff_t>(i));
    }
    std::vector<std::pair<std::uintptr_t, std::uintptr_t>> spans;
    for (const auto& a : live) {
      const auto b = reinterpret_cast<std::uintptr_t>(a.data());
      spans.push_back({b, b + a.size() * sizeof(std::uint32_t)});
      EXPECT_EQ(std::count(a.begin(), a.end(), a.front()), static_cast<std::ptrdiff_t>(a.size()));
    }
    std::sort(spans.begin(), spans.end());
    for (std::size_t i = 1; i < spans.size(); ++i) EXPECT_LE(spans[i - 1].second, spans[i].first);
  }
}

}  // namespace
}  // namespace hbvp
