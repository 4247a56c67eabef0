// The default solver works on the bounding box of the goals and free cells
// (src/solver/free_box.hpp): the same field as the box solved on its own, -inf outside, and the
// box in the report.
#include <gtest/gtest.h>

#include <cmath>

#include "hbvp/environment.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/solver.hpp"
#include "solver/free_box.hpp"

namespace hbvp {
namespace {

// `inner` drawn at (x0, y0) on a canvas of obstacles.
OccupancyMap onCanvas(const OccupancyMap& inner, int w, int h, int x0, int y0) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Obstacle);
  for (int y = 0; y < inner.height(); ++y) {
    for (int x = 0; x < inner.width(); ++x) m.cells(x0 + x, y0 + y) = inner.cells(x, y);
  }
  for (const Cell g : inner.goals) m.goals.push_back({g.x + x0, g.y + y0});
  return m;
}

OccupancyMap inner() {
  // A cave's border cells are mostly rock; a free cell on each edge makes the box exact.
  OccupancyMap m = generateCave({.width = 90, .height = 70, .seed = 3});
  m.cells(0, 35) = m.cells(89, 35) = m.cells(45, 0) = m.cells(45, 69) = Occupancy::Free;
  return m;
}

TEST(FreeBox, BoxOfGoalsAndFreeCells) {
  const Problem pb = makeProblem(onCanvas(inner(), 300, 200, 120, 40), {});
  const std::optional<CellBox> box = detail::freeBox(pb);
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(*box, (CellBox{{120, 40}, 90, 70}));
  // Free cells on every edge: the whole map, no box.
  EXPECT_FALSE(detail::freeBox(makeProblem(inner(), {})).has_value());
  // A box over half the map would cost about as much as it saves: none.
  EXPECT_FALSE(detail::freeBox(makeProblem(onCanvas(inner(), 120, 100, 1, 1), {})).has_value());
  EXPECT_TRUE(detail::freeBox(makeProblem(onCanvas(inner(), 130, 100, 1, 1), {})).has_value());
}

TEST(FreeBox, SameFieldAsTheBoxAlone) {
  for (const double eps : {0.0, 1.0}) {
    ProblemOptions po;
    po.perturbation.epsilon = eps;
    const Problem alone = makeProblem(inner(), {}, po);
    const Problem big = makeProblem(onCanvas(inner(), 300, 200, 120, 40), {}, po);
    const Solution a = solve(alone), b = solve(big);
    ASSERT_TRUE(b.report.converged()) << b.report.note;
    EXPECT_EQ(b.report.box, (CellBox{{120, 40}, 90, 70}));
    EXPECT_EQ(a.report.box, (CellBox{{0, 0}, 90, 70}));
    EXPECT_EQ(b.report.iterations, a.report.iterations);
    ASSERT_EQ(b.field.width(), 300);
    ASSERT_EQ(b.field.height(), 200);
    for (int y = 0; y < 200; ++y) {
      for (int x = 0; x < 300; ++x) {
        const bool in = x >= 120 && x < 210 && y >= 40 && y < 110;
        const double v = b.field.log_q(x, y);
        if (in) {
          ASSERT_EQ(v, a.field.log_q(x - 120, y - 40)) << x << "," << y;  // same bits
        } else {
          ASSERT_EQ(v, -INFINITY) << x << "," << y;
        }
      }
    }
    EXPECT_LE(maxRelativeResidual(big, b.field), 1e-6);
    EXPECT_EQ(checkValidity(big, b.field).valid_fraction, 1.0);
  }
}

TEST(FreeBox, WarmStartEqualsCold) {
  // Random blocks: the q-space path, which warm-starts (a cave may be solved exactly).
  const OccupancyMap blocks = randomEnvironment({.width = 90, .height = 70, .seed = 5});
  const Problem big = makeProblem(onCanvas(blocks, 300, 200, 120, 40), {});
  Solver solver;
  const Solution cold = solver.solve(big);
  // An edit inside the box: the warm re-solve from the old field meets the same rule.
  Problem edited = big;
  for (int x = 150; x < 160; ++x) edited.nodes(x, 60) = Node::Obstacle;
  const Solution warm = solver.solve(edited, cold.field);
  ASSERT_TRUE(warm.report.converged()) << warm.report.note;
  EXPECT_TRUE(warm.report.warm_started);
  EXPECT_EQ(warm.report.box, cold.report.box);
  EXPECT_LE(maxRelativeResidual(edited, warm.field), 1e-6);
  EXPECT_EQ(checkValidity(edited, warm.field).valid_fraction, 1.0);
}

TEST(FreeBox, OtherMethodsSolveTheWholeMap) {
  const Problem big = makeProblem(onCanvas(inner(), 120, 90, 10, 10), {});
  SolverOptions so;
  so.method = Method::GsRedBlack;
  so.tolerance = 1e-3;
  so.criterion = StopCriterion::UpdateMaxNorm;
  EXPECT_EQ(solve(big, so).report.box, (CellBox{{0, 0}, 120, 90}));
}

}  // namespace
}  // namespace hbvp
