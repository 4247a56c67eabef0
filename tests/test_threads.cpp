// SolverOptions::threads: the field, the cycles and the report's numbers are the same bits for
// 1, 2, 3 and 4 threads (more than this machine's cores is fine: the bands are the same work),
// on every shared map and on each generated family, for the default solver, its paper mode
// and the red-black Gauss-Seidel baseline; and solves running at once on several threads of
// the caller share the cores without changing a bit.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"
#include "kernels/threads.hpp"
#include "shared_maps.hpp"

namespace hbvp {
namespace {

// The passes split their rows over the threads only on levels of half a million nodes or more
// (kernels/threads.hpp); here on every level of 4096 nodes or more, so that the small maps and
// the coarse levels run the parallel passes too.
class SmallLevelsInParallel : public ::testing::Environment {
 public:
  void SetUp() override { detail::setParallelNodes(4096); }
  void TearDown() override { detail::setParallelNodes(detail::kDefaultParallelNodes); }
};
const auto* const kEnvironment =
    ::testing::AddGlobalTestEnvironment(new SmallLevelsInParallel);  // gtest owns it

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Solves `problem` at 1..4 threads and checks every result against the one-thread solve.
void expectSameForAnyThreadCount(const Problem& problem, SolverOptions options) {
  options.threads = 1;
  const Solution one = solve(problem, options);
  ASSERT_EQ(one.report.threads, 1);
  const ValidityReport valid_one = checkValidity(problem, one.field, 1);
  for (int t = 2; t <= 4; ++t) {
    SCOPED_TRACE("threads = " + std::to_string(t));
    options.threads = t;
    const Solution s = solve(problem, options);
    EXPECT_EQ(s.report.threads, t);  // alone, a solve gets what it asks for
    EXPECT_TRUE(sameBits(one.field.log_q.values(), s.field.log_q.values()));
    EXPECT_EQ(one.report.iterations, s.report.iterations);
    EXPECT_TRUE(sameBits(one.report.history, s.report.history));
    EXPECT_EQ(one.report.reason, s.report.reason);
    EXPECT_EQ(one.report.path, s.report.path);
    EXPECT_EQ(one.report.attempts.size(), s.report.attempts.size());
    EXPECT_EQ(one.report.local_relaxations, s.report.local_relaxations);
    EXPECT_EQ(std::memcmp(&one.report.max_relative_residual, &s.report.max_relative_residual,
                          sizeof(double)),
              0);
    const ValidityReport v = checkValidity(problem, s.field, t);
    EXPECT_EQ(valid_one.valid_cells, v.valid_cells);
    EXPECT_EQ(valid_one.reachable_cells, v.reachable_cells);
    EXPECT_EQ(valid_one.invalid_examples, v.invalid_examples);
  }
}

class ThreadsSharedMap : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreadsSharedMap, SameBitsAtEveryThreadCount) {
  const OccupancyMap map = testing::loadSharedMap(GetParam());
#ifdef HBVP_SANITIZED_BUILD
  if (map.cells.size() > 300000) GTEST_SKIP() << "large map: Release build only";
#endif
  for (const double eps : {0.0, 1.0}) {
    SCOPED_TRACE("eps = " + std::to_string(eps));
    // eps = 1 on the smaller maps (the families below cover it too): on the larger ones q
    // spans more than a double and the log-space solver takes seconds, on one thread.
    if (eps > 0.0 && map.cells.size() > 200000) continue;
    ProblemOptions po;
    po.perturbation.epsilon = eps;
    const Problem problem = makeProblem(map, map.goals, po);
    expectSameForAnyThreadCount(problem, {});
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, ThreadsSharedMap,
                         ::testing::ValuesIn(testing::sharedMapNames({testing::MapKind::MovingAi,
                                                                      testing::MapKind::Epic,
                                                                      testing::MapKind::Ros})),
                         [](const auto& info) { return testing::testName(info.param); });

TEST(Threads, GeneratedFamiliesAtEpsZeroAndOne) {
  const int n = 257;
  const std::vector<std::pair<std::string, OccupancyMap>> maps = {
      {"cave", generateCave({.width = n, .height = n, .seed = 2})},
      {"clutter 30%", generateClutter({.width = n, .height = n, .seed = 2, .density = 0.3})},
      {"maze 3", generateMaze({.width = n, .height = n, .seed = 2, .corridor = 3})},
      {"rooms", generateRooms({.width = n, .height = n, .seed = 2})},
      {"warehouse", generateWarehouse({.width = n, .height = n, .seed = 2})},
  };
  for (const auto& [name, map] : maps) {
    for (const double eps : {0.0, 1.0}) {
      SCOPED_TRACE(name + ", eps = " + std::to_string(eps));
      ProblemOptions po;
      po.perturbation.epsilon = eps;
      expectSameForAnyThreadCount(makeProblem(map, map.goals, po), {});
    }
  }
}

TEST(Threads, PaperModeAndRedBlackGaussSeidel) {
  const OccupancyMap map = testing::loadSharedMap("Berlin_0_512");
  const Problem problem = makeProblem(map, map.goals);
  SolverOptions paper;
  paper.method = Method::HbvpPaper;
  paper.criterion = StopCriterion::UpdateMaxNorm;
  paper.tolerance = 1e-3;
  expectSameForAnyThreadCount(problem, paper);
  SolverOptions gs;
  gs.method = Method::GsRedBlack;
  gs.max_iterations = 300;
  expectSameForAnyThreadCount(problem, gs);
}

TEST(Threads, ConcurrentSolvesShareTheCoresWithTheSameBits) {
  const OccupancyMap map = generateCave({.width = 257, .height = 257, .seed = 5});
  const Problem problem = makeProblem(map, map.goals);
  SolverOptions one;
  one.threads = 1;
  const Solution reference = solve(problem, one);
  std::vector<Solution> out(3);
  std::vector<std::thread> callers;
  for (std::size_t k = 0; k < out.size(); ++k) {
    callers.emplace_back([&, k] { out[k] = solve(problem, SolverOptions{}); });
  }
  for (std::thread& t : callers) t.join();
  for (const Solution& s : out) {
    EXPECT_GE(s.report.threads, 1);
    EXPECT_TRUE(sameBits(reference.field.log_q.values(), s.field.log_q.values()));
    EXPECT_EQ(reference.report.iterations, s.report.iterations);
  }
}

TEST(Threads, OptionNamesFieldValueAndRule) {
  SolverOptions o;
  o.threads = -1;
  try {
    o.validate();
    FAIL() << "threads = -1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.threads = -1"), std::string::npos) << e.what();
  }
  o.threads = 65;
  EXPECT_THROW(o.validate(), InputError);
  o.threads = 0;
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace hbvp
