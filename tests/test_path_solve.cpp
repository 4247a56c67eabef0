// Streamlines on BVP fields from hbvp::solve (default robust solver) on every shared Moving AI
// map: 1000 random reachable starts per map. Needs the solver (it throws "not implemented"
// until the solver branch is merged). Every path that reports reached must end within
// goal_radius of a goal cell, and no path may touch an obstacle or cut a corner. The reached
// fraction and the discrete validity are printed; they are results, not asserted.
#include <gtest/gtest.h>

#include "hbvp/solver.hpp"
#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

class SolvedStreamlines : public ::testing::TestWithParam<std::string> {};

TEST_P(SolvedStreamlines, ThousandRandomStartsOnTheBvpField) {
  const std::string name = GetParam();
  const OccupancyMap map = testing::readMovingAi(testing::movingAi(name));
  const Cell goal = testing::longestRowGoal(testing::readScen(testing::movingAi(name + ".scen")));
  const Problem pb = makeProblem(map, std::span<const Cell>(&goal, 1));
  const Solution sol = solve(pb);
  ASSERT_EQ(sol.field.width(), pb.width());
  const ValidityReport v = checkValidity(pb, sol.field);
  std::printf("%s: solve %s in %.1f ms, valid %lld/%lld (%.4f)\n", name.c_str(),
              std::string(toString(sol.report.reason)).c_str(), sol.report.time_ms,
              static_cast<long long>(v.valid_cells), static_cast<long long>(v.reachable_cells),
              v.valid_fraction);
  EXPECT_GE(v.valid_fraction, 0.0);
  EXPECT_LE(v.valid_fraction, 1.0);
  testing::checkRandomStreamlines(name, pb, sol.field, 1000);
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, SolvedStreamlines,
                         ::testing::ValuesIn(testing::movingAiMaps()),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp
