// Replanning: edits mapped into the problem, a warm re-solve that matches a cold solve, and
// paths that report a start cut off by an edit.
#include <gtest/gtest.h>

#include <cmath>

#include "hbvp/error.hpp"
#include "hbvp/replan.hpp"
#include "shared_maps.hpp"
#include "test_path_support.hpp"

namespace hbvp {
namespace {

// 60 x 40 room split by a wall at x = 30 with a door at rows 18..21; goal on the left.
OccupancyMap twoRooms() {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(60, 40, Occupancy::Free);
  for (int y = 0; y < 40; ++y) {
    if (y < 18 || y > 21) m.cells(30, y) = Occupancy::Obstacle;
  }
  for (int y = 5; y < 12; ++y)
    for (int x = 40; x < 44; ++x) m.cells(x, y) = Occupancy::Obstacle;
  return m;
}

/// max |l_a - l_b| where both are finite; and the -inf sets must agree.
double fieldDifference(const Field& a, const Field& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.log_q.size(); ++i) {
    const double x = a.log_q.values()[i], y = b.log_q.values()[i];
    EXPECT_EQ(std::isfinite(x), std::isfinite(y)) << "cell " << i;
    if (std::isfinite(x) && std::isfinite(y)) worst = std::max(worst, std::abs(x - y));
  }
  return worst;
}

void expectMatchesCold(const Replanner& r) {
  const Solution cold = solve(r.problem());
  ASSERT_TRUE(cold.report.converged());
  EXPECT_TRUE(r.lastReport().converged());
  // Both stop at a relative residual of 1e-6; the fields agree to well within 1e-4 in ln q.
  EXPECT_LE(fieldDifference(r.field(), cold.field), 1e-4);
  EXPECT_LE(maxRelativeResidual(r.problem(), r.field()), 1e-6);
}

TEST(Replan, WarmResolveMatchesColdForEveryKindOfEdit) {
  const Cell goal{5, 20};
  Replanner r(twoRooms(), std::span<const Cell>(&goal, 1));
  expectMatchesCold(r);
  const GridPoint start{55.0, 35.0};
  ASSERT_TRUE(r.path(start).reached());

  // Add an obstacle.
  const CellEdit add{EditKind::Obstacle, {45, 25}, {50, 30}};
  ReplanReport rep = r.apply(std::span<const CellEdit>(&add, 1));
  EXPECT_EQ(rep.cells_changed, 36);
  expectMatchesCold(r);
  EXPECT_TRUE(r.path(start).reached());

  // Remove one.
  const CellEdit remove{EditKind::Free, {40, 5}, {43, 11}};
  r.apply(std::span<const CellEdit>(&remove, 1));
  expectMatchesCold(r);

  // Close the corridor completely: the right room is cut off.
  const CellEdit close{EditKind::Obstacle, {30, 18}, {30, 21}};
  r.apply(std::span<const CellEdit>(&close, 1));
  expectMatchesCold(r);
  const StreamlineResult cut = r.path(start);
  EXPECT_FALSE(cut.reached());
  EXPECT_EQ(cut.status, PathStatus::Unreachable);
  EXPECT_FALSE(cut.reason.empty());

  // Open a new one elsewhere.
  const CellEdit open{EditKind::Free, {30, 2}, {30, 4}};
  r.apply(std::span<const CellEdit>(&open, 1));
  expectMatchesCold(r);
  const StreamlineResult via_new = r.path(start);
  ASSERT_TRUE(via_new.reached()) << via_new.reason;
  EXPECT_EQ(testing::firstBadSegment(r.problem(), via_new.points), -1);

  // Move the goal into the right room.
  const Cell moved{50, 20};
  rep = r.moveGoals(std::span<const Cell>(&moved, 1));
  EXPECT_EQ(rep.cells_changed, 2);
  expectMatchesCold(r);
  EXPECT_EQ(r.goals(), std::vector<Cell>{moved});
  EXPECT_TRUE(r.path(start).reached());
}

TEST(Replan, GoalEditsAndMultipleGoals) {
  const Cell goal{5, 20};
  Replanner r(twoRooms(), std::span<const Cell>(&goal, 1));
  const CellEdit edits[] = {{EditKind::Goal, {55, 35}, {56, 36}},
                            {EditKind::Free, {5, 20}, {5, 20}}};
  r.apply(edits);
  EXPECT_EQ(r.goals().size(), 4u);
  EXPECT_EQ(r.problem().nodes(5, 20), Node::Free);
  expectMatchesCold(r);
}

TEST(Replan, BadEditsChangeNothing) {
  const Cell goal{5, 20};
  Replanner r(twoRooms(), std::span<const Cell>(&goal, 1));
  const Problem before = r.problem();
  const CellEdit outside{EditKind::Obstacle, {58, 38}, {61, 39}};
  EXPECT_THROW(r.apply(std::span<const CellEdit>(&outside, 1)), InputError);
  const CellEdit reversed{EditKind::Obstacle, {10, 10}, {5, 5}};
  EXPECT_THROW(r.apply(std::span<const CellEdit>(&reversed, 1)), InputError);
  const CellEdit no_goal{EditKind::Obstacle, {5, 20}, {5, 20}};
  EXPECT_THROW(r.apply(std::span<const CellEdit>(&no_goal, 1)), InputError);
  EXPECT_EQ(r.problem().nodes, before.nodes);
  EXPECT_EQ(r.goals(), std::vector<Cell>{goal});
}

// The warm cycles after this edit spread their error over most of willow_garage, where the
// residual is small but the field still has to move. Cycles on the rows still moving
// (fmg_linear.cpp) then stalled at a relative residual of 7e-6 for ten cycles, and the warm
// start gave up after 25 for dilated-mask V-cycles from its field. A band cycle that does not
// lower the norm now ends the bands: the warm cycles converge, as with every row, in 16.
TEST(Replan, StalledRowBandsGiveWayToWholeCycles) {
  Replanner r(testing::loadSharedMap("willow_garage"), {});
  const CellEdit add{EditKind::Obstacle, {981, 534}, {1021, 574}};
  const ReplanReport rep = r.apply(std::span<const CellEdit>(&add, 1));
  EXPECT_TRUE(rep.warm);
  EXPECT_TRUE(rep.solve.converged());
  EXPECT_EQ(rep.solve.note, "");
  EXPECT_LE(rep.solve.iterations, 18);
  EXPECT_LE(maxRelativeResidual(r.problem(), r.field()), 1e-6);
}

}  // namespace
}  // namespace hbvp
