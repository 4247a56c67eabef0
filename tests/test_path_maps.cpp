// Streamlines on every shared map, on a legitimate descent field built from the Dijkstra field
// (l = -k * distance), independent of the BVP solvers: random reachable starts per map. Every
// path must reach, end within goal_radius of a goal cell, and never touch an obstacle or cut
// a corner (checked segment by segment, independently of the library).
#include <gtest/gtest.h>

#include "shared_maps.hpp"
#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

class MapStreamlines : public ::testing::TestWithParam<std::string> {};

TEST_P(MapStreamlines, RandomStartsOnADistanceField) {
  const std::string name = GetParam();
  const Problem pb = makeProblem(testing::loadSharedMap(name), {});
  const int n = testing::kRandomStarts;
  const int reached =
      testing::checkRandomStreamlines(name, pb, testing::distanceDescentField(pb), n);
  // The distance field has no spurious maxima, so the tracer must not stall on it.
  EXPECT_EQ(reached, n);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, MapStreamlines,
                         ::testing::ValuesIn(testing::sharedMapNames({testing::MapKind::MovingAi,
                                                                      testing::MapKind::Epic,
                                                                      testing::MapKind::Ros})),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp
