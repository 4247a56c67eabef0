// Streamlines on the shared PNG (epic) and ROS maps, read with hbvp::io::readMap: 1000 random
// reachable starts per map, on the Dijkstra descent field (every path must reach) and on the
// BVP field from hbvp::solve (reached paths must be correct; the rate is printed). Needs the
// io readers and the solver (other branches); it links once those are merged.
#include <gtest/gtest.h>

#include "hbvp/io/map_reader.hpp"
#include "hbvp/solver.hpp"
#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

struct ImageCase {
  const char* file;  // relative to shared/maps
  bool goal_pixels;  // epic PNGs: 255 = goal; ROS maps have none
};

/// Goals: the map's own goal pixels, or (ROS maps) the free cell nearest the centre of the
/// free cells' bounding box.
Problem load(const ImageCase& c) {
  io::MapReadOptions o;
  if (c.goal_pixels) o.goal_value = 255;
  const OccupancyMap m = io::readMap(std::string(HBVP_SHARED_DIR) + "/maps/" + c.file, o);
  if (c.goal_pixels) return makeProblem(m, {});
  int x0 = m.width(), x1 = -1, y0 = m.height(), y1 = -1;
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      if (m.cells(x, y) != Occupancy::Free) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  Cell goal{-1, -1};
  double best = 1e18;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d = std::hypot(x - 0.5 * (x0 + x1), y - 0.5 * (y0 + y1));
      if (m.cells(x, y) == Occupancy::Free && d < best) best = d, goal = {x, y};
    }
  }
  return makeProblem(m, std::span<const Cell>(&goal, 1));
}

class ImageStreamlines : public ::testing::TestWithParam<ImageCase> {};

TEST_P(ImageStreamlines, DistanceField) {
  const Problem pb = load(GetParam());
  EXPECT_EQ(
      testing::checkRandomStreamlines(GetParam().file, pb, testing::distanceDescentField(pb), 1000),
      1000);
}

TEST_P(ImageStreamlines, BvpField) {
  const Problem pb = load(GetParam());
  const Solution sol = solve(pb);
  const ValidityReport v = checkValidity(pb, sol.field);
  std::printf("%s: solve %.1f ms, valid fraction %.4f\n", GetParam().file, sol.report.time_ms,
              v.valid_fraction);
  testing::checkRandomStreamlines(GetParam().file, pb, sol.field, 1000);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, ImageStreamlines,
                         ::testing::Values(ImageCase{"epic/umass.png", true},
                                           ImageCase{"epic/c_space.png", true},
                                           ImageCase{"epic/small_maze.png", true},
                                           ImageCase{"epic/large_maze.png", true},
                                           ImageCase{"epic/small_mine.png", true},
                                           ImageCase{"epic/large_mine.png", true},
                                           ImageCase{"epic/willow_garage.png", true},
                                           ImageCase{"ros/turtlebot3_world/map.yaml", false},
                                           ImageCase{"ros/nav2_warehouse/warehouse.yaml", false}),
                         [](const auto& info) { return testing::testName(info.param.file); });

}  // namespace
}  // namespace hbvp
