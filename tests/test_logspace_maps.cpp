// The default solver on every shared map (../shared/maps), for eps = 0 and for eps = 1 with
// v = (1, 0): numerically complete fields (every reachable cell descends to the goal), the
// relative residual of eq. (2) within the default tolerance, no NaN, -inf exactly on
// obstacles and cut-off cells, contracting cycles; and for eps = 0, random streamlines that
// all reach the goal without touching an obstacle or cutting a corner.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "shared_maps.hpp"
#include "test_logspace_util.hpp"
#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

class SharedMapField : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedMapField, CompleteFieldForEpsZeroAndOne) {
  const OccupancyMap map = testing::loadSharedMap(GetParam());
  for (const double eps : {0.0, 1.0}) {
    SCOPED_TRACE(GetParam() + " eps " + std::to_string(eps));
    ProblemOptions po;
    po.perturbation.epsilon = eps;
    po.perturbation.direction = {1.0, 0.0};
    const Problem pb = makeProblem(map, {}, po);
    const Solution s = solve(pb);
    std::printf("%s eps %g: %.1f ms, %s\n", GetParam().c_str(), eps, s.report.time_ms,
                std::string(toString(s.report.reason)).c_str());
    EXPECT_TRUE(s.report.converged()) << toString(s.report.reason);
    // Validity twice: the library's check and the test's own local-maximum oracle.
    const ValidityReport v = checkValidity(pb, s.field);
    EXPECT_EQ(v.valid_cells, v.reachable_cells);
    EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
    const double mrr = maxRelativeResidual(pb, s.field);
    EXPECT_LE(mrr, 1e-3);                       // the bound
    EXPECT_LE(mrr, SolverOptions{}.tolerance);  // and the default tolerance is honoured
    const Grid<std::uint8_t> reach = reachableFromGoals(pb);
    for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
      const double l = s.field.log_q.values()[i];
      ASSERT_FALSE(std::isnan(l));
      const bool cut = pb.nodes.values()[i] == Node::Obstacle || !reach.values()[i];
      ASSERT_EQ(std::isinf(l), cut) << "cell " << i;
    }
    // Issue 3 (e): every cycle contracts.
    for (std::size_t i = 1; i < s.report.history.size(); ++i) {
      EXPECT_LT(s.report.history[i], s.report.history[i - 1]) << "cycle " << i;
    }
    if (eps == 0.0) {
      const int n = testing::kRandomStarts;
      EXPECT_EQ(testing::checkRandomStreamlines(GetParam(), pb, s.field, n), n);
    }
  }
}

/// All sixteen maps; the sanitizer build (memory and UB checks, ~10x slower) takes the ones
/// that solve in well under a second.
std::vector<std::string> mapsToTest() {
#ifdef HBVP_SANITIZED_BUILD
  return {"arena2", "AR0500SR", "maze512-1-0", "umass", "c_space", "turtlebot3_world"};
#else
  return testing::sharedMapNames(
      {testing::MapKind::MovingAi, testing::MapKind::Epic, testing::MapKind::Ros});
#endif
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, SharedMapField, ::testing::ValuesIn(mapsToTest()),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp
