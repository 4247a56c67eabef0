// checkValidity on real maps: agreement with the naive walk on small crops of the shared
// Moving AI maps, and full-map checks on Dijkstra fields (which must be 100% valid).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hbvp/path.hpp"
#include "hbvp/search.hpp"
#include "shared_maps.hpp"
#include "test_validity_support.hpp"

namespace hbvp {
namespace {

/// A w x h crop of `m` at (x0, y0), with a goal at the free cell nearest the crop's centre.
Problem crop(const OccupancyMap& m, int x0, int y0, int w, int h) {
  OccupancyMap c;
  c.cells = Grid<Occupancy>(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) c.cells(x, y) = m.at({x0 + x, y0 + y});
  Cell goal{-1, -1};
  double best = 1e9;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double d = std::hypot(x - w / 2, y - h / 2);
      if (c.cells(x, y) == Occupancy::Free && d < best) {
        best = d;
        goal = {x, y};
      }
    }
  }
  if (goal.x < 0) {
    goal = {w / 2, h / 2};
    c.cells[goal] = Occupancy::Free;
  }
  return makeProblem(c, std::span<const Cell>(&goal, 1));
}

class ValidityMaps : public ::testing::TestWithParam<std::string> {};

TEST_P(ValidityMaps, CropsAgreeWithNaiveWalk) {
  const OccupancyMap map =
      io::readMovingAiMap(testing::sharedMapPath(testing::sharedMap(GetParam()).file));
  std::mt19937 rng(7);
  long invalid = 0;
  for (int k = 0; k < 6; ++k) {
    const int x0 = static_cast<int>(rng() % static_cast<unsigned>(map.width() - 48));
    const int y0 = static_cast<int>(rng() % static_cast<unsigned>(map.height() - 48));
    const Problem pb = crop(map, x0, y0, 48, 48);
    Grid<double> v = dijkstraField(pb);
    std::normal_distribution<double> noise(0.0, 0.3 + 0.3 * k);
    for (double& x : v.values()) x = std::isinf(x) ? x : x + noise(rng);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (pb.nodes.values()[i] == Node::Goal) v.values()[i] = -1e9;
    const ValidityReport r = checkValidity(pb, v);
    const testing::NaiveValidity ref = testing::naiveValidity(pb, v);
    EXPECT_EQ(r.reachable_cells, ref.reachable);
    EXPECT_EQ(r.valid_cells, ref.valid) << GetParam() << " crop at " << x0 << "," << y0;
    const std::size_t n = std::min<std::size_t>(20, ref.invalid.size());
    ASSERT_EQ(r.invalid_examples.size(), n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(r.invalid_examples[i], ref.invalid[i]);
    invalid += static_cast<long>(ref.invalid.size());
  }
  EXPECT_GT(invalid, 0) << "the noise should create dead ends, or this test checks nothing";
}

TEST_P(ValidityMaps, DijkstraFieldIsFullyValid) {
  const std::string name = GetParam();
  const Problem pb = makeProblem(testing::loadSharedMap(name), {});
  const ValidityReport r = checkValidity(pb, dijkstraField(pb));
  EXPECT_GT(r.reachable_cells, 1000);
  EXPECT_EQ(r.valid_cells, r.reachable_cells);
  // 4-connected distances are also a valid descent value for 8-neighbour steepest descent.
  const ValidityReport r4 = checkValidity(pb, dijkstraField(pb, Connectivity::Four));
  EXPECT_EQ(r4.valid_cells, r4.reachable_cells);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, ValidityMaps,
                         ::testing::ValuesIn(testing::sharedMapNames({testing::MapKind::MovingAi})),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace hbvp
