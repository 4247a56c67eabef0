// Traversal costs in nav2's terms (hbvp/costs.hpp): the absorption model's stencil, uniform
// costs, the route a growing weight chooses, nav2's special values, inflation, every solver on
// a costed map, and NavFn's cost model in the searches.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hbvp/anytime.hpp"
#include "hbvp/costs.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/replan.hpp"
#include "hbvp/search.hpp"
#include "hbvp/solver.hpp"
#include "solve_oracle.hpp"

namespace hbvp {
namespace {

const std::string kTwoRoutes = std::string(HBVP_SOURCE_DIR) + "/data/maps/two_routes.map";

// two_routes with cost `c` on the upper (short) corridor between the two halls.
OccupancyMap twoRoutes(std::uint8_t c) {
  OccupancyMap map = io::readMap(kTwoRoutes);
  Grid<std::uint8_t> layer(map.width(), map.height(), 0);
  for (int y = 1; y <= 5; ++y) {
    for (int x = 10; x <= 53; ++x) layer(x, y) = c;
  }
  layCosts(map, layer);
  return map;
}

Problem problemFor(const OccupancyMap& map, Cell goal, double w) {
  ProblemOptions po;
  po.cost_weight = w;
  return makeProblem(map, std::vector<Cell>{goal}, po);
}

// The deepest row the streamline from (60, 3) to (3, 3) visits: about 3 on the upper route,
// about 36 on the lower one.
double deepestRow(double w) {
  const Problem pb = problemFor(twoRoutes(252), {3, 3}, w);
  const Solution s = solve(pb);
  EXPECT_TRUE(s.report.converged()) << s.report.brief();
  const StreamlineResult r = traceStreamline(pb, s.field, {60, 3});
  EXPECT_TRUE(r.reached()) << r.reason;
  double deepest = 0.0;
  for (GridPoint p : r.points) deepest = std::max(deepest, p.y);
  return deepest;
}

TEST(Costs, StencilAbsorbsAsDocumented) {
  // sigma = (cosh kappa - 1) / 2 with kappa = W c / 252: exp(-kappa x) solves
  // q (1 + sigma) = the mean of q's four neighbours (a plane wave along x).
  for (double kappa : {0.0, 0.1, 1.0, 3.0}) {
    const double f = absorptionFactor(kappa);
    const double mean = (std::exp(-kappa) + std::exp(kappa) + 2.0) / 4.0;  // q(x) = 1
    EXPECT_NEAR(mean * f, 1.0, 1e-12) << kappa;
  }
  OccupancyMap map = io::readMap(kTwoRoutes);
  Grid<std::uint8_t> layer(map.width(), map.height(), 0);
  layer(5, 20) = 126;  // in the left hall
  layCosts(map, layer);
  const Problem pb = problemFor(map, {3, 3}, 2.0);
  const Stencil s = pb.stencil(5, 20);
  EXPECT_NEAR(s.left + s.right + s.up + s.down, absorptionFactor(2.0 * 126 / 252.0), 1e-15);
  EXPECT_EQ(pb.stencil(6, 20), stencilFor(0.0, {1, 0}));  // a free cell keeps eq. (2)
}

TEST(Costs, UniformCostsGiveTheHomogeneousField) {
  // Costs count relative to the cheapest free cell: a uniform layer is no preference.
  for (const OccupancyMap& base :
       {io::readMap(kTwoRoutes), generateCave({.width = 129, .height = 129, .seed = 3})}) {
    const Cell goal = base.goals.empty() ? Cell{3, 3} : base.goals.front();
    OccupancyMap costed = base;
    layCosts(costed, Grid<std::uint8_t>(base.width(), base.height(), 100));
    const Problem plain = problemFor(base, goal, 1.0), uniform = problemFor(costed, goal, 1.0);
    EXPECT_TRUE(uniform.uniform());
    for (Method m : {Method::Hbvp, Method::Gs}) {
      SolverOptions so;
      so.method = m;
      const Solution a = solve(plain, so), b = solve(uniform, so);
      EXPECT_EQ(a.field.log_q.values(), b.field.log_q.values()) << toString(m);
    }
  }
}

TEST(Costs, ThePathMovesToTheCheapRouteAsTheWeightGrows) {
  EXPECT_LT(deepestRow(0.0), 10.0);  // no costs: the short route
  bool cheap = false;
  for (double w : {0.5, 1.0, 1.5, 2.0, 4.0, 10.0}) {
    const bool lower = deepestRow(w) > 30.0;
    EXPECT_TRUE(lower || !cheap) << "back to the costly route at W = " << w;
    cheap = cheap || lower;
  }
  EXPECT_TRUE(cheap) << "the path never left the costly corridor";
}

TEST(Costs, Nav2ValuesAreObstaclesUnknownAndCosts) {
  Grid<std::uint8_t> values(6, 1);
  const std::uint8_t v[] = {0, 100, 252, 253, 254, 255};
  for (int x = 0; x < 6; ++x) values(x, 0) = v[x];
  const OccupancyMap m = costmapToMap(values);
  EXPECT_EQ(m.cells(0, 0), Occupancy::Free);
  EXPECT_EQ(m.cells(1, 0), Occupancy::Free);
  EXPECT_EQ(m.cells(2, 0), Occupancy::Free);
  EXPECT_EQ(m.cells(3, 0), Occupancy::Obstacle);  // inscribed: the robot's centre collides
  EXPECT_EQ(m.cells(4, 0), Occupancy::Obstacle);  // lethal
  EXPECT_EQ(m.cells(5, 0), Occupancy::Unknown);
  EXPECT_EQ(m.costs(1, 0), 100);
  EXPECT_EQ(m.costs(2, 0), 252);
  // A goal on an inscribed cell is a goal on an obstacle.
  EXPECT_THROW(makeProblem(m, std::vector<Cell>{{3, 0}}), InputError);
  // A problem whose costs hold an obstacle's value is malformed.
  Problem pb = makeProblem(m, std::vector<Cell>{{0, 0}});
  pb.costs(1, 0) = 253;
  EXPECT_THROW(pb.validate(), InputError);
}

TEST(Costs, LayersKeepTheMapsObstaclesAndTheHigherCost) {
  OccupancyMap map = io::readMap(kTwoRoutes);
  Grid<std::uint8_t> a(map.width(), map.height(), 0), b(map.width(), map.height(), 0);
  a(5, 5) = 50, b(5, 5) = 80, b(6, 5) = 254, a(0, 0) = 0;
  layCosts(map, a);
  layCosts(map, b);
  EXPECT_EQ(map.costs(5, 5), 80);
  EXPECT_EQ(map.cells(6, 5), Occupancy::Obstacle);
  EXPECT_EQ(map.cells(0, 0), Occupancy::Obstacle);  // the map's own wall stays
  EXPECT_THROW(layCosts(map, Grid<std::uint8_t>(3, 3, 0)), InputError);
}

TEST(Costs, CostmapFilesAsNav2SavesThem) {
  const auto dir = std::filesystem::temp_directory_path() / "hbvp-costmap-test";
  std::filesystem::create_directories(dir);
  auto pgm = [&](const char* name, std::vector<unsigned char> px) {
    std::ofstream f(dir / name, std::ios::binary);
    f << "P5\n3 2\n255\n";
    f.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size()));
  };
  // costmap_2d's own values (Costmap2D::saveMap), read as they are.
  pgm("costs.pgm", {0, 120, 252, 253, 254, 255});
  // The costmap topic saved by map_saver_cli --mode raw: nav2's occupancy values.
  pgm("topic.pgm", {0, 50, 98, 99, 100, 255});
  pgm("bad.pgm", {0, 50, 98, 99, 100, 120});
  for (const char* image : {"topic.pgm", "bad.pgm"}) {
    std::ofstream(dir / (std::string(image) + ".yaml"))
        << "image: " << image << "\nresolution: 0.05\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
        << "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: raw\n";
  }
  const OccupancyMap costs = io::readCostmap(dir / "costs.pgm");
  const OccupancyMap topic = io::readCostmap(dir / "topic.pgm.yaml");
  ASSERT_EQ(costs.width(), 3);
  ASSERT_EQ(topic.width(), 3);
  EXPECT_EQ(costs.costs(1, 0), 120);
  EXPECT_EQ(topic.costs(1, 0), 1 + 251 * 49 / 97);  // nav2's translation, inverted
  EXPECT_EQ(topic.costs(2, 0), 252);
  for (const OccupancyMap* m : {&costs, &topic}) {
    EXPECT_EQ(m->cells(0, 1), Occupancy::Obstacle);  // inscribed
    EXPECT_EQ(m->cells(1, 1), Occupancy::Obstacle);  // lethal
    EXPECT_EQ(m->cells(2, 1), Occupancy::Unknown);
  }
  EXPECT_TRUE(topic.geometry.has_value());
  EXPECT_THROW(io::readCostmap(dir / "bad.pgm.yaml"), InputError);  // 120 is no occupancy
  const Grid<std::uint8_t> layer = io::readCostLayer(dir / "costs.pgm");
  EXPECT_EQ(layer(2, 1), 255);
  EXPECT_EQ(layer(1, 0), 120);
  EXPECT_THROW(io::readCostmap(dir / "costs.txt"), InputError);
  std::filesystem::remove_all(dir);
}

