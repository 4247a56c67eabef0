// A*, Dijkstra field and line-of-sight smoothing on synthetic maps (no files needed).
#include <gtest/gtest.h>

#include <cmath>

#include "hbvp/error.hpp"
#include "hbvp/search.hpp"
#include "test_path_support.hpp"

namespace hbvp {
namespace {

using testing::passable;
using testing::randomMap;
using testing::referenceDistances;

Problem withGoal(const OccupancyMap& m, Cell g) {
  OccupancyMap copy = m;
  copy.cells[g] = Occupancy::Free;
  return makeProblem(copy, std::span<const Cell>(&g, 1));
}

/// Every step of a returned path is a legal move, and the reported length is their sum.
void expectLegalPath(const Problem& pb, const SearchResult& r, Connectivity conn) {
  ASSERT_TRUE(r.found);
  double len = 0.0;
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    const Cell a = r.cells[i - 1], b = r.cells[i];
    const int dx = b.x - a.x, dy = b.y - a.y;
    ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0));
    ASSERT_TRUE(passable(pb, b.x, b.y));
    if (dx != 0 && dy != 0) {
      ASSERT_EQ(conn, Connectivity::Eight);
      ASSERT_TRUE(passable(pb, a.x + dx, a.y) && passable(pb, a.x, a.y + dy)) << "corner cut";
      len += std::sqrt(2.0);
    } else {
      len += 1.0;
    }
  }
  EXPECT_NEAR(len, r.length, 1e-9);
}

TEST(AStar, MatchesRelaxationReferenceOnRandomMaps) {
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    const OccupancyMap m = randomMap(23, 17, 0.28, seed);
    const Cell goal{static_cast<int>(seed) % 23, static_cast<int>(seed * 7) % 17};
    const Problem pb = withGoal(m, goal);
    for (Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
      const Grid<double> ref = referenceDistances(pb, conn == Connectivity::Eight);
      const Grid<double> dij = dijkstraField(pb, conn);
      for (int y = 0; y < pb.height(); ++y) {
        for (int x = 0; x < pb.width(); ++x) {
          const double d = ref(x, y);
          if (std::isinf(d)) {
            EXPECT_TRUE(std::isinf(dij(x, y)));
          } else {
            EXPECT_NEAR(dij(x, y), d, 1e-9) << x << "," << y;
          }
          if (!passable(pb, x, y)) continue;
          const SearchResult a = astar(pb, {x, y}, goal, conn);
          const SearchResult b = astar(pb, {x, y}, conn);
          ASSERT_EQ(a.found, std::isfinite(d)) << x << "," << y;
          ASSERT_EQ(b.found, std::isfinite(d));
          if (!a.found) {
            EXPECT_TRUE(a.cells.empty());
            continue;
          }
          EXPECT_NEAR(a.length, d, 1e-9);
          EXPECT_NEAR(b.length, d, 1e-9);
          expectLegalPath(pb, a, conn);
          expectLegalPath(pb, b, conn);
          EXPECT_EQ(a.cells.front(), (Cell{x, y}));
          EXPECT_EQ(a.cells.back(), goal);
        }
      }
    }
  }
}

TEST(AStar, NoCornerCutting) {
  // . #
  // . .   start (0,0), goal (1,1): the diagonal would cut the corner of (1,0).
  OccupancyMap m = randomMap(2, 2, 0.0, 1);
  m.cells(1, 0) = Occupancy::Obstacle;
  const Problem pb = withGoal(m, {1, 1});
  const SearchResult r = astar(pb, {0, 0}, {1, 1});
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.length, 2.0);
  EXPECT_EQ(r.cells.size(), 3u);
  EXPECT_DOUBLE_EQ(dijkstraField(pb)(0, 0), 2.0);
}

TEST(AStar, EdgeCases) {
  OccupancyMap m = randomMap(6, 3, 0.0, 1);
  for (int y = 0; y < 3; ++y) m.cells(3, y) = Occupancy::Obstacle;  // wall: right part cut off
  const Problem pb = withGoal(m, {0, 0});
  const SearchResult same = astar(pb, {0, 0}, {0, 0});
  ASSERT_TRUE(same.found);
  EXPECT_EQ(same.cells.size(), 1u);
  EXPECT_EQ(same.length, 0.0);
  EXPECT_TRUE(astar(pb, {0, 0}).found);
  EXPECT_THROW(astar(pb, {3, 1}), InputError);
  EXPECT_THROW(astar(pb, {-1, 0}), InputError);
  EXPECT_THROW(astar(pb, {0, 0}, {3, 0}), InputError);
  const SearchResult cut = astar(pb, {5, 2});
  EXPECT_FALSE(cut.found);
  EXPECT_TRUE(cut.cells.empty());
  EXPECT_GT(cut.expanded, 0);
  EXPECT_TRUE(std::isinf(dijkstraField(pb)(5, 2)));
  EXPECT_TRUE(std::isinf(dijkstraField(pb)(3, 0)));
}

TEST(AStar, OpenFieldIsOctileAndFourConnectedIsManhattan) {
  const Problem pb = withGoal(randomMap(40, 30, 0.0, 1), {35, 2});
  const SearchResult r8 = astar(pb, {3, 27});
  const SearchResult r4 = astar(pb, {3, 27}, Connectivity::Four);
  EXPECT_NEAR(r8.length, 25.0 * std::sqrt(2.0) + 7.0, 1e-9);
  EXPECT_DOUBLE_EQ(r4.length, 32.0 + 25.0);
  // The octile heuristic is exact here, so (with deeper-first tie-breaking) A* expands little.
  EXPECT_LT(r8.expanded, 200);
}

TEST(LineOfSight, SmoothedPathsStayClearAndShorter) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const OccupancyMap m = randomMap(40, 30, 0.22, seed);
    const Problem pb = withGoal(m, {1, 1});
    const Cell start{38, 28};
    if (!passable(pb, start.x, start.y)) continue;
    const SearchResult r = astar(pb, start);
    if (!r.found) continue;
    const std::vector<GridPoint> s = smoothLineOfSight(pb, r.cells);
    ASSERT_GE(s.size(), 2u);
    EXPECT_EQ(s.front(), centre(r.cells.front()));
    EXPECT_EQ(s.back(), centre(r.cells.back()));
    EXPECT_EQ(testing::firstBadSegment(pb, s), -1) << "seed " << seed;
    double len = 0.0;
    for (std::size_t i = 1; i < s.size(); ++i)
      len += std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y);
    EXPECT_LE(len, r.length + 1e-9);
    EXPECT_LE(s.size(), r.cells.size());
  }
  // Open field: one straight segment.
  const Problem open = withGoal(randomMap(20, 20, 0.0, 1), {0, 0});
  EXPECT_EQ(smoothLineOfSight(open, astar(open, {19, 7}).cells).size(), 2u);
  EXPECT_TRUE(smoothLineOfSight(open, {}).empty());
}

}  // namespace
}  // namespace hbvp
