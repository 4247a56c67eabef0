// Exploration (hbvp/explore.hpp): the frontier, its clusters, and the field that leads every
// known cell to it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hbvp/costs.hpp"
#include "hbvp/error.hpp"
#include "hbvp/explore.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/map_families.hpp"

namespace hbvp {
namespace {

const std::string kOffice = std::string(HBVP_SOURCE_DIR) + "/data/maps/office_partial.yaml";

bool nextToUnknown(const OccupancyMap& m, Cell c) {
  const int dx[] = {-1, 1, 0, 0}, dy[] = {0, 0, -1, 1};
  for (int k = 0; k < 4; ++k) {
    const Cell n{c.x + dx[k], c.y + dy[k]};
    if (m.cells.contains(n) && m.cells[n] == Occupancy::Unknown) return true;
  }
  return false;
}

// A cave whose right part the robot has not seen yet.
OccupancyMap halfSeenCave() {
  OccupancyMap m = generateCave({.width = 129, .height = 129, .seed = 4});
  m.goals.clear();
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 80; x < m.width(); ++x) m.cells(x, y) = Occupancy::Unknown;
  }
  return m;
}

TEST(Explore, FrontierCellsAreFreeCellsNextToUnknownInClusters) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(12, 6, Occupancy::Free);
  for (int y = 0; y < 6; ++y) m.cells(11, y) = Occupancy::Unknown;  // a column of unknown
  m.cells(3, 3) = Occupancy::Unknown;                               // one unknown cell inside
  m.cells(5, 0) = Occupancy::Obstacle;
  const std::vector<Frontier> all = findFrontiers(m, {.min_cluster_size = 1});
  ASSERT_EQ(all.size(), 2u);
  // Ordered by their first cell: column 10 from (10, 0), then the unknown cell's four
  // neighbours from (3, 2), one cluster through their diagonals.
  EXPECT_EQ(all[0].cells.size(), 6u);
  EXPECT_EQ(all[1].cells.size(), 4u);
  for (const Frontier& f : all) {
    for (Cell c : f.cells) {
      EXPECT_EQ(m.cells[c], Occupancy::Free);
      EXPECT_TRUE(nextToUnknown(m, c));
    }
  }
  const std::vector<Frontier> big = findFrontiers(m, {.min_cluster_size = 5});
  ASSERT_EQ(big.size(), 1u);
  EXPECT_EQ(big[0].cells.front(), (Cell{10, 0}));
  EXPECT_THROW(findFrontiers(m, {.min_cluster_size = 0}), InputError);
}

TEST(Explore, PathEndsNextToUnknownAndEveryCellDescendsToTheFrontier) {
  for (const OccupancyMap& map : {io::readMap(kOffice), halfSeenCave()}) {
    GridPoint start{20, 50};
    if (map.width() == 129) {  // the cave: its free cell nearest the left edge's middle
      double best = 1e300;
      for (int y = 0; y < map.height(); ++y) {
        for (int x = 0; x < 40; ++x) {
          const double d = std::hypot(x - 10, y - 64);
          if (map.cells(x, y) == Occupancy::Free && d < best)
            best = d, start = {double(x), double(y)};
        }
      }
    }
    const Exploration e = explore(map, start);
    ASSERT_TRUE(e.solution.report.converged()) << e.solution.report.brief();
    ASSERT_TRUE(e.path.reached()) << e.path.reason;
    ASSERT_TRUE(e.target && e.cluster);
    EXPECT_TRUE(nextToUnknown(map, *e.target));
    const GridPoint end = e.path.points.back();
    EXPECT_LE(std::hypot(end.x - e.target->x, end.y - e.target->y), 1.0 + 1e-9);
    // Every free cell that can reach the frontier descends to it.
    const ValidityReport v = checkValidity(e.problem, e.solution.field, 1);
    EXPECT_GT(v.reachable_cells, 0);
    EXPECT_EQ(v.valid_fraction, 1.0);
  }
}

TEST(Explore, WorksWithCostsAndInflation) {
  OccupancyMap map = io::readMap(kOffice);
  inflate(map, {.inflation_radius = 0.4, .cost_scaling_factor = 3.0, .inscribed_radius = 0.1});
  ExploreOptions o;
  o.problem.cost_weight = 2.0;
  const Exploration e = explore(map, {20, 50}, o);
  EXPECT_TRUE(e.problem.weighted());
  ASSERT_TRUE(e.path.reached()) << e.path.reason;
  EXPECT_TRUE(nextToUnknown(map, *e.target));
  EXPECT_EQ(checkValidity(e.problem, e.solution.field, 1).valid_fraction, 1.0);
}

TEST(Explore, BadInputIsOneClearError) {
  const OccupancyMap office = io::readMap(kOffice);
  EXPECT_THROW(explore(office, {-1, 3}), InputError);    // outside
  EXPECT_THROW(explore(office, {0, 0}), InputError);     // on the wall
  EXPECT_THROW(explore(office, {150, 50}), InputError);  // on unknown space
  ExploreOptions o;
  o.frontier.min_cluster_size = 0;
  EXPECT_THROW(explore(office, {20, 50}, o), InputError);
  OccupancyMap known = office;
  for (Occupancy& c : known.cells.values()) {
    if (c == Occupancy::Unknown) c = Occupancy::Obstacle;
  }
  try {
    explore(known, {20, 50});
    FAIL() << "a map without unknown cells has no frontier";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no frontier"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hbvp
