// Work-list relaxation of the solution level (qspace/worklist_relaxation.hpp) and its use at the
// end of the default solver's q-space cycles (PaperMultigridOptions::leftover_relaxation). Core
// tests: no files on disk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hbvp/solver.hpp"
#include "qspace/q_level.hpp"
#include "qspace/relax.hpp"
#include "qspace/worklist_relaxation.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using detail::QLevel;

// |sum w u_nb - u_c| / u_c of node i, from the level's weights, in plain loops.
double relativeResidualAt(const QLevel& L, std::size_t i) {
  const std::size_t s = static_cast<std::size_t>(L.stride);
  const double wl = L.uniform ? L.s.left : L.wl[i], wr = L.uniform ? L.s.right : L.wr[i];
  const double wu = L.uniform ? L.s.up : L.wu[i], wd = L.uniform ? L.s.down : L.wd[i];
  const double sum = wl * L.u[i - 1] + wr * L.u[i + 1] + wu * L.u[i - s] + wd * L.u[i + s];
  return std::abs(sum - L.u[i]) / L.u[i];
}

// The solution level of a random block map, relaxed close to its solution, then `kicked`
// reachable nodes scaled by 1.05: a level whose shortfall is a few nodes.
QLevel nearlySolved(int w, int h, bool per_node, std::uint64_t seed, int kicked) {
  Problem pb = testing::problemOf(testing::randomBlockMap(w, h, 0.15, 2, seed), 0.8, {0.6, 0.8});
  if (per_node) {
    pb.direction_field = Grid<Vec2>(w, h);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
    for (Vec2& v : pb.direction_field.values()) {
      const double a = angle(rng);
      v = {std::cos(a), std::sin(a)};
    }
  }
  QLevel L = detail::makeFineLevel(pb);
  for (int k = 0; k < 3000; ++k) detail::redBlackSweep(L, false, false);
  std::vector<std::size_t> reachable;
  for (std::size_t i = 0; i < L.padded(); ++i) {
    if (L.reach[i] != 0) reachable.push_back(i);
  }
  std::mt19937_64 rng(seed + 5);
  for (int k = 0; k < kicked && !reachable.empty(); ++k) {
    L.u[reachable[rng() % reachable.size()]] *= 1.05;
  }
  return L;
}

TEST(WorklistRelaxation, DrainedLeavesEveryNodeBelowTheThreshold) {
  constexpr double kThreshold = 1e-4;
  int drained = 0;
  for (const bool per_node : {false, true}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      QLevel L = nearlySolved(48, 37, per_node, seed, 6);
      std::vector<int> rows;
      const detail::RelativeResidual before =
          detail::relativeResidual(L, std::numeric_limits<double>::infinity(), kThreshold, &rows);
      ASSERT_GT(before.above, 0) << "seed " << seed;
      detail::WorklistScratch scratch;
      const detail::WorklistOutcome out =
          detail::relaxAboveThreshold(L, rows, kThreshold, 1 << 20, scratch);
      EXPECT_EQ(out.seeds, before.above) << "seed " << seed;
      EXPECT_GE(out.relaxations, out.seeds);
      ASSERT_TRUE(out.drained) << "seed " << seed << " per_node " << per_node;
      ++drained;
      for (std::size_t i = 0; i < L.padded(); ++i) {
        if (L.reach[i] == 0) continue;
        ASSERT_GT(L.u[i], 0.0);
        EXPECT_LT(relativeResidualAt(L, i), kThreshold) << "node " << i << " seed " << seed;
      }
      EXPECT_LT(detail::relativeResidual(L).max, kThreshold);
    }
  }
  EXPECT_EQ(drained, 8);
}

TEST(WorklistRelaxation, AnAttemptThatDoesNotDrainChangesNothing) {
  constexpr double kThreshold = 1e-6;
  for (const bool per_node : {false, true}) {
    const QLevel start = nearlySolved(48, 37, per_node, 3, 12);
    std::vector<int> rows;
    const detail::RelativeResidual rr =
        detail::relativeResidual(start, std::numeric_limits<double>::infinity(), kThreshold, &rows);
    ASSERT_GT(rr.above, 1);
    detail::WorklistScratch scratch;
    // As many updates as seeds: each update pushes neighbours over 1e-6, so the queue outlasts
    // the budget.
    QLevel L = start;
    const detail::WorklistOutcome out =
        detail::relaxAboveThreshold(L, rows, kThreshold, rr.above, scratch);
    EXPECT_FALSE(out.drained);
    EXPECT_EQ(out.relaxations, rr.above);
    EXPECT_EQ(L.u, start.u) << "per_node " << per_node;
    // More seeds than the budget: no update at all.
    const detail::WorklistOutcome none =
        detail::relaxAboveThreshold(L, rows, kThreshold, rr.above - 1, scratch);
    EXPECT_FALSE(none.drained);
    EXPECT_EQ(none.relaxations, 0);
    EXPECT_EQ(L.u, start.u);
    // A drained attempt undone: the level as it was, bit for bit.
    const detail::WorklistOutcome full =
        detail::relaxAboveThreshold(L, rows, kThreshold, 1 << 22, scratch);
    ASSERT_TRUE(full.drained);
    EXPECT_NE(L.u, start.u);
    detail::undoRelaxations(L, scratch);
    EXPECT_EQ(L.u, start.u);
  }
}

// The default solver with and without leftover_relaxation, on generated maps: the relaxations
// end solves early and the field still meets the tolerance everywhere; where they end none, the
// attempts they made leave the very same field.
TEST(LeftoverRelaxation, EndsSolvesEarlyOnlyWhereEveryCellMeetsTheTolerance) {
  int finished = 0;
  for (const double tolerance : {1e-3, 1e-6}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const Problem pb = testing::problemOf(testing::randomBlockMap(257, 193, 0.3, 6, seed));
      SolverOptions on;
      on.tolerance = tolerance;
      SolverOptions off = on;
      off.hbvp.leftover_relaxation = false;
      const Solution a = solve(pb, on);
      const Solution b = solve(pb, off);
      ASSERT_TRUE(a.report.converged() && b.report.converged()) << "seed " << seed;
      EXPECT_LE(a.report.max_relative_residual, tolerance) << "seed " << seed;
      EXPECT_EQ(a.report.path, b.report.path);
      if (a.report.local_relaxations > 0) {
        ++finished;
        EXPECT_LT(a.report.iterations, b.report.iterations) << "seed " << seed;
      } else {
        EXPECT_EQ(a.report.iterations, b.report.iterations) << "seed " << seed;
        EXPECT_EQ(a.field.log_q.values(), b.field.log_q.values()) << "seed " << seed;
      }
      EXPECT_EQ(b.report.local_relaxations, 0);
    }
  }
  EXPECT_GT(finished, 0);
}

}  // namespace
}  // namespace hbvp
