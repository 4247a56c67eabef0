// The default solver on every shared map (../shared/maps), both of its paths: the log-space
// solver alone (hbvp.linear_first = false) for eps = 0 and for eps = 1 with v = (1, 0),
// and the default (q-space FMG first, log space when it gives up) for eps = 0 on every map and
// eps = 1 on the small ones (elsewhere the q-space attempt underflows and the log-space path
// runs, which the first suite covers). Checked: numerically complete fields (every reachable
// cell descends to the goal), the relative residual of eq. (2) within the default tolerance,
// no NaN, -inf exactly on obstacles and cut-off cells, contracting log-space cycles; and for
// eps = 0, random streamlines that all reach the goal without touching an obstacle or cutting
// a corner.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "shared_maps.hpp"
#include "test_field_checks.hpp"
#include "test_logspace_util.hpp"
#include "test_path_streamline_check.hpp"

namespace hbvp {
namespace {

/// The small maps: the sanitizer build (memory and UB checks, ~10x slower) takes only these.
const std::vector<std::string> kSmallMaps = {"arena2", "AR0500SR", "maze512-1-0",
                                             "umass",  "c_space",  "turtlebot3_world"};

bool isSmall(const std::string& name) {
  for (const std::string& m : kSmallMaps)
    if (m == name) return true;
  return false;
}

/// Solves `name` at eps with `so`, checks the field and the report, and returns the report.
SolveReport checkMap(const std::string& name, const OccupancyMap& map, double eps,
                     const SolverOptions& so) {
  SCOPED_TRACE(name + " eps " + std::to_string(eps));
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  po.perturbation.direction = {1.0, 0.0};
  const Problem pb = makeProblem(map, {}, po);
  const Solution s = solve(pb, so);
  std::printf("%s eps %g: %.1f ms, %s, %s\n", name.c_str(), eps, s.report.time_ms,
              std::string(toString(s.report.reason)).c_str(),
              std::string(toString(s.report.path)).c_str());
  if (!so.hbvp.linear_first) {
    EXPECT_EQ(s.report.path, SolvePath::LogSpace);
  }
  EXPECT_TRUE(s.report.converged()) << toString(s.report.reason);
  // Validity twice: the library's check and the test's own local-maximum oracle.
  const ValidityReport v = checkValidity(pb, s.field);
  EXPECT_EQ(v.valid_cells, v.reachable_cells);
  EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
  const double mrr = maxRelativeResidual(pb, s.field);
  EXPECT_LE(mrr, 1e-3);                       // the bound
  EXPECT_LE(mrr, SolverOptions{}.tolerance);  // and the default tolerance is honoured
  testutil::expectInfExactlyAtCutCells(pb, s.field);
  // Issue 3 (e): every cycle of the log-space polish contracts. (The q-space paths stop
  // on the max-norm of the relative residual, which is not monotone in their first cycles.)
  if (s.report.path == SolvePath::LogSpace) {
    for (std::size_t i = 1; i < s.report.history.size(); ++i) {
      EXPECT_LT(s.report.history[i], s.report.history[i - 1]) << "cycle " << i;
    }
  }
  if (eps == 0.0) {
    const int n = testing::kRandomStarts;
    EXPECT_EQ(testing::checkRandomStreamlines(name, pb, s.field, n), n);
  }
  return s.report;
}

/// The maps whose default solve is not the q-space attempt on Galerkin levels alone: a tree
/// (exact elimination), and two mazes whose attempt gives up (numerics.md).
bool needsFallback(const std::string& name) {
  return name == "maze512-1-0" || name == "small_maze" || name == "large_maze";
}

class SharedMapField : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedMapField, LogSpaceCompleteForEpsZeroAndOne) {
  const OccupancyMap map = testing::loadSharedMap(GetParam());
  SolverOptions so;
  so.hbvp.linear_first = false;
  so.hbvp.tree_solve = false;  // the band sweep on maze512-1-0 too
  for (const double eps : {0.0, 1.0}) checkMap(GetParam(), map, eps, so);
}

TEST_P(SharedMapField, DefaultComplete) {
  const OccupancyMap map = testing::loadSharedMap(GetParam());
  const SolveReport r = checkMap(GetParam(), map, 0.0, SolverOptions{});
  // Everywhere else the Galerkin attempt converges by itself, with no note of a fallback
  // (nav2_warehouse stalled at 3e-4 and needed dilated-mask cycles before converged nodes
  // left the coarse correction, fmg_linear.cpp kDropBelow).
  if (!needsFallback(GetParam())) {
    EXPECT_EQ(r.path, SolvePath::QSpaceFmg);
    EXPECT_EQ(r.note, "");
  }
  if (isSmall(GetParam())) checkMap(GetParam(), map, 1.0, SolverOptions{});
}

std::vector<std::string> mapsToTest() {
#ifdef HBVP_SANITIZED_BUILD
  return kSmallMaps;
#else
  return testing::sharedMapNames(
      {testing::MapKind::MovingAi, testing::MapKind::Epic, testing::MapKind::Ros});
#endif
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, SharedMapField, ::testing::ValuesIn(mapsToTest()),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp
