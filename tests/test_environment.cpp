#include <gtest/gtest.h>

#include "hbvp/environment.hpp"
#include "hbvp/error.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"

namespace hbvp {
namespace {

TEST(RandomEnvironment, SeededAndReproducible) {
  EnvironmentOptions o;
  o.width = 65;
  o.height = 65;
  o.seed = 7;
  const OccupancyMap a = randomEnvironment(o), b = randomEnvironment(o);
  EXPECT_EQ(a.cells, b.cells);
  ASSERT_EQ(a.goals.size(), 1u);
  EXPECT_EQ(a.goals[0], b.goals[0]);
  o.seed = 8;
  EXPECT_NE(randomEnvironment(o).cells, a.cells);
}

TEST(RandomEnvironment, CoverageAndReachableGoal) {
  EnvironmentOptions o;
  o.width = 129;
  o.height = 97;
  o.obstacle_fraction = 0.25;
  const OccupancyMap m = randomEnvironment(o);
  const MapCounts n = countCells(m);
  const double fraction = static_cast<double>(n.obstacle) / (129.0 * 97.0);
  EXPECT_GE(fraction, 0.25);
  EXPECT_LT(fraction, 0.30);
  const Problem pb = makeProblem(m, {});
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  std::int64_t reachable = 0;
  for (auto v : reach.values()) reachable += v;
  EXPECT_GT(reachable, n.free / 2);  // the goal sits in the largest free region
}

TEST(RandomEnvironment, ValidateNamesField) {
  EnvironmentOptions o;
  o.obstacle_fraction = 0.9;
  EXPECT_THROW(randomEnvironment(o), InputError);
  o = {};
  o.width = 1;
  EXPECT_THROW(randomEnvironment(o), InputError);
}

}  // namespace
}  // namespace hbvp
