// Anytime coarse-to-fine planning: the conservative pyramid, per-level convergence, the
// observer, and stitched paths that are collision-free on the fine map and reach the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hbvp/anytime.hpp"
#include "hbvp/error.hpp"
#include "hbvp/reachability.hpp"
#include "test_path_support.hpp"

namespace hbvp {
namespace {

Problem randomProblem(int w, int h, double density, std::uint32_t seed) {
  OccupancyMap m = testing::randomMap(w, h, density, seed);
  const Cell goal{w / 5, h / 2};
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) m.cells(goal.x + dx, goal.y + dy) = Occupancy::Free;
  return makeProblem(m, std::span<const Cell>(&goal, 1));
}

TEST(Anytime, CoarseCellsAreConservative) {
  const Problem fine = randomProblem(101, 75, 0.08, 3);
  for (int f : {2, 4, 8}) {
    const Problem c = coarsenProblem(fine, f);
    EXPECT_EQ(c.width(), (101 + f - 1) / f);
    EXPECT_EQ(c.height(), (75 + f - 1) / f);
    for (int Y = 0; Y < c.height(); ++Y) {
      for (int X = 0; X < c.width(); ++X) {
        if (c.nodes(X, Y) != Node::Free) continue;
        for (int y = f * Y; y < f * Y + f; ++y)
          for (int x = f * X; x < f * X + f; ++x)
            ASSERT_NE(fine.at({x, y}), Node::Obstacle) << "coarse free cell over an obstacle";
      }
    }
  }
  const GridPoint p{13.25, 40.75};
  const GridPoint back = fromLevel(toLevel(p, 8), 8);
  EXPECT_NEAR(back.x, p.x, 1e-12);
  EXPECT_NEAR(back.y, p.y, 1e-12);
  EXPECT_EQ(cellOf(toLevel({7.0, 8.0}, 8)), (Cell{0, 1}));  // fine cells 0..7 -> coarse 0
}

TEST(Anytime, LevelsArriveCoarsestFirstAndEachConverges) {
  const Problem fine = randomProblem(150, 110, 0.06, 5);
  std::vector<int> seen;
  AnytimeOptions o;
  o.min_side = 12;
  const std::vector<LevelField> levels =
      solveAnytime(fine, o, [&](const LevelField& L) { seen.push_back(L.level); });
  ASSERT_GE(levels.size(), 3u);
  ASSERT_EQ(seen.size(), levels.size());
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const LevelField& L = levels[i];
    EXPECT_EQ(seen[i], L.level);
    EXPECT_EQ(L.scale, 1 << L.level);
    EXPECT_TRUE(L.report.converged()) << "level " << L.level;
    EXPECT_LE(maxRelativeResidual(L.problem, L.field), 1e-5) << "level " << L.level;
    if (i > 0) {
      EXPECT_EQ(L.level, levels[i - 1].level - 1);
      EXPECT_GE(L.ready_ms, levels[i - 1].ready_ms);
    }
  }
  EXPECT_EQ(levels.back().level, 0);
  EXPECT_EQ(levels.back().problem.nodes, fine.nodes);
}

TEST(Anytime, StitchedPathsAreCollisionFreeAndReach) {
  const Problem fine = randomProblem(160, 120, 0.05, 9);
  AnytimeOptions o;
  o.min_side = 10;
  const std::vector<LevelField> levels = solveAnytime(fine, o);
  const Grid<std::uint8_t> reach = reachableFromGoals(fine);
  std::mt19937 rng(4);
  int checked = 0, multi_level = 0;
  for (int trial = 0; trial < 400 && checked < 60; ++trial) {
    const Cell c{static_cast<int>(rng() % 160), static_cast<int>(rng() % 120)};
    if (!reach[c] || fine.nodes[c] != Node::Free) continue;
    ++checked;
    StitchOptions so;
    // Slow enough that the robot is still moving when finer levels arrive.
    so.speed = 2.0 / std::max(levels.back().ready_ms, 1e-3);
    const StitchedPath sp = stitchPath(levels, centre(c), so);
    ASSERT_TRUE(sp.reached) << sp.reason;
    ASSERT_FALSE(sp.segments.empty());
    EXPECT_EQ(sp.segments.back().level, 0);
    for (std::size_t k = 1; k < sp.segments.size(); ++k) {
      EXPECT_LT(sp.segments[k].level, sp.segments[k - 1].level);
      EXPECT_GE(sp.segments[k].start_ms, sp.segments[k - 1].end_ms - 1e-9);
    }
    multi_level += sp.segments.size() > 1;
    const std::vector<GridPoint> pts = sp.points();
    EXPECT_EQ(testing::firstBadSegment(fine, pts), -1) << "stitched path hits the fine map";
    EXPECT_LE(testing::distanceToGoal(fine, pts.back()), 1.0 + 1e-9);
  }
  EXPECT_GE(checked, 30);
  EXPECT_GT(multi_level, 0) << "no path used a coarse level; the test checks nothing";
}

TEST(Anytime, SlowRobotFollowsTheFinestPath) {
  const Problem fine = randomProblem(120, 90, 0.05, 2);
  const std::vector<LevelField> levels = solveAnytime(fine);
  StitchOptions so;
  so.speed = 1e-12;  // the robot has not moved when the finest level is ready
  const GridPoint start{110.0, 80.0};
  ASSERT_NE(fine.at(cellOf(start)), Node::Obstacle);
  const StitchedPath sp = stitchPath(levels, start, so);
  const StreamlineResult direct = traceStreamline(fine, levels.back().field, start);
  ASSERT_TRUE(sp.reached);
  ASSERT_TRUE(direct.reached());
  auto length = [](const std::vector<GridPoint>& pts) {
    double len = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      len += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
    return len;
  };
  const std::vector<GridPoint> pts = sp.points();
  EXPECT_NEAR(length(pts), length(direct.points), 1e-6);
  EXPECT_NEAR(pts.back().x, direct.points.back().x, 1e-6);
  EXPECT_NEAR(pts.back().y, direct.points.back().y, 1e-6);
}

TEST(Anytime, BadInputs) {
  const Problem fine = randomProblem(40, 30, 0.0, 1);
  const std::vector<LevelField> levels = solveAnytime(fine);
  StitchOptions so;
  so.speed = 0.0;
  EXPECT_THROW(stitchPath(levels, {5.0, 5.0}, so), InputError);
  EXPECT_THROW(stitchPath(levels, {-3.0, 5.0}), InputError);
  AnytimeOptions o;
  o.levels = 99;
  EXPECT_THROW(solveAnytime(fine, o), InputError);
}

}  // namespace
}  // namespace hbvp
