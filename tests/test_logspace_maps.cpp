// The default solver on shared maps (../shared/maps): numerically complete fields.
// A subset at full size keeps the runtime modest; bench/bench_logspace.cpp covers every map.
#include <gtest/gtest.h>

#include <string>

#include "hbvp/solver.hpp"
#include "test_logspace_util.hpp"

namespace hbvp {
namespace {

struct MapCase {
  const char* name;
  const char* path;
};

class SharedMap : public ::testing::TestWithParam<MapCase> {};

TEST_P(SharedMap, CompleteFieldForEpsZeroAndOne) {
  const MapCase mc = GetParam();
  const OccupancyMap map = testutil::readShared(std::string(HBVP_SHARED_DIR) + "/maps", mc.path);
  for (const double eps : {0.0, 1.0}) {
    ProblemOptions po;
    po.perturbation.epsilon = eps;
    po.perturbation.direction = {1.0, 0.0};
    const Problem pb = makeProblem(map, {}, po);
    const Solution s = solve(pb);
    SCOPED_TRACE(std::string(mc.name) + " eps " + std::to_string(eps));
    EXPECT_TRUE(s.report.converged()) << toString(s.report.reason);
    EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
    const double mrr = maxRelativeResidual(pb, s.field);
    EXPECT_LE(mrr, 1e-3);
    EXPECT_LE(mrr, SolverOptions{}.tolerance);  // the default tolerance is honoured
    for (double v : s.field.log_q.values()) ASSERT_FALSE(std::isnan(v));
    // Issue 3 (e): every cycle contracts.
    for (std::size_t i = 1; i < s.report.history.size(); ++i) {
      EXPECT_LT(s.report.history[i], s.report.history[i - 1]) << "cycle " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Maps, SharedMap,
    ::testing::Values(MapCase{"arena2", "movingai/arena2.map"},
                      MapCase{"AR0500SR", "movingai/AR0500SR.map"},
                      MapCase{"maze512_1_0", "movingai/maze512-1-0.map"},
                      MapCase{"8room_000", "movingai/8room_000.map"},
                      MapCase{"umass", "epic/umass.png"}, MapCase{"c_space", "epic/c_space.png"},
                      MapCase{"turtlebot3_world", "ros/turtlebot3_world/map.yaml"}),
    [](const ::testing::TestParamInfo<MapCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hbvp