TEST(Costs, InflationFollowsNav2sLayer) {
  OccupancyMap map;
  map.cells = Grid<Occupancy>(60, 41, Occupancy::Free);
  for (int y = 0; y < 41; ++y) map.cells(0, y) = Occupancy::Obstacle;
  map.geometry = MapGeometry{.resolution = 0.1, .origin = {}};
  inflate(map, {.inflation_radius = 2.0, .cost_scaling_factor = 3.0, .inscribed_radius = 0.25});
  // Along row 20, 2.1 m from the map's edges above and below: distances in metres from the
  // wall at x = 0 (0.1 m a cell).
  EXPECT_EQ(map.cells(2, 20), Occupancy::Obstacle);  // 0.2 m, inside the inscribed radius
  EXPECT_EQ(map.cells(3, 20), Occupancy::Free);
  for (int x = 3; x <= 20; ++x) {
    EXPECT_EQ(map.costs(x, 20), std::lround(252.0 * std::exp(-3.0 * (0.1 * x - 0.25)))) << x;
  }
  EXPECT_EQ(map.costs(21, 20), 0);  // beyond the inflation radius
  EXPECT_THROW(inflate(map, {.inflation_radius = -1.0}), InputError);
  EXPECT_THROW(inflate(map, {.cost_scaling_factor = NAN}), InputError);
}

TEST(Costs, WeightOutOfRangeIsRejected) {
  const OccupancyMap map = twoRoutes(100);
  for (double w : {-0.5, 10.5, double(NAN)}) {
    EXPECT_THROW(problemFor(map, {3, 3}, w), InputError) << w;
  }
}

// A 65 x 65 cave inflated by 4 cells: every solver meets the relative residual of the default
// and agrees with a direct solve of the absorbing system.
class EverySolver : public ::testing::TestWithParam<Method> {};

TEST_P(EverySolver, ConvergesToTheDirectSolve) {
  OccupancyMap map = generateCave({.width = 65, .height = 65, .seed = 2});
  const Cell goal = map.goals.front();
  map.goals.clear();
  inflate(map, {.inflation_radius = 4.0, .cost_scaling_factor = 0.5, .inscribed_radius = 0.0});
  const Problem pb = problemFor(map, goal, 1.0);
  ASSERT_TRUE(pb.weighted());
  SolverOptions so;
  so.method = GetParam();
  so.criterion = StopCriterion::RelativeResidual;
  so.tolerance = 1e-8;
  if (GetParam() == Method::Sor) so.sor_omega = 1.5;  // the paper's omega is the Laplacian's
  const Solution s = solve(pb, so);
  ASSERT_TRUE(s.report.converged()) << s.report.brief();
  EXPECT_LE(maxRelativeResidual(pb, s.field), 1e-6);
  EXPECT_EQ(checkValidity(pb, s.field, 1).valid_fraction, 1.0);
  const Grid<double> q = testing::directSolveQ(pb);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.values()[i] > 0.0) {
      EXPECT_NEAR(s.field.log_q.values()[i], std::log(q.values()[i]), 1e-5) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Costs, EverySolver,
                         ::testing::Values(Method::Hbvp, Method::HbvpPaper, Method::Sor, Method::Gs,
                                           Method::GsRedBlack, Method::LogGs),
                         [](const auto& info) {
                           std::string name(toString(info.param));
                           std::erase(name, '-');
                           return name;
                         });

TEST(Costs, AnytimeAndReplanTakeCosts) {
  OccupancyMap map = twoRoutes(252);
  const Problem pb = problemFor(map, {3, 3}, 2.0);
  const std::vector<LevelField> levels = solveAnytime(pb);
  ASSERT_FALSE(levels.empty());
  EXPECT_TRUE(levels.back().report.converged());
  EXPECT_EQ(checkValidity(pb, levels.back().field, 1).valid_fraction, 1.0);
  EXPECT_GT(
      [&] {
        double deepest = 0;
        for (GridPoint p : traceStreamline(pb, levels.back().field, {60, 3}).points)
          deepest = std::max(deepest, p.y);
        return deepest;
      }(),
      30.0);

  ProblemOptions po;
  po.cost_weight = 2.0;
  Replanner planner(map, std::vector<Cell>{{3, 3}}, po);
  const ReplanReport r =
      planner.apply(std::vector<CellEdit>{{EditKind::Obstacle, {30, 36}, {30, 38}}});
  EXPECT_TRUE(r.solve.converged()) << r.solve.brief();
  EXPECT_LE(maxRelativeResidual(planner.problem(), planner.field()), 1e-6);
  EXPECT_TRUE(planner.problem().weighted());
}

TEST(Costs, SearchUsesNavFnsCostModel) {
  // NavFn: 50 + 0.8 c per cell entered, in free steps: a move into a cell of cost c costs
  // its length times 1 + 0.016 c.
  const OccupancyMap map = twoRoutes(252);
  const Problem pb = problemFor(map, {3, 3}, 1.0);
  const SearchResult costed = astar(pb, {60, 3});
  const SearchResult plain = astar(problemFor(map, {3, 3}, 0.0), {60, 3});
  ASSERT_TRUE(costed.found && plain.found);
  EXPECT_EQ(plain.cost, plain.length);
  EXPECT_GT(costed.length, plain.length + 40.0);  // around by the lower route
  const Grid<double> d = dijkstraField(pb);
  EXPECT_NEAR(d(60, 3), costed.cost, 1e-9);
}

}  // namespace
}  // namespace hbvp
