// The vector kernels run on 8, 4 or 2 lanes (AVX-512, AVX2, SSE2; src/kernels/simd.hpp), and
// every width must give the same field bit for bit, with the same iteration counts: each lane
// does the scalar code's operations in its order, and the one scan across lanes (the Galerkin
// smoother's) always spans 8 nodes. Every width that this CPU runs is solved in this process
// and compared with the widest, on the solver paths that use the kernels: the default solver
// (q-space attempt, log-space multigrid, layer elimination), paper mode with Galerkin and
// dilated coarse levels, GS-RB, SOR, warm re-solves. Core tests: no files on disk.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "hbvp/environment.hpp"
#include "hbvp/replan.hpp"
#include "hbvp/solver.hpp"
#include "kernels/simd.hpp"
#include "solve_support.hpp"
#include "test_mazes.hpp"

namespace hbvp {
namespace {

namespace simd = detail::simd;

// What a run gives: the field's bits and the counts that a width could change.
struct Outcome {
  std::vector<double> log_q;
  std::vector<int> iterations;
  std::vector<double> residuals;
  std::vector<SolvePath> paths;  // per solve
};

// `pb`: the problem solved, for the exported field's residual in log space (simd::exp).
void record(Outcome& out, const Problem& pb, const Solution& s) {
  out.log_q.insert(out.log_q.end(), s.field.log_q.values().begin(), s.field.log_q.values().end());
  out.iterations.push_back(s.report.iterations);
  out.residuals.push_back(s.report.max_relative_residual);
  out.residuals.push_back(maxRelativeResidual(pb, s.field));
  out.paths.push_back(s.report.path);
}

// Restores the widest width however a test ends.
struct WidestAfter {
  ~WidestAfter() { simd::setLanes(simd::widestLanes()); }
};

// Runs `run` at every width and expects the outcome of the widest at each.
void expectSameAtEveryWidth(const std::function<Outcome()>& run) {
  WidestAfter restore;
  simd::setLanes(simd::widestLanes());
  const Outcome want = run();
  ASSERT_FALSE(want.log_q.empty());
  for (int n : simd::runnableLanes()) {
    if (n == simd::widestLanes()) continue;
    simd::setLanes(n);
    const Outcome got = run();
    SCOPED_TRACE(::testing::Message() << n << " lanes against " << simd::widestLanes());
    EXPECT_EQ(got.iterations, want.iterations);
    EXPECT_EQ(got.paths, want.paths);
    ASSERT_EQ(got.log_q.size(), want.log_q.size());
    // Bits, not values: -inf and the last ulp alike.
    EXPECT_EQ(std::memcmp(got.log_q.data(), want.log_q.data(), got.log_q.size() * sizeof(double)),
              0);
    EXPECT_EQ(std::memcmp(got.residuals.data(), want.residuals.data(),
                          got.residuals.size() * sizeof(double)),
              0);
  }
}

// Odd sizes, so that rows end in every tail length of every width.
OccupancyMap blocks(int w, int h, std::uint64_t seed) {
  EnvironmentOptions e;
  e.width = w;
  e.height = h;
  e.seed = seed;
  return randomEnvironment(e);
}

TEST(SimdWidths, LanesAreTheCpusWidestUnlessSet) {
  WidestAfter restore;
  EXPECT_EQ(simd::lanes(), simd::widestLanes());
  EXPECT_TRUE(simd::widestLanes() == 2 || simd::widestLanes() == 4 || simd::widestLanes() == 8);
  EXPECT_EQ(simd::runnableLanes().front(), simd::widestLanes());
  EXPECT_EQ(simd::runnableLanes().back(), 2);
  simd::setLanes(2);
  EXPECT_EQ(simd::lanes(), 2);
  EXPECT_THROW(simd::setLanes(3), std::invalid_argument);
  EXPECT_THROW(simd::setLanes(16), std::invalid_argument);
  EXPECT_EQ(simd::lanes(), 2);
}

TEST(SimdWidths, DefaultSolverOnBlocksAndPerCellDirections) {
  expectSameAtEveryWidth([] {
    Outcome out;
    const OccupancyMap m = blocks(203, 157, 3);
    for (double eps : {0.0, 1.0}) {
      const Problem pb = testing::problemOf(m, eps, {0.6, 0.8});
      record(out, pb, solve(pb));
    }
    Problem turning = testing::problemOf(m, 0.8);
    testutil::setTurningDirections(turning);
    record(out, turning, solve(turning));
    return out;
  });
}

TEST(SimdWidths, DefaultSolverInMazes) {
  // k = 1: free space a tree (the elimination along it); k = 3 and 9: corridors where q
  // underflows in double precision, eliminated along breadth-first layers in groups of up to
  // 5 and 29 cells (the elimination's row loops of every length, whole vectors and not).
  expectSameAtEveryWidth([] {
    Outcome out;
    for (int k : {1, 3, 9}) {
      const OccupancyMap m = testutil::wideMaze(k == 9 ? 9 : 23, k == 9 ? 7 : 19, k, 5);
      for (double eps : {0.0, 1.0}) {
        const Problem pb = testutil::withGoals(m, {Cell{1, 1}}, eps);
        const Solution s = solve(pb);
        EXPECT_TRUE(s.report.path == SolvePath::ExactTree ||
                    s.report.path == SolvePath::ExactLayers)
            << k;
        record(out, pb, s);
      }
    }
    return out;
  });
}

TEST(SimdWidths, PaperModeAndStationaryMethods) {
  expectSameAtEveryWidth([] {
    Outcome out;
    const Problem pb = testing::problemOf(blocks(261, 131, 7), 0.5, {1.0, 0.0});
    for (auto mask :
         {PaperMultigridOptions::CoarseMask::Galerkin, PaperMultigridOptions::CoarseMask::Dilated,
          PaperMultigridOptions::CoarseMask::Injection}) {
      SolverOptions o;
      o.criterion = StopCriterion::UpdateMaxNorm;
      o.tolerance = 1e-3;
      o.method = Method::HbvpPaper;
      o.paper.coarse_mask = mask;
      o.paper.max_cycles = 20;
      record(out, pb, solve(pb, o));
    }
    for (Method method : {Method::GsRedBlack, Method::Sor}) {
      SolverOptions o;
      o.method = method;
      o.criterion = StopCriterion::UpdateMaxNorm;
      o.tolerance = 1e-3;
      o.max_iterations = 150;
      record(out, pb, solve(pb, o));
    }
    return out;
  });
}

TEST(SimdWidths, WarmReSolves) {
  expectSameAtEveryWidth([] {
    Outcome out;
    const OccupancyMap m = blocks(181, 143, 11);
    Replanner r(m, {});
    record(out, r.problem(), Solution{r.field(), r.lastReport()});
    const CellEdit wall{EditKind::Obstacle, Cell{60, 20}, Cell{64, 120}};
    const ReplanReport step = r.apply(std::span<const CellEdit>(&wall, 1));
    EXPECT_TRUE(step.warm);
    record(out, r.problem(), Solution{r.field(), step.solve});
    return out;
  });
}

}  // namespace
}  // namespace hbvp
