// The default Method::Hbvp chooses its path: the q-space FMG where q stays far above
// underflow, the log-space solver where the attempt gives up. Both must meet the same
// stopping rule, give the same field, and say which one ran. No files on disk.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <string>

#include "hbvp/environment.hpp"
#include "hbvp/path.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "test_field_checks.hpp"
#include "test_logspace_util.hpp"

namespace hbvp {
namespace {

Problem environment(int n, double eps) {
  EnvironmentOptions eo;
  eo.width = n;
  eo.height = n;
  eo.seed = 1000 * static_cast<std::uint64_t>(n);
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  return makeProblem(randomEnvironment(eo), {}, po);
}

/// A 1-wide corridor snaking through a (2k+1) x (2k+1) box, the goal at one end: q falls by
/// about e^-1.317 per cell (eps = 0), so it underflows double after some 540 cells.
Problem serpentine(int k) {
  const int n = 2 * k + 1;
  OccupancyMap m;
  m.cells = Grid<Occupancy>(n, n, Occupancy::Obstacle);
  for (int row = 0; row < k; ++row) {
    const int y = 2 * row + 1;
    for (int x = 1; x < n - 1; ++x) m.cells[{x, y}] = Occupancy::Free;
    if (row + 1 < k) m.cells[{row % 2 == 0 ? n - 2 : 1, y + 1}] = Occupancy::Free;
  }
  const Cell goal{1, 1};
  return makeProblem(m, std::span<const Cell>(&goal, 1));
}

void expectComplete(const Problem& pb, const Solution& s) {
  EXPECT_TRUE(s.report.converged()) << toString(s.report.reason) << ": " << s.report.note;
  EXPECT_LE(s.report.max_relative_residual, SolverOptions{}.tolerance);
  EXPECT_NEAR(s.report.max_relative_residual, maxRelativeResidual(pb, s.field), 1e-12);
  EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
  const ValidityReport v = checkValidity(pb, s.field);
  EXPECT_EQ(v.valid_cells, v.reachable_cells);
  testutil::expectInfExactlyAtCutCells(pb, s.field);
}

TEST(DefaultSolver, OpenEnvironmentsTakeTheLinearPathAndAgreeWithLogSpace) {
  for (const int n : {65, 129, 257}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Problem pb = environment(n, 0.0);
    const Solution fast = solve(pb);
    EXPECT_TRUE(fast.report.linear_path) << fast.report.note;
    EXPECT_FALSE(fast.report.warm_started);
    EXPECT_EQ(fast.report.method, Method::Hbvp);
    EXPECT_GE(fast.report.levels, 3);
    expectComplete(pb, fast);

    SolverOptions log_only;
    log_only.multigrid.linear_first = false;
    const Solution slow = solve(pb, log_only);
    EXPECT_FALSE(slow.report.linear_path);
    expectComplete(pb, slow);
    // Two fields with relative residuals <= 1e-6 differ by little in ln q.
    double worst = 0.0;
    for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
      const double a = fast.field.log_q.values()[i], b = slow.field.log_q.values()[i];
      if (std::isfinite(a)) worst = std::max(worst, std::abs(a - b));
    }
    EXPECT_LT(worst, 1e-3);
  }
}

TEST(DefaultSolver, UnderflowFallsBackToLogSpaceAndSaysSo) {
  const Problem pb = serpentine(30);  // a corridor of about 30 x 59 = 1800 cells
  SolverOptions so;
  so.multigrid.tree_solve = false;  // a corridor is a tree (test_log_tree)
  const Solution s = solve(pb, so);
  EXPECT_FALSE(s.report.linear_path);
  EXPECT_NE(s.report.note.find("underflow"), std::string::npos) << s.report.note;
  EXPECT_NE(s.report.note.find("log space"), std::string::npos) << s.report.note;
  expectComplete(pb, s);
  // The far end lies far below double's range: ln q < -709.
  double lowest = 0.0;
  for (const double l : s.field.log_q.values())
    if (std::isfinite(l)) lowest = std::min(lowest, l);
  EXPECT_LT(lowest, -1000.0);
}

TEST(DefaultSolver, LinearFirstOffOrUpdateCriterionUseLogSpace) {
  const Problem pb = environment(65, 0.0);
  SolverOptions off;
  off.multigrid.linear_first = false;
  EXPECT_FALSE(solve(pb, off).report.linear_path);
  SolverOptions update;
  update.criterion = StopCriterion::UpdateMaxNorm;
  update.tolerance = 1e-9;
  const Solution s = solve(pb, update);
  EXPECT_FALSE(s.report.linear_path);
  EXPECT_TRUE(s.report.converged());
}

TEST(DefaultSolver, PerturbedFieldsAreCompleteOnEitherPath) {
  for (const double eps : {0.5, 1.5}) {
    SCOPED_TRACE("eps = " + std::to_string(eps));
    const Problem pb = environment(129, eps);
    expectComplete(pb, solve(pb));
  }
}

TEST(DefaultSolver, WarmStartKeepsThePathOfTheColdSolve) {
  // Open map: the previous field is within double's range, so V-cycles in q-space from it.
  EnvironmentOptions eo;
  eo.width = eo.height = 129;
  eo.seed = 129000;
  OccupancyMap m = randomEnvironment(eo);
  const Problem before = makeProblem(m, {});
  const Solution first = solve(before);
  ASSERT_TRUE(first.report.linear_path);
  int changed = 0;  // a 5x5 obstacle on free cells near the centre
  for (int y = 60; y < 65; ++y)
    for (int x = 60; x < 65; ++x)
      if (m.cells[{x, y}] == Occupancy::Free) {
        m.cells[{x, y}] = Occupancy::Obstacle;
        ++changed;
      }
  ASSERT_GT(changed, 0);
  const Problem after = makeProblem(m, {});
  const Solution warm = solve(after, {}, first.field);
  EXPECT_TRUE(warm.report.warm_started) << warm.report.note;
  EXPECT_TRUE(warm.report.linear_path);
  expectComplete(after, warm);
  const Solution cold = solve(after);
  double worst = 0.0;
  for (std::size_t i = 0; i < after.nodes.size(); ++i) {
    const double a = warm.field.log_q.values()[i], b = cold.field.log_q.values()[i];
    if (std::isfinite(a)) worst = std::max(worst, std::abs(a - b));
  }
  EXPECT_LT(worst, 1e-3);

  // Maze: the previous field lies below double's range, so the warm start stays in log space.
  // (A corridor is a tree, which the default solves exactly, warm or cold: off here.)
  const Problem maze = serpentine(30);
  SolverOptions no_tree;
  no_tree.multigrid.tree_solve = false;
  const Solution m0 = solve(maze, no_tree);
  const Solution m1 = solve(maze, no_tree, m0.field);
  EXPECT_FALSE(m1.report.linear_path);
  EXPECT_TRUE(m1.report.warm_started) << m1.report.note;
  expectComplete(maze, m1);
}

TEST(DefaultSolver, TimeLimitStopsTheAttempt) {
  const Problem pb = environment(257, 0.0);
  SolverOptions so;
  so.time_limit_s = 1e-6;
  const Solution s = solve(pb, so);
  EXPECT_EQ(s.report.reason, StopReason::TimeLimit);
  for (const double l : s.field.log_q.values()) ASSERT_FALSE(std::isnan(l));
}

}  // namespace
}  // namespace hbvp
