// The exact tree solver (src/exact/log_tree.cpp): free space without loops (perfect mazes)
// solved by elimination along the tree, in log space. Checked against Eigen's SparseLU where q
// is representable, and against closed forms of 1-wide corridors where q lies far below
// double's range; loops are rejected; the default solver takes this path and says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "exact/log_tree.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "solve_oracle.hpp"
#include "test_field_checks.hpp"
#include "test_logspace_util.hpp"
#include "test_mazes.hpp"

namespace hbvp {
namespace {

// A perfect maze: corridors one cell wide, the free cells form a tree.
OccupancyMap perfectMaze(int cw, int ch, unsigned seed) {
  return testutil::wideMaze(cw, ch, 1, seed);
}

using testutil::withGoals;

std::optional<Solution> tree(const Problem& pb, const SolverOptions& so = {}) {
  detail::TreeScratch scratch;
  return detail::solveLogTree(pb, so, scratch);
}

// ln sinh(x) for x > 0, without overflow.
double logSinh(double x) {
  return x - std::log(2.0) + std::log1p(-std::exp(-2.0 * x));
}

// The cells of a 1-wide corridor of length `n` along row 1 of an (n + 2) x 3 map.
OccupancyMap corridor(int n) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(n + 2, 3, Occupancy::Obstacle);
  for (int x = 0; x < n + 2; ++x) m.cells[{x, 1}] = Occupancy::Free;
  return m;
}

void expectExactField(const Problem& pb, const Solution& s) {
  EXPECT_TRUE(s.report.converged());
  EXPECT_LE(s.report.max_relative_residual, 1e-11);
  // The solver's own one-exp-per-cell residual is the library's four-exp one.
  EXPECT_NEAR(s.report.max_relative_residual, maxRelativeResidual(pb, s.field), 1e-13);
  EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
  testutil::expectInfExactlyAtCutCells(pb, s.field);
}

TEST(LogTree, PerfectMazesMatchSparseLu) {
  const OccupancyMap m = perfectMaze(14, 10, 3);  // 29 x 21, 279 free cells
  for (const double eps : {0.0, 0.5, 1.5}) {
    SCOPED_TRACE("eps " + std::to_string(eps));
    const Problem pb = withGoals(m, {{13, 9}}, eps, {0.6, 0.8});
    const std::optional<Solution> s = tree(pb);
    ASSERT_TRUE(s.has_value());
    expectExactField(pb, *s);
    const Grid<double> q = testing::directSolveQ(pb);
    int compared = 0;
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        if (pb.nodes(x, y) != Node::Free || !(q(x, y) > 1e-250)) continue;
        EXPECT_NEAR(s->field.log_q(x, y), std::log(q(x, y)), 1e-9) << x << "," << y;
        ++compared;
      }
    }
    EXPECT_GT(compared, 200);
  }
}

TEST(LogTree, PerCellDirectionsMatchSparseLu) {
  const OccupancyMap m = perfectMaze(9, 7, 11);
  Problem pb = withGoals(m, {{1, 1}, {17, 13}}, 1.2);  // two goals: beta terms
  testutil::setTurningDirections(pb);
  const std::optional<Solution> s = tree(pb);
  ASSERT_TRUE(s.has_value());
  expectExactField(pb, *s);
  const Grid<double> q = testing::directSolveQ(pb);
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (pb.nodes(x, y) == Node::Free) {
        EXPECT_NEAR(s->field.log_q(x, y), std::log(q(x, y)), 1e-9) << x << "," << y;
      }
    }
  }
}

// A dead-end corridor of n cells behind a goal: q_k = q_{k-1} / 4 + q_{k+1} / 4, q_0 = 1,
// q_{n+1} = 0, so q_k = sinh((n + 1 - k) lambda) / sinh((n + 1) lambda), cosh lambda = 2.
// At n = 3000 the dead end holds ln q = -3951, far below double's range.
TEST(LogTree, DeadEndCorridorFollowsTheClosedFormBelowUnderflow) {
  const int n = 3000;
  const Problem pb = withGoals(corridor(n), {{0, 1}});
  const std::optional<Solution> s = tree(pb);
  ASSERT_TRUE(s.has_value());
  expectExactField(pb, *s);
  const double lambda = std::acosh(2.0);
  double worst = 0.0;
  for (int k = 1; k <= n + 1; ++k) {
    const double exact = logSinh((n + 2 - k) * lambda) - logSinh((n + 2) * lambda);
    worst = std::max(worst, std::abs(s->field.log_q(k, 1) - exact) / std::abs(exact));
  }
  EXPECT_LT(s->field.log_q(n + 1, 1), -3900.0);
  EXPECT_LT(worst, 1e-12);
}

