// Core tests of the log-space solvers (Method::Hbvp default and Method::LogGs). No files.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "solve_oracle.hpp"
#include "test_logspace_util.hpp"

namespace hbvp {
namespace {

OccupancyMap randomMap(int w, int h, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  for (auto& c : m.cells.values()) c = u(rng) < density ? Occupancy::Obstacle : Occupancy::Free;
  return m;
}

Problem problemFor(const OccupancyMap& map, Cell goal, double eps, Vec2 v) {
  OccupancyMap m = map;
  m.cells[goal] = Occupancy::Free;
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  po.perturbation.direction = v;
  return makeProblem(m, std::span<const Cell>(&goal, 1), po);
}

// Oracle: ln q from a sparse direct solve of eq. (2) in double (small maps only); cells cut off
// from every goal have q = 0 there, so -inf here.
Grid<double> directLogQ(const Problem& pb) {
  Grid<double> l = testing::directSolveQ(pb);
  for (double& v : l.values()) v = std::log(v);
  return l;
}

void expectMatches(const Grid<double>& ref, const Field& f, double rel) {
  ASSERT_EQ(ref.width(), f.width());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double r = ref.values()[i], v = f.log_q.values()[i];
    if (std::isinf(r)) {
      EXPECT_TRUE(std::isinf(v) && v < 0) << "cell " << i;
    } else {
      EXPECT_NEAR(v, r, rel * std::max(1.0, std::abs(r))) << "cell " << i;
    }
  }
}

struct Case {
  double eps;
  Vec2 v;
};

TEST(LogSpace, AgreesWithSparseLuOnRandomMaps) {
  const Case cases[] = {{0.0, {1, 0}}, {0.5, {1, 0}}, {1.5, {1, 0}}, {1.5, {0.6, -0.8}}};
  unsigned seed = 1;
  for (const Case& c : cases) {
    for (int rep = 0; rep < 2; ++rep, ++seed) {
      const OccupancyMap m = randomMap(37, 23, 0.25, seed);
      const Problem pb = problemFor(m, {18, 11}, c.eps, c.v);
      const Grid<double> ref = directLogQ(pb);
      SolverOptions so;
      so.tolerance = 1e-9;
      const Solution hb = solve(pb, so);
      EXPECT_TRUE(hb.report.converged()) << "eps " << c.eps;
      expectMatches(ref, hb.field, 1e-6);
      so.method = Method::LogGs;
      const Solution gs = solve(pb, so);
      EXPECT_TRUE(gs.report.converged());
      expectMatches(ref, gs.field, 1e-6);
    }
  }
}

TEST(LogSpace, AgreesWithSparseLuWithDirectionField) {
  const OccupancyMap m = randomMap(30, 30, 0.2, 77);
  Problem pb = problemFor(m, {3, 4}, 1.2, {1, 0});
  pb.direction_field = Grid<Vec2>(30, 30);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 30; ++x) {
      const double a = 0.3 * x - 0.2 * y;
      pb.direction_field(x, y) = {std::cos(a), std::sin(a)};
    }
  }
  const Grid<double> ref = directLogQ(pb);
  SolverOptions so;
  so.tolerance = 1e-9;
  expectMatches(ref, solve(pb, so).field, 1e-6);
}

// A serpentine 1-wide corridor: rows of length w joined at alternating ends.
OccupancyMap serpentine(int w, int rows) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, 2 * rows - 1, Occupancy::Obstacle);
  for (int r = 0; r < rows; ++r) {
    for (int x = 0; x < w; ++x) m.cells(x, 2 * r) = Occupancy::Free;
    if (r + 1 < rows) m.cells(r % 2 == 0 ? w - 1 : 0, 2 * r + 1) = Occupancy::Free;
  }
  return m;
}

TEST(LogSpace, LongCorridorBelowDoubleRangeIsExactAndValid) {
  // 40 rows x 40 cells = 1,600+ cells of path: q ~ 0.268^1600 ~ 1e-915, far below 1e-308.
  const OccupancyMap m = serpentine(40, 40);
  const Problem pb = problemFor(m, {0, 0}, 0.0, {1, 0});
  // A corridor is a tree: the default solves it exactly (test_log_tree); the band sweep too.
  for (const bool tree : {true, false}) {
    SolverOptions so;
    so.hbvp.tree_solve = tree;
    const Solution s = solve(pb, so);
    EXPECT_TRUE(s.report.converged());
    // Exact oracle in log space: along the path, rho_i = q_i / q_(i-1) obeys
    // rho_end = a, rho_i = a / (1 - a rho_(i+1)) with a = 1/4 (every cell has two path neighbours).
    std::vector<Cell> path;
    for (int r = 0; r < 40; ++r) {
      for (int k = 0; k < 40; ++k) path.push_back({r % 2 == 0 ? k : 39 - k, 2 * r});
      if (r + 1 < 40) path.push_back({r % 2 == 0 ? 39 : 0, 2 * r + 1});
    }
    std::vector<double> rho(path.size(), 0.25);
    for (std::size_t i = path.size() - 1; i-- > 1;) rho[i] = 0.25 / (1.0 - 0.25 * rho[i + 1]);
    double l = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      l += std::log(rho[i]);
      EXPECT_NEAR(s.field.log_q[path[i]], l, 1e-6 * std::abs(l)) << "step " << i;
    }
    EXPECT_LT(l, -400.0 * std::log(10.0));  // really below 1e-400
    EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
    EXPECT_LE(maxRelativeResidual(pb, s.field), 1e-6);
  }
}

