// Streamlines on BVP fields from hbvp::solve (the default robust solver) on every shared map:
// the field is numerically complete (every reachable cell valid), and from random reachable
// starts every streamline reaches the goal, ends within goal_radius of a goal cell, and never
// touches an obstacle or cuts a corner.
#include <gtest/gtest.h>

#include "hbvp/solver.hpp"
#include "shared_maps.hpp"
#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

class SolvedStreamlines : public ::testing::TestWithParam<std::string> {};

TEST_P(SolvedStreamlines, RandomStartsReachTheGoalOnTheBvpField) {
  const std::string name = GetParam();
  const Problem pb = makeProblem(testing::loadSharedMap(name), {});
  const Solution sol = solve(pb);
  ASSERT_TRUE(sol.report.converged()) << toString(sol.report.reason);
  const ValidityReport v = checkValidity(pb, sol.field);
  std::printf("%s: solve %.1f ms, valid %lld/%lld\n", name.c_str(), sol.report.time_ms,
              static_cast<long long>(v.valid_cells), static_cast<long long>(v.reachable_cells));
  EXPECT_EQ(v.valid_cells, v.reachable_cells);
  const int n = testing::kRandomStarts;
  EXPECT_EQ(testing::checkRandomStreamlines(name, pb, sol.field, n), n);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, SolvedStreamlines,
                         ::testing::ValuesIn(testing::sharedMapNames({testing::MapKind::MovingAi,
                                                                      testing::MapKind::Epic,
                                                                      testing::MapKind::Ros})),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp
