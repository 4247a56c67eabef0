// Streamlines on every shared Moving AI map, on a legitimate descent field built from the
// Dijkstra field (l = -k * distance): 1000 random reachable starts per map. Every path that
// reports reached must end within goal_radius of a goal cell, and no path may touch an
// obstacle or cut a corner (checked here segment by segment, independently of the library).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hbvp/path.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/search.hpp"
#include "test_path_support.hpp"

namespace hbvp {
namespace {

class MapStreamlines : public ::testing::TestWithParam<std::string> {};

TEST_P(MapStreamlines, ThousandRandomStarts) {
  const std::string name = GetParam();
  const OccupancyMap map = testing::readMovingAi(testing::movingAi(name));
  const Cell goal = testing::longestRowGoal(testing::readScen(testing::movingAi(name + ".scen")));
  const Problem pb = makeProblem(map, std::span<const Cell>(&goal, 1));
  const Grid<double> d = dijkstraField(pb);
  Field f{Grid<double>(pb.width(), pb.height())};
  for (std::size_t i = 0; i < d.size(); ++i) {
    f.log_q.values()[i] = std::isinf(d.values()[i]) ? -std::numeric_limits<double>::infinity()
                                                    : -0.05 * d.values()[i];
  }
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  std::vector<Cell> candidates;
  for (int y = 0; y < pb.height(); ++y)
    for (int x = 0; x < pb.width(); ++x)
      if (reach(x, y) && pb.nodes(x, y) == Node::Free) candidates.push_back({x, y});
  ASSERT_FALSE(candidates.empty());

  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  std::uniform_real_distribution<double> jitter(-0.45, 0.45);
  const StreamlineOptions options;
  int reached = 0;
  long points = 0;
  for (int i = 0; i < 1000; ++i) {
    const Cell c = candidates[pick(rng)];
    const GridPoint s{c.x + jitter(rng), c.y + jitter(rng)};
    const StreamlineResult r = traceStreamline(pb, f, s, options);
    points += static_cast<long>(r.points.size());
    ASSERT_EQ(testing::firstBadSegment(pb, r.points), -1)
        << name << " start (" << s.x << ", " << s.y << ")";
    if (!r.reached()) {
      ADD_FAILURE() << name << " start (" << s.x << ", " << s.y << "): " << r.reason;
      continue;
    }
    ++reached;
    // Ends within goal_radius of the goal cell (the only goal here).
    const GridPoint e = r.points.back();
    EXPECT_LE(std::hypot(e.x - goal.x, e.y - goal.y), options.goal_radius + 1e-12);
  }
  std::printf("%s: %d/1000 reached, %ld points\n", name.c_str(), reached, points);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, MapStreamlines, ::testing::ValuesIn(testing::movingAiMaps()),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace hbvp
