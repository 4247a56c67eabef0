// checkValidity against an independent naive reference on small random maps (no files).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hbvp/error.hpp"
#include "hbvp/path.hpp"
#include "hbvp/search.hpp"
#include "test_validity_support.hpp"

namespace hbvp {
namespace {

using testing::naiveValidity;
using testing::randomMap;

Problem withGoals(OccupancyMap m, std::vector<Cell> goals) {
  for (Cell g : goals) m.cells[g] = Occupancy::Free;
  return makeProblem(m, goals);
}

void expectAgrees(const Problem& pb, const Grid<double>& value, const char* what) {
  const ValidityReport r = checkValidity(pb, value);
  const testing::NaiveValidity ref = naiveValidity(pb, value);
  EXPECT_EQ(r.reachable_cells, ref.reachable) << what;
  EXPECT_EQ(r.valid_cells, ref.valid) << what;
  const std::size_t n = std::min<std::size_t>(20, ref.invalid.size());
  ASSERT_EQ(r.invalid_examples.size(), n) << what;
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(r.invalid_examples[i], ref.invalid[i]) << what;
  if (ref.reachable > 0) {
    EXPECT_DOUBLE_EQ(r.valid_fraction, static_cast<double>(ref.valid) / ref.reachable);
  }
}

TEST(Validity, DistanceFieldsAreFullyValid) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const Problem pb = withGoals(randomMap(31, 23, 0.3, seed), {{15, 11}, {2, 20}});
    const Grid<double> d = dijkstraField(pb);
    const ValidityReport r = checkValidity(pb, d);
    EXPECT_GT(r.reachable_cells, 0);
    EXPECT_EQ(r.valid_cells, r.reachable_cells);
    EXPECT_DOUBLE_EQ(r.valid_fraction, 1.0);
    EXPECT_TRUE(r.invalid_examples.empty());
    expectAgrees(pb, d, "distance");
  }
}

TEST(Validity, AgreesWithNaiveWalkOnNoisyFields) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Problem pb = withGoals(randomMap(29, 19, 0.2, seed), {{3, 4}});
    Grid<double> v = dijkstraField(pb);
    std::mt19937 rng(seed);
    // Noise of growing strength turns more and more cells into dead ends.
    std::normal_distribution<double> noise(0.0, 0.15 * seed);
    for (double& x : v.values()) x = std::isinf(x) ? x : x + noise(rng);
    v(3, 4) = -100.0;  // keep the goal lowest
    expectAgrees(pb, v, "noisy");
    // Plateaus (ties) and quantised values.
    for (double& x : v.values()) x = std::isinf(x) ? x : std::round(x / 3.0);
    expectAgrees(pb, v, "quantised");
  }
}

TEST(Validity, PlantedLocalMinimumIsReported) {
  const Problem pb = withGoals(randomMap(40, 9, 0.0, 1), {{0, 4}});
  Grid<double> v = dijkstraField(pb);
  const ValidityReport clean = checkValidity(pb, v);
  ASSERT_EQ(clean.valid_cells, clean.reachable_cells);
  v(30, 4) = 0.5;  // far from the goal, lower than all its neighbours: a trap
  const ValidityReport r = checkValidity(pb, v);
  const testing::NaiveValidity ref = naiveValidity(pb, v);
  EXPECT_LT(r.valid_cells, r.reachable_cells);
  EXPECT_EQ(r.reachable_cells - r.valid_cells, static_cast<long>(ref.invalid.size()));
  EXPECT_NE(std::find(ref.invalid.begin(), ref.invalid.end(), Cell{30, 4}), ref.invalid.end());
  // Cells whose descent runs into the trap are invalid; the goal side (x <= 28, whose walks
  // never meet column 29 or beyond) stays valid.
  for (Cell c : ref.invalid) EXPECT_GE(c.x, 29);
  EXPECT_NE(std::find(ref.invalid.begin(), ref.invalid.end(), Cell{29, 4}), ref.invalid.end());
  EXPECT_EQ(std::find(ref.invalid.begin(), ref.invalid.end(), Cell{29, 0}), ref.invalid.end());
  long goal_side = 0;
  for (int y = 0; y < 9; ++y) goal_side += 29;
  EXPECT_GE(r.valid_cells, goal_side - 1);  // the goal cell itself is not counted
  expectAgrees(pb, v, "planted");
}

TEST(Validity, FieldOverloadUsesMinusLogQAndSkipsCutOffCells) {
  OccupancyMap m = randomMap(12, 5, 0.0, 1);
  for (int y = 0; y < 5; ++y) m.cells(6, y) = Occupancy::Obstacle;  // right half cut off
  const Problem pb = withGoals(m, {{0, 0}});
  const Grid<double> d = dijkstraField(pb);
  Field f{Grid<double>(12, 5)};
  for (std::size_t i = 0; i < d.size(); ++i) {
    f.log_q.values()[i] =
        std::isinf(d.values()[i]) ? -std::numeric_limits<double>::infinity() : -0.3 * d.values()[i];
  }
  const ValidityReport r = checkValidity(pb, f);
  EXPECT_EQ(r.reachable_cells, 6 * 5 - 1);  // free, 4-connected to the goal, goal excluded
  EXPECT_EQ(r.valid_cells, r.reachable_cells);
  f.log_q(4, 2) = 0.5;  // above the goal's 0: ln q maximum = p minimum, a trap
  EXPECT_LT(checkValidity(pb, f).valid_cells, r.reachable_cells);
  EXPECT_THROW(checkValidity(pb, Grid<double>(3, 3)), InputError);
}

}  // namespace
}  // namespace hbvp
