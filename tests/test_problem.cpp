#include <gtest/gtest.h>

#include <cmath>

#include "hbvp/error.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"

namespace hbvp {
namespace {

OccupancyMap openMap(int w, int h) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  return m;
}

TEST(Stencil, WeightsSumToOneAndFollowEq2) {
  const Stencil s = stencilFor(1.0, {1.0, 0.0});
  EXPECT_DOUBLE_EQ(s.left + s.right + s.up + s.down, 1.0);
  EXPECT_DOUBLE_EQ(s.right, 0.25 + 1.0 / 8.0);  // p_r carries +eps*vx/8
  EXPECT_DOUBLE_EQ(s.left, 0.25 - 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(s.up, 0.25);
}

TEST(Problem, GoalsAndUnknownPolicy) {
  OccupancyMap m = openMap(4, 3);
  m.cells(1, 1) = Occupancy::Unknown;
  m.cells(3, 0) = Occupancy::Obstacle;
  const Cell g{0, 0};
  Problem pb = makeProblem(m, std::span<const Cell>(&g, 1));
  EXPECT_EQ(pb.nodes(0, 0), Node::Goal);
  EXPECT_EQ(pb.nodes(1, 1), Node::Obstacle);
  EXPECT_EQ(pb.at({-1, 0}), Node::Obstacle);
  ProblemOptions free_unknown;
  free_unknown.unknown = UnknownPolicy::Free;
  pb = makeProblem(m, std::span<const Cell>(&g, 1), free_unknown);
  EXPECT_EQ(pb.nodes(1, 1), Node::Free);
}

TEST(Problem, RejectsBadGoalsAndPerturbation) {
  OccupancyMap m = openMap(4, 3);
  m.cells(3, 0) = Occupancy::Obstacle;
  const Cell outside{9, 0}, blocked{3, 0}, ok{0, 0};
  EXPECT_THROW(makeProblem(m, std::span<const Cell>(&outside, 1)), InputError);
  EXPECT_THROW(makeProblem(m, std::span<const Cell>(&blocked, 1)), InputError);
  EXPECT_THROW(makeProblem(m, {}), InputError);
  for (double eps : {2.0, -0.1, std::nan("")}) {
    ProblemOptions o;
    o.perturbation.epsilon = eps;
    EXPECT_THROW(makeProblem(m, std::span<const Cell>(&ok, 1), o), InputError) << eps;
  }
  ProblemOptions zero;
  zero.perturbation.epsilon = 1.0;
  zero.perturbation.direction = {0.0, 0.0};
  EXPECT_THROW(makeProblem(m, std::span<const Cell>(&ok, 1), zero), InputError);
  ProblemOptions scaled;
  scaled.perturbation.direction = {3.0, 4.0};
  EXPECT_DOUBLE_EQ(makeProblem(m, std::span<const Cell>(&ok, 1), scaled).direction.x, 0.6);
}

TEST(Reachability, CutOffCellsAreExcluded) {
  OccupancyMap m = openMap(5, 1);
  m.cells(2, 0) = Occupancy::Obstacle;
  const Cell g{0, 0};
  const Grid<std::uint8_t> r = reachableFromGoals(makeProblem(m, std::span<const Cell>(&g, 1)));
  EXPECT_EQ(r(1, 0), 1);
  EXPECT_EQ(r(2, 0), 0);
  EXPECT_EQ(r(4, 0), 0);
}

TEST(Geometry, WorldRoundTripFlipsRows) {
  MapGeometry g{0.05, {-10.0, -10.0, 0.0}};
  const Point lower_left = toWorld(g, 384, {0.0, 383.0});
  EXPECT_NEAR(lower_left.x, -10.0 + 0.025, 1e-12);
  EXPECT_NEAR(lower_left.y, -10.0 + 0.025, 1e-12);
  g.origin.yaw = 0.3;
  const GridPoint back = toGrid(g, 384, toWorld(g, 384, {12.25, 7.5}));
  EXPECT_NEAR(back.x, 12.25, 1e-9);
  EXPECT_NEAR(back.y, 7.5, 1e-9);
}

TEST(SolverOptions, ValidateNamesTheField) {
  SolverOptions o;
  o.tolerance = 0.0;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.tolerance"), std::string::npos);
  }
  EXPECT_EQ(parseMethod("sor"), Method::Sor);
  EXPECT_THROW(parseMethod("bogus"), InputError);
}

TEST(Residual, ExactOneDimensionalChannel) {
  // 1-wide channel, goal at 0, wall at n-1: q_c = (q_l + q_r)/4, so q_k = sinh((n-1-k) t) /
  // sinh((n-1) t) with cosh t = 2 solves eq. (2) exactly.
  const int n = 40;
  OccupancyMap m = openMap(n, 1);
  m.cells(n - 1, 0) = Occupancy::Obstacle;
  const Cell g{0, 0};
  const Problem pb = makeProblem(m, std::span<const Cell>(&g, 1));
  const double t = std::acosh(2.0);
  Field f{Grid<double>(n, 1)};
  for (int k = 0; k < n; ++k) {
    f.log_q(k, 0) = std::log(std::sinh((n - 1 - k) * t) / std::sinh((n - 1) * t));
  }
  EXPECT_LT(maxRelativeResidual(pb, f), 1e-12);
  f.log_q(5, 0) += 1e-3;
  EXPECT_NEAR(maxRelativeResidual(pb, f), 1e-3, 2e-5);
}

}  // namespace
}  // namespace hbvp