// Goals at both ends of a corridor (one tree, two goal contacts: the beta terms of the
// elimination): q_k = [sinh((n + 1 - k) lambda) + sinh(k lambda)] / sinh((n + 1) lambda).
TEST(LogTree, CorridorBetweenTwoGoalsFollowsTheClosedForm) {
  const int n = 2999;
  const Problem pb = withGoals(corridor(n), {{0, 1}, {n + 1, 1}});
  const std::optional<Solution> s = tree(pb);
  ASSERT_TRUE(s.has_value());
  expectExactField(pb, *s);
  const double lambda = std::acosh(2.0);
  double worst = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double a = logSinh((n + 1 - k) * lambda), b = logSinh(k * lambda);
    const double exact =
        std::max(a, b) + std::log1p(std::exp(-std::abs(a - b))) - logSinh((n + 1) * lambda);
    worst = std::max(worst, std::abs(s->field.log_q(k, 1) - exact) / std::abs(exact));
  }
  EXPECT_LT(s->field.log_q((n + 1) / 2, 1), -1900.0);
  EXPECT_LT(worst, 1e-12);
}

TEST(LogTree, LoopsAreRejected) {
  OccupancyMap room;
  room.cells = Grid<Occupancy>(12, 9, Occupancy::Free);
  EXPECT_FALSE(tree(withGoals(room, {{3, 3}})).has_value());
  // A ring corridor one cell wide, the goal next to it: no 2 x 2 block of free cells, but a
  // loop.
  OccupancyMap ring;
  ring.cells = Grid<Occupancy>(9, 7, Occupancy::Obstacle);
  for (int x = 2; x <= 7; ++x) ring.cells[{x, 1}] = ring.cells[{x, 5}] = Occupancy::Free;
  for (int y = 1; y <= 5; ++y) ring.cells[{2, y}] = ring.cells[{7, y}] = Occupancy::Free;
  ring.cells[{1, 3}] = Occupancy::Free;
  const Problem pb = withGoals(ring, {{1, 3}});
  EXPECT_FALSE(tree(pb).has_value());
  const Solution s = solve(pb);
  EXPECT_EQ(s.report.note.find("tree"), std::string::npos) << s.report.note;
  // With the goal on the ring, the free cells are a path again: a tree.
  EXPECT_TRUE(tree(withGoals(ring, {{2, 3}})).has_value());
}

TEST(LogTree, CutOffCellsStayMinusInfinity) {
  const OccupancyMap m = perfectMaze(8, 6, 5);
  // Two more columns, with a free cell walled in on all four sides: not reachable.
  OccupancyMap wider;
  wider.cells = Grid<Occupancy>(m.cells.width() + 2, m.cells.height(), Occupancy::Obstacle);
  for (int y = 0; y < m.cells.height(); ++y)
    for (int x = 0; x < m.cells.width(); ++x) wider.cells[{x, y}] = m.cells[{x, y}];
  wider.cells[{m.cells.width() + 1, 3}] = Occupancy::Free;
  const Problem pb = withGoals(wider, {{1, 1}});
  const std::optional<Solution> s = tree(pb);
  ASSERT_TRUE(s.has_value());
  expectExactField(pb, *s);
  EXPECT_EQ(s->field.log_q(m.cells.width() + 1, 3), -std::numeric_limits<double>::infinity());
}

TEST(LogTree, ToleranceBelowRoundingIsLeftToTheIterativePaths) {
  const Problem pb = withGoals(perfectMaze(6, 6, 2), {{1, 1}});
  SolverOptions tight;
  tight.tolerance = 1e-300;
  EXPECT_FALSE(tree(pb, tight).has_value());
  SolverOptions update;  // the paper's criterion: an exact field has no update left
  update.criterion = StopCriterion::UpdateMaxNorm;
  const std::optional<Solution> s = tree(pb, update);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->report.residual, 0.0);
}

TEST(LogTree, TheDefaultSolverTakesItAndSaysSo) {
  const Problem pb = withGoals(perfectMaze(30, 20, 7), {{31, 21}}, 1.0);
  const Solution s = solve(pb);
  EXPECT_NE(s.report.note.find("tree"), std::string::npos) << s.report.note;
  EXPECT_EQ(s.report.path, SolvePath::ExactTree);

  expectExactField(pb, s);
  // A kept Solver, cold and warm, gives the same field bit for bit.
  Solver solver{SolverOptions{}};
  const Solution kept = solver.solve(pb);
  const Solution warm = solver.solve(pb, s.field);
  EXPECT_EQ(kept.field.log_q.values(), s.field.log_q.values());
  EXPECT_EQ(warm.field.log_q.values(), s.field.log_q.values());
  // Off: the iterative paths, to their tolerance.
  SolverOptions off;
  off.hbvp.tree_solve = false;
  const Solution it = solve(pb, off);
  EXPECT_NE(it.report.path, SolvePath::ExactTree);
  EXPECT_EQ(it.report.note.find("tree"), std::string::npos) << it.report.note;
  EXPECT_TRUE(it.report.converged());
  for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
    const double a = s.field.log_q.values()[i], b = it.field.log_q.values()[i];
    if (std::isfinite(a)) {
      ASSERT_NEAR(a, b, 1e-4 * std::max(1.0, std::abs(a))) << i;
    }
  }
}

}  // namespace
}  // namespace hbvp
