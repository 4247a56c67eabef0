// The generated map families (hbvp/map_families.hpp): reproducible, shaped as documented, and
// solved by the default solver to a valid field within the tolerance at every eps the
// benchmarks use, at small sizes.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "hbvp/error.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"

namespace hbvp {
namespace {

double obstacleFraction(const OccupancyMap& m) {
  return static_cast<double>(countCells(m).obstacle) / static_cast<double>(m.cells.size());
}

std::int64_t reachableCells(const OccupancyMap& m) {
  const Grid<std::uint8_t> reach = reachableFromGoals(makeProblem(m, {}));
  std::int64_t n = 0;
  for (auto v : reach.values()) n += v;
  return n;
}

// Free cells and goals of a map, and the 4-neighbour pairs among them.
std::pair<std::int64_t, std::int64_t> cellsAndEdges(const OccupancyMap& m) {
  std::int64_t cells = 0, edges = 0;
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      if (m.at({x, y}) != Occupancy::Free) continue;
      ++cells;
      edges += (m.at({x + 1, y}) == Occupancy::Free) + (m.at({x, y + 1}) == Occupancy::Free);
    }
  }
  return {cells, edges};
}

TEST(MapFamilies, SeededAndReproducible) {
  const std::vector<std::function<OccupancyMap(std::uint64_t)>> makers = {
      [](std::uint64_t s) { return generateCave({.width = 80, .height = 60, .seed = s}); },
      [](std::uint64_t s) { return generateClutter({.width = 80, .height = 60, .seed = s}); },
      [](std::uint64_t s) { return generateMaze({.width = 80, .height = 60, .seed = s}); },
      [](std::uint64_t s) {
        return generateRooms({.width = 80, .height = 60, .seed = s, .room = 9});
      },
      [](std::uint64_t s) { return generateWarehouse({.width = 80, .height = 60, .seed = s}); },
  };
  for (const auto& make : makers) {
    const OccupancyMap a = make(3), b = make(3), c = make(4);
    EXPECT_EQ(a.cells, b.cells);
    ASSERT_EQ(a.goals.size(), 1u);
    EXPECT_EQ(a.goals, b.goals);
    EXPECT_NE(a.cells, c.cells);
    EXPECT_EQ(a.at(a.goals[0]), Occupancy::Free);
  }
}

TEST(MapFamilies, ClutterDensity) {
  for (double d : {0.1, 0.2, 0.3, 0.4}) {
    const OccupancyMap m = generateClutter({.width = 200, .height = 200, .density = d});
    EXPECT_NEAR(obstacleFraction(m), d, 0.01) << d;
  }
}

TEST(MapFamilies, CavesAreSmoothed) {
  // Without smoothing a cave is clutter at its fill; the 5-of-9 rule merges rock into walls,
  // so single rock cells with 8 free neighbours, common in the clutter, all but vanish.
  auto isolatedRock = [](const OccupancyMap& m) {
    int n = 0;
    for (int y = 1; y + 1 < m.height(); ++y) {
      for (int x = 1; x + 1 < m.width(); ++x) {
        if (m.at({x, y}) != Occupancy::Obstacle) continue;
        int rock = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) rock += m.at({x + dx, y + dy}) == Occupancy::Obstacle;
        n += rock == 1;
      }
    }
    return n;
  };
  const OccupancyMap raw = generateCave({.width = 200, .height = 200, .steps = 0});
  EXPECT_NEAR(obstacleFraction(raw), 0.45, 0.01);
  const OccupancyMap m = generateCave({.width = 200, .height = 200});
  EXPECT_GT(isolatedRock(raw), 100);
  EXPECT_LT(isolatedRock(m), isolatedRock(raw) / 20);
  EXPECT_GT(reachableCells(m), countCells(m).free / 2);
}

TEST(MapFamilies, PerfectMazeIsATree) {
  // Corridors 1 wide: the free cells form one tree (edges = cells - 1), all reachable.
  const OccupancyMap m = generateMaze({.width = 101, .height = 81, .seed = 5, .corridor = 1});
  const auto [cells, edges] = cellsAndEdges(m);
  EXPECT_EQ(edges, cells - 1);
  EXPECT_EQ(reachableCells(m), cells);
  // Wider corridors: every free cell is still reachable, the lattice is carved whole.
  const OccupancyMap wide = generateMaze({.width = 101, .height = 81, .seed = 5, .corridor = 3});
  EXPECT_EQ(reachableCells(wide), cellsAndEdges(wide).first);
  EXPECT_EQ(wide.at({1, 1}), Occupancy::Free);
  EXPECT_EQ(wide.at({0, 1}), Occupancy::Obstacle);
}

