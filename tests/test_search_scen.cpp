// A* against the optimal lengths of every shared Moving AI scenario file: all rows on the
// small maps, an evenly spread sample of rows on the large ones.
#include <gtest/gtest.h>

#include "hbvp/io/map_reader.hpp"
#include "hbvp/search.hpp"
#include "shared_maps.hpp"

namespace hbvp {
namespace {

struct ScenCase {
  const char* map;
  std::size_t max_rows;  // 0: all rows
};

class ScenLengths : public ::testing::TestWithParam<ScenCase> {};

TEST_P(ScenLengths, AStarEqualsOptimalLength) {
  const ScenCase c = GetParam();
  const std::string file = testing::sharedMapPath(std::string("movingai/") + c.map);
  const OccupancyMap map = io::readMovingAiMap(file);
  const std::vector<io::ScenarioRow> rows = io::readScenario(file + ".scen");
  ASSERT_FALSE(rows.empty());
  // makeProblem needs a goal; A* to a given goal ignores the problem's own goal cells.
  const Cell any = rows.front().goal;
  const Problem pb = makeProblem(map, std::span<const Cell>(&any, 1));
  const std::size_t n = c.max_rows == 0 ? rows.size() : std::min(rows.size(), c.max_rows);
  const double stride = static_cast<double>(rows.size()) / static_cast<double>(n);
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const io::ScenarioRow& r = rows[static_cast<std::size_t>(k * stride)];
    const SearchResult s = astar(pb, r.start, r.goal);
    ASSERT_TRUE(s.found) << c.map << " row " << k;
    EXPECT_NEAR(s.length, r.optimal_length, 1e-4)
        << c.map << " start (" << r.start.x << "," << r.start.y << ")";
    worst = std::max(worst, std::abs(s.length - r.optimal_length));
  }
  RecordProperty("rows_checked", static_cast<int>(n));
  std::printf("%s: %zu rows, max |A* - optimal| = %.3g\n", c.map, n, worst);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, ScenLengths,
                         ::testing::Values(ScenCase{"arena2.map", 0}, ScenCase{"AR0500SR.map", 0},
                                           ScenCase{"maze512-1-0.map", 200},
                                           ScenCase{"8room_000.map", 200},
                                           ScenCase{"random512-10-0.map", 200},
                                           ScenCase{"Berlin_0_512.map", 200},
                                           ScenCase{"Milan_1_1024.map", 200}),
                         [](const auto& info) {
                           std::string s = info.param.map;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace hbvp
