// The layer solver (src/exact/log_layers.cpp): free space shaped as a tree of corridors
// several cells wide, solved exactly by block elimination along breadth-first layers, in log
// space. Checked against Eigen's SparseLU where q is representable and by its residual where
// q lies far below double's range; open maps are rejected; the default solver takes this path
// and says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "exact/log_layers.hpp"
#include "hbvp/solver.hpp"
#include "solve_oracle.hpp"
#include "solve_support.hpp"
#include "test_field_checks.hpp"
#include "test_logspace_util.hpp"
#include "test_mazes.hpp"

namespace hbvp {
namespace {

using testutil::wideMaze;
using testutil::withGoals;

std::optional<Solution> layers(const Problem& pb, const SolverOptions& so = {}) {
  detail::LayerScratch scratch;
  return detail::solveLogLayers(pb, so, scratch);
}

void expectExactField(const Problem& pb, const Solution& s) {
  EXPECT_TRUE(s.report.converged());
  EXPECT_EQ(s.report.path, SolvePath::ExactLayers);
  EXPECT_LE(s.report.max_relative_residual, 1e-11);
  // The solver's one-exp-per-pair residual is the library's one-exp-per-neighbour one.
  EXPECT_NEAR(s.report.max_relative_residual, maxRelativeResidual(pb, s.field), 1e-13);
  EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
  testutil::expectInfExactlyAtCutCells(pb, s.field);
}

void expectSparseLu(const Problem& pb, const Solution& s, int at_least) {
  const Grid<double> q = testing::directSolveQ(pb);
  int compared = 0;
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (pb.nodes(x, y) != Node::Free || !(q(x, y) > 1e-250)) continue;
      ASSERT_NEAR(s.field.log_q(x, y), std::log(q(x, y)), 1e-9) << x << "," << y;
      ++compared;
    }
  }
  EXPECT_GE(compared, at_least);
}

TEST(LogLayers, WideCorridorMazesMatchSparseLu) {
  const OccupancyMap m = wideMaze(7, 5, 3, 5);  // 29 x 21, corridors 3 cells wide
  for (const double eps : {0.0, 0.5, 1.5}) {
    SCOPED_TRACE("eps " + std::to_string(eps));
    const Problem pb = withGoals(m, {{14, 10}}, eps, {0.6, 0.8});
    const std::optional<Solution> s = layers(pb);
    ASSERT_TRUE(s.has_value());
    expectExactField(pb, *s);
    expectSparseLu(pb, *s, 400);
  }
}

// Corridors of one vector (8 cells) and of three (22): cross-sections of 8 and 22 cells and
// junction groups of up to 43, so that the elimination runs its unrolled kernels for rows of
// 1 to 5 vectors and its generic loop beyond (groups of more than 40 cells).
TEST(LogLayers, CorridorsOfManyWidthsMatchSparseLu) {
  for (const int k : {8, 22}) {
    const OccupancyMap m = wideMaze(3, 3, k, 11);
    for (const double eps : {0.0, 1.5}) {
      SCOPED_TRACE("corridors " + std::to_string(k) + ", eps " + std::to_string(eps));
      const Problem pb = withGoals(m, {{1, 1}}, eps, {0.6, 0.8});
      detail::LayerScratch scratch;
      const std::optional<Solution> s = detail::solveLogLayers(pb, {}, scratch);
      ASSERT_TRUE(s.has_value());
      expectExactField(pb, *s);
      expectSparseLu(pb, *s, 8 * k * k);
      // The largest group (group_at: each group's first member): more than 40 cells reaches
      // the generic loop.
      std::size_t largest = 0;
      for (std::size_t g = 0; g + 1 < scratch.group_at.size(); ++g) {
        largest = std::max<std::size_t>(largest, scratch.group_at[g + 1] - scratch.group_at[g]);
      }
      EXPECT_GT(largest, k == 22 ? 40u : 8u);
    }
  }
}

// Per-cell directions, and goals of both parities side by side (their neighbours share a
// breadth-first layer: the case that needs groups within a layer).
TEST(LogLayers, PerCellDirectionsAndAdjacentGoalsMatchSparseLu) {
  const OccupancyMap m = wideMaze(6, 6, 4, 9);
  Problem pb = withGoals(m, {{1, 1}, {2, 1}, {28, 27}}, 1.2);
  testutil::setTurningDirections(pb);
  const std::optional<Solution> s = layers(pb);
  ASSERT_TRUE(s.has_value());
  expectExactField(pb, *s);
  expectSparseLu(pb, *s, 600);
}

// A maze of 3-wide corridors 40 x 40 cells of the maze long: the far end lies at ln q of
// about -1500, beyond double's q (1e-308 = e^-709), and every cell still satisfies eq. (2) to
// rounding and descends to the goal.
TEST(LogLayers, DeepMazeIsExactBelowUnderflow) {
  const Problem pb = withGoals(wideMaze(40, 40, 3, 21), {{1, 1}});
  const std::optional<Solution> s = layers(pb);
  ASSERT_TRUE(s.has_value());
  expectExactField(pb, *s);
  double lowest = 0.0;
  for (const double l : s->field.log_q.values()) {
    if (std::isfinite(l)) lowest = std::min(lowest, l);
  }
  EXPECT_LT(lowest, -800.0);
}

// Free cells cut off from the goal keep -inf; an open room or a field of random blocks
// (loops everywhere, long wavefronts) is rejected and left to the iterative paths.
TEST(LogLayers, CutOffCellsAndOpenMaps) {
  OccupancyMap m = wideMaze(5, 5, 3, 2);
  for (int y = 0; y < m.cells.height(); ++y) m.cells[{10, y}] = Occupancy::Obstacle;  // a cut
  const Problem cut = withGoals(m, {{1, 1}});
  const std::optional<Solution> s = layers(cut);
  ASSERT_TRUE(s.has_value());
  expectExactField(cut, *s);

  OccupancyMap room;
  room.cells = Grid<Occupancy>(80, 60, Occupancy::Free);
  EXPECT_FALSE(layers(withGoals(room, {{40, 30}})).has_value());
  const OccupancyMap blocks = testing::randomBlockMap(160, 160, 0.12, 3, 7);
  EXPECT_FALSE(layers(withGoals(blocks, {testing::firstFreeFrom(blocks, 80, 80)})).has_value());
}

// The default solver takes the layer path (after the tree solver, which needs 1-wide
// corridors), cold and warm, and says so; with tree_solve off it takes the iterative paths.
TEST(LogLayers, DefaultSolverTakesItAndSaysSo) {
  const Problem pb = withGoals(wideMaze(12, 12, 5, 4), {{3, 3}});
  const Solution cold = solve(pb);
  expectExactField(pb, cold);
  EXPECT_NE(cold.report.note.find("breadth-first layers"), std::string::npos) << cold.report.note;

  const Solution warm = solve(pb, SolverOptions{}, cold.field);
  EXPECT_EQ(warm.report.path, SolvePath::ExactLayers);
  EXPECT_EQ(warm.field.log_q.values(), cold.field.log_q.values());
  SolverOptions iterative;
  iterative.hbvp.tree_solve = false;
  const Solution it = solve(pb, iterative);
  EXPECT_NE(it.report.path, SolvePath::ExactLayers);
  EXPECT_LE(it.report.max_relative_residual, iterative.tolerance);
  // A RelativeResidual tolerance below rounding level leaves the map to the iterative paths.
  SolverOptions tight;
  tight.tolerance = 1e-16;
  EXPECT_FALSE(layers(pb, tight).has_value());
}

}  // namespace
}  // namespace hbvp
