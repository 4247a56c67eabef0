// Streamlines on every shared Moving AI map, on a legitimate descent field built from the
// Dijkstra field (l = -k * distance): 1000 random reachable starts per map. Every path that
// reports reached must end within goal_radius of a goal cell, and no path may touch an
// obstacle or cut a corner (checked segment by segment, independently of the library).
#include <gtest/gtest.h>

#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

class MapStreamlines : public ::testing::TestWithParam<std::string> {};

TEST_P(MapStreamlines, ThousandRandomStartsOnADistanceField) {
  const std::string name = GetParam();
  const OccupancyMap map = testing::readMovingAi(testing::movingAi(name));
  const Cell goal = testing::longestRowGoal(testing::readScen(testing::movingAi(name + ".scen")));
  const Problem pb = makeProblem(map, std::span<const Cell>(&goal, 1));
  const int reached =
      testing::checkRandomStreamlines(name, pb, testing::distanceDescentField(pb), 1000);
  // The distance field has no spurious maxima, so the tracer must not stall on it.
  EXPECT_EQ(reached, 1000);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, MapStreamlines, ::testing::ValuesIn(testing::movingAiMaps()),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp
