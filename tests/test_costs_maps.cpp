// Inflation on the shared ROS maps (hbvp/costs.hpp): the paths of the inflated field keep the
// robot's radius from the walls, and more clearance than the plain field's, with the solve
// still converged and every reachable cell valid.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hbvp/costs.hpp"
#include "hbvp/path.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "shared_maps.hpp"

namespace hbvp {
namespace {

class InflatedRosMap : public ::testing::TestWithParam<std::string> {};

TEST_P(InflatedRosMap, RaisesTheMinimumClearance) {
  const OccupancyMap plain_map = testing::loadSharedMap(GetParam());
  ASSERT_TRUE(plain_map.geometry.has_value());
  const double res = plain_map.geometry->resolution;
  OccupancyMap inflated = plain_map;
  // nav2's defaults for a robot of radius 0.22 m.
  inflate(inflated,
          {.inflation_radius = 0.55, .cost_scaling_factor = 3.0, .inscribed_radius = 0.22});
  // The goal and the starts: cells outside the inflation, reachable in both problems.
  auto clear = [&](Cell c) {
    return inflated.cells[c] == Occupancy::Free && inflated.costs[c] == 0;
  };
  Cell goal = plain_map.goals.front();
  double best = 1e300;
  for (std::size_t i = 0; i < inflated.cells.size(); ++i) {
    const Cell c = inflated.cells.cellAt(i);
    const double d = std::hypot(c.x - plain_map.goals.front().x, c.y - plain_map.goals.front().y);
    if (clear(c) && d < best) best = d, goal = c;
  }
  const Problem plain = makeProblem(plain_map, std::vector<Cell>{goal});
  const Problem costed = makeProblem(inflated, std::vector<Cell>{goal});  // W = 1
  ASSERT_TRUE(costed.weighted());
  const Grid<std::uint8_t> reach = reachableFromGoals(costed);
  std::vector<Cell> pool;
  for (std::size_t i = 0; i < reach.size(); ++i) {
    if (reach.values()[i] != 0 && clear(costed.nodes.cellAt(i)))
      pool.push_back(costed.nodes.cellAt(i));
  }
  ASSERT_FALSE(pool.empty());
  std::mt19937 rng(11);
  std::vector<Cell> starts;
  for (int k = 0; k < 12; ++k) {
    starts.push_back(pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)]);
  }
  const Grid<double> clearance = clearanceMap(plain);  // from the map's own walls
  auto minClearance = [&](const Problem& pb) {
    const Solution s = solve(pb);
    EXPECT_TRUE(s.report.converged()) << s.report.brief();
    EXPECT_EQ(checkValidity(pb, s.field).valid_fraction, 1.0);
    std::vector<double> out;
    for (Cell c : starts) {
      const StreamlineResult r = traceStreamline(pb, s.field, {double(c.x), double(c.y)});
      EXPECT_TRUE(r.reached()) << r.reason;
      out.push_back(measurePath(r.points, clearance).min_clearance_cells * res);
    }
    return out;
  };
  const std::vector<double> before = minClearance(plain), after = minClearance(costed);
  const double worst_before = *std::min_element(before.begin(), before.end());
  const double worst_after = *std::min_element(after.begin(), after.end());
  // Inscribed cells are obstacles: no path comes within the robot's radius of a wall.
  EXPECT_GE(worst_after, 0.22 - 0.5 * res) << GetParam();
  EXPECT_GT(worst_after, worst_before) << GetParam();
  double sum_before = 0, sum_after = 0;
  for (std::size_t k = 0; k < starts.size(); ++k) sum_before += before[k], sum_after += after[k];
  EXPECT_GT(sum_after, sum_before) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Ros, InflatedRosMap,
                         ::testing::Values("turtlebot3_world", "nav2_warehouse"));

}  // namespace
}  // namespace hbvp