TEST(LogSpace, MaximumPrincipleAndCutOffCells) {
  OccupancyMap m = randomMap(60, 45, 0.3, 5);
  // An enclosed pocket: cut off from the goal.
  for (int x = 40; x < 46; ++x) {
    m.cells(x, 30) = m.cells(x, 36) = Occupancy::Obstacle;
  }
  for (int y = 30; y <= 36; ++y) m.cells(40, y) = m.cells(45, y) = Occupancy::Obstacle;
  m.cells(42, 33) = Occupancy::Free;
  for (const Method method : {Method::Hbvp, Method::LogGs}) {
    SolverOptions so;
    so.method = method;
    const Problem pb = problemFor(m, {5, 5}, 0.7, {0, 1});
    const Solution s = solve(pb, so);
    const Grid<std::uint8_t> reach = reachableFromGoals(pb);
    EXPECT_TRUE(std::isinf(s.field.log_q(42, 33)));
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        const double v = s.field.log_q(x, y);
        ASSERT_FALSE(std::isnan(v));
        if (pb.nodes(x, y) == Node::Obstacle) {
          EXPECT_TRUE(std::isinf(v) && v < 0);
        }
        if (pb.nodes(x, y) != Node::Free) continue;
        if (!reach(x, y)) {
          EXPECT_TRUE(std::isinf(v) && v < 0);
          continue;
        }
        // Neither a strict local maximum nor a strict local minimum (4-neighbourhood;
        // obstacles and the outside hold q = 0).
        bool larger = false, smaller = false;
        const Cell nb[4] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (Cell c : nb) {
          const double u = pb.at(c) == Node::Obstacle ? -INFINITY : s.field.log_q[c];
          larger = larger || u > v;
          smaller = smaller || u < v;
        }
        EXPECT_TRUE(larger && smaller) << "(" << x << "," << y << ")";
      }
    }
  }
}

TEST(LogSpace, ReportIsFilledAndEveryCycleContracts) {
  const OccupancyMap m = randomMap(120, 90, 0.15, 9);
  const Problem pb = problemFor(m, {60, 45}, 1.0, {1, 0});
  SolverOptions so;
  so.hbvp.linear_first = false;  // the log-space path itself
  so.tolerance = 1e-11;          // beyond the band sweep's accuracy: polish cycles must run
  const Solution s = solve(pb, so);
  const SolveReport& r = s.report;
  EXPECT_EQ(r.method, Method::Hbvp);
  EXPECT_EQ(r.criterion, StopCriterion::RelativeResidual);
  EXPECT_EQ(r.reason, StopReason::Converged);
  EXPECT_GE(r.levels, 2);
  EXPECT_LE(r.residual, 1e-11);
  EXPECT_LE(r.max_relative_residual, 1e-11);
  EXPECT_NEAR(r.max_relative_residual, maxRelativeResidual(pb, s.field), 1e-12);
  EXPECT_GT(r.time_ms, 0.0);
  ASSERT_FALSE(r.per_level.empty());
  ASSERT_GE(r.history.size(), 2u);
  EXPECT_GE(r.iterations, 1);
  EXPECT_LE(r.history.back(), 1e-11);
  for (std::size_t i = 1; i < r.history.size(); ++i) {
    EXPECT_LT(r.history[i], r.history[i - 1]) << "cycle " << i;  // factor < 1 every cycle
  }
  so.method = Method::LogGs;
  so.tolerance = 1e-6;
  const Solution g = solve(pb, so);
  EXPECT_EQ(g.report.method, Method::LogGs);
  EXPECT_TRUE(g.report.converged());
  EXPECT_GT(g.report.iterations, 10);
  EXPECT_LE(g.report.max_relative_residual, 1e-6);
  EXPECT_FALSE(g.report.per_level.empty());
}

TEST(LogSpace, UpdateMaxNormCriterionAndLimits) {
  const OccupancyMap m = randomMap(50, 40, 0.2, 3);
  const Problem pb = problemFor(m, {25, 20}, 0.0, {1, 0});
  for (const Method method : {Method::Hbvp, Method::LogGs}) {
    SolverOptions so;
    so.method = method;
    so.criterion = StopCriterion::UpdateMaxNorm;
    so.tolerance = 1e-9;
    const Solution s = solve(pb, so);
    EXPECT_TRUE(s.report.converged());
    EXPECT_EQ(s.report.criterion, StopCriterion::UpdateMaxNorm);
    EXPECT_LE(s.report.residual, 1e-9);
    EXPECT_LE(s.report.max_relative_residual, 1e-6);
  }
  SolverOptions so;
  so.method = Method::LogGs;
  so.max_iterations = 3;
  const Solution s = solve(pb, so);
  EXPECT_EQ(s.report.reason, StopReason::IterationLimit);
  EXPECT_EQ(s.report.iterations, 3);
}

}  // namespace
}  // namespace hbvp