TEST(MapFamilies, RoomsAreAllJoined) {
  const OccupancyMap m = generateRooms({.width = 101, .height = 101, .room = 9, .extra_doors = 0});
  const auto [cells, edges] = cellsAndEdges(m);
  EXPECT_EQ(reachableCells(m), cells);
  // 10 x 10 rooms of 9 x 9: a spanning tree has 99 doors.
  EXPECT_EQ(cells, 100 * 81 + 99);
  const OccupancyMap loops = generateRooms({.width = 101, .height = 101, .room = 9});
  EXPECT_GT(cellsAndEdges(loops).first, cells);
  // Walls 3 thick: 8 x 8 rooms of 9 x 9 (pitch 12), each door a tunnel of 3 cells.
  const OccupancyMap thick =
      generateRooms({.width = 101, .height = 101, .room = 9, .extra_doors = 0, .wall = 3});
  const auto [thick_cells, thick_edges] = cellsAndEdges(thick);
  EXPECT_EQ(reachableCells(thick), thick_cells);
  EXPECT_EQ(thick_cells, 64 * 81 + 63 * 3);
  EXPECT_EQ(thick_edges, 64 * 144 + 63 * 4);  // a room's 2 * 9 * 8 edges; a tunnel's 4
  EXPECT_EQ(thick.at({2, 3}), Occupancy::Obstacle);
  EXPECT_EQ(thick.at({3, 3}), Occupancy::Free);
}

TEST(MapFamilies, WarehouseHasWallsRacksAndPallets) {
  const OccupancyMap m = generateWarehouse({.width = 160, .height = 120});
  for (int x = 0; x < m.width(); ++x) {
    EXPECT_EQ(m.at({x, 0}), Occupancy::Obstacle);
    EXPECT_EQ(m.at({x, m.height() - 1}), Occupancy::Obstacle);
  }
  const double f = obstacleFraction(m);
  EXPECT_GT(f, 0.1);
  EXPECT_LT(f, 0.4);
  EXPECT_GT(reachableCells(m), countCells(m).free * 9 / 10);
}

TEST(MapFamilies, ValidateNamesTheField) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([] { generateClutter({.density = 0.95}); }),
            "clutter.density = 0.95: must lie in [0, 0.9]");
  EXPECT_EQ(message([] { generateCave({.steps = -1}); }), "cave.steps = -1: must lie in [0, 100]");
  EXPECT_EQ(message([] { generateMaze({.corridor = 0}); }), "maze.corridor = 0: must be >= 1");
  EXPECT_NE(message([] {
              generateRooms({.width = 5, .height = 5, .room = 9});
            }).find("rooms.width x height = 5x5"),
            std::string::npos);
  EXPECT_EQ(message([] { generateRooms({.wall = 0}); }), "rooms.wall = 0: must be >= 1");
  EXPECT_EQ(message([] { generateWarehouse({.aisle = 0}); }), "warehouse.aisle = 0: must be >= 1");
  EXPECT_EQ(message([] { generateCave({.width = 3, .height = 3, .fill = 1.0, .steps = 0}); }),
            "cave: no free cell left for the goal");
}

// Every family, solved by the default solver at the eps the benchmarks use: converged within
// the tolerance and valid from every reachable cell.
struct FamilyCase {
  std::string name;
  std::function<OccupancyMap()> make;
};

class FamilySolve : public ::testing::TestWithParam<std::tuple<int, double>> {};

std::vector<FamilyCase> familyCases() {
  return {
      {"cave", [] { return generateCave({.width = 160, .height = 160, .seed = 2}); }},
      {"clutter10", [] { return generateClutter({.width = 129, .height = 129, .density = 0.1}); }},
      {"clutter20", [] { return generateClutter({.width = 129, .height = 129, .density = 0.2}); }},
      {"clutter30", [] { return generateClutter({.width = 129, .height = 129, .density = 0.3}); }},
      {"clutter40", [] { return generateClutter({.width = 129, .height = 129, .density = 0.4}); }},
      {"maze1", [] { return generateMaze({.width = 129, .height = 129, .corridor = 1}); }},
      {"maze3", [] { return generateMaze({.width = 129, .height = 129, .corridor = 3}); }},
      {"maze5", [] { return generateMaze({.width = 129, .height = 129, .corridor = 5}); }},
      {"rooms", [] { return generateRooms({.width = 129, .height = 129, .room = 14}); }},
      {"rooms3",
       [] { return generateRooms({.width = 129, .height = 129, .room = 14, .wall = 3}); }},
      {"warehouse", [] { return generateWarehouse({.width = 160, .height = 129}); }},
  };
}

TEST_P(FamilySolve, ValidWithinTolerance) {
  const auto [index, eps] = GetParam();
  const FamilyCase c = familyCases()[static_cast<std::size_t>(index)];
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  po.perturbation.direction = {0.6, 0.8};
  const Problem pb = makeProblem(c.make(), {}, po);
  const SolverOptions so;
  const Solution s = solve(pb, so);
  EXPECT_TRUE(s.report.converged()) << c.name << " eps " << eps << ": " << s.report.note;
  EXPECT_LE(maxRelativeResidual(pb, s.field), 1.01 * so.tolerance) << c.name << " eps " << eps;
  EXPECT_EQ(checkValidity(pb, s.field).valid_fraction, 1.0) << c.name << " eps " << eps;
}

INSTANTIATE_TEST_SUITE_P(Families, FamilySolve,
                         ::testing::Combine(::testing::Range(0, 11),
                                            ::testing::Values(0.0, 0.5, 1.0, 1.9)));

}  // namespace
}  // namespace hbvp
