// hbvp::Solver keeps its levels between solves (solver/workspace.hpp). Reusing them must not
// change a single bit of the result, whatever the sequence of map sizes, and the report's
// time must cover the setup. Core tests: no files on disk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/solver.hpp"
#include "kernels/level_memory.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using testing::problemOf;
using testing::randomBlockMap;

// Bitwise: -inf == -inf, and a NaN anywhere fails.
void expectSameField(const Solution& a, const Solution& b) {
  ASSERT_EQ(a.field.width(), b.field.width());
  ASSERT_EQ(a.field.height(), b.field.height());
  const std::vector<double>& x = a.field.log_q.values();
  const std::vector<double>& y = b.field.log_q.values();
  EXPECT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double)));
  EXPECT_EQ(a.report.iterations, b.report.iterations);
  EXPECT_EQ(a.report.reason, b.report.reason);
  EXPECT_EQ(a.report.path, b.report.path);
}

SolverOptions galerkinPaper() {
  SolverOptions o;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = 1e-8;
  o.method = Method::HbvpPaper;
  o.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Galerkin;
  return o;
}

// Sizes that shrink, grow and repeat, two maps of one size, a local edit, and eps switching
// on one size: levels are dropped, added, rebuilt in place over another map's values, and
// updated around an edit.
TEST(SolverReuse, SameFieldsAsFreshSolvesAcrossMapSizes) {
  const Problem a = problemOf(randomBlockMap(96, 80, 0.12, 3, 1));
  const Problem b = problemOf(randomBlockMap(61, 47, 0.10, 4, 2), 0.5);
  const Problem c = problemOf(randomBlockMap(130, 33, 0.08, 2, 3), 1.5, {0.6, 0.8});
  const Problem d = problemOf(randomBlockMap(96, 80, 0.20, 5, 7));
  // d with a local edit: the coarse levels are updated around it, not rebuilt.
  OccupancyMap edited = randomBlockMap(96, 80, 0.20, 5, 7);
  for (int y = 60; y < 66; ++y) {
    for (int x = 10; x < 15; ++x) edited.cells(x, y) = Occupancy::Obstacle;
  }
  edited.cells[edited.goals[0]] = Occupancy::Free;
  const Problem e = problemOf(edited);
  // d perturbed: the same size, levels that store their own restriction (R != P^T).
  const Problem f = problemOf(randomBlockMap(96, 80, 0.20, 5, 7), 1.0);
  SolverOptions log_space;  // the log-space solver alone, with its own workspace
  log_space.hbvp.linear_first = false;
  SolverOptions dilated_paper = galerkinPaper();  // the paper's hierarchy, kept as well
  dilated_paper.paper.coarse_mask = PaperMultigridOptions::CoarseMask::Dilated;
  for (const SolverOptions& o : {SolverOptions{}, galerkinPaper(), dilated_paper, log_space}) {
    Solver solver(o);
    for (const Problem* p : {&a, &b, &a, &d, &e, &d, &f, &d, &c, &c, &b}) {
      const Solution fresh = solve(*p, o);
      const Solution reused = solver.solve(*p);
      expectSameField(fresh, reused);
      if (o.method == Method::Hbvp && o.hbvp.linear_first) {
        // The default took a q-space path, the one that uses the workspace (for u = q / g
        // where eps > 0).
        EXPECT_EQ(reused.report.path,
                  p->epsilon > 0.0 ? SolvePath::GaugedQSpaceFmg : SolvePath::QSpaceFmg)
            << reused.report.note;
      }
    }
  }
}

TEST(SolverReuse, WarmSolveMatchesTheFreeFunction) {
  OccupancyMap map = randomBlockMap(90, 70, 0.10, 3, 4);
  const Problem before = problemOf(map);
  for (int y = 20; y < 30; ++y) {
    for (int x = 10; x < 18; ++x) map.cells(x, y) = Occupancy::Obstacle;
  }
  map.cells[map.goals[0]] = Occupancy::Free;
  const Problem after = problemOf(map);
  SolverOptions log_space;
  log_space.hbvp.linear_first = false;
  for (const SolverOptions& o : {SolverOptions{}, log_space}) {
    Solver solver(o);
    const Solution first = solver.solve(before);
    const Solution warm = solver.solve(after, first.field);
    EXPECT_TRUE(warm.report.warm_started) << warm.report.note;
    expectSameField(solve(after, o, first.field), warm);
  }
}

// time_ms is the whole call: setup, cycles, output and the residual check.
TEST(SolverReuse, TimeCoversSetupAndLevels) {
  const Problem p = problemOf(randomBlockMap(120, 100, 0.10, 4, 5));
  for (const Method m : {Method::Hbvp, Method::GsRedBlack}) {
    SolverOptions o;
    o.method = m;
    o.max_iterations = m == Method::Hbvp ? o.max_iterations : 50;
    const Solution s = solve(p, o);
    EXPECT_GT(s.report.setup_ms, 0.0);
    EXPECT_LE(s.report.setup_ms, s.report.time_ms);
    double levels_ms = 0.0;
    for (const LevelReport& l : s.report.per_level) levels_ms += l.time_ms;
    EXPECT_LE(levels_ms, s.report.time_ms);
  }
}

TEST(SolverReuse, RejectsInvalidOptionsAtConstruction) {
  SolverOptions o;
  o.tolerance = -1.0;
  EXPECT_THROW(Solver s(o), InputError);
}

// The memory solves reuse belongs to its owner: a Solver's levels live in its slabs
// (level_memory.cpp) while it lives, and destroying it gives them back (at most the slab being
// carved stays). Under AddressSanitizer there are no slabs: every array is its own allocation.
TEST(LevelMemory, ASolverGivesItsMemoryBackWhenDestroyed) {
  const Problem p = problemOf(randomBlockMap(300, 260, 0.15, 3, 8));
  const std::size_t before = detail::slabBytesHeld();
  std::size_t during = 0;
  {
    Solver solver;
    ASSERT_TRUE(solver.solve(p).report.converged());
    during = detail::slabBytesHeld();
  }
  const std::size_t slab = std::size_t{2} << 20;
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_GE(during, before + 4 * slab);  // 300 x 260 levels: arrays of 16 KiB to 2 MiB
#endif
  EXPECT_LE(detail::slabBytesHeld(), before + slab);
}

// solve() keeps one workspace per thread: solves on several threads at once, and a solve
// entered again from inside one (here from the interrupt hook), give the fields of a fresh
// Solver, bit for bit.
TEST(LevelMemory, EachThreadKeepsItsOwnWorkspace) {
  const Problem a = problemOf(randomBlockMap(120, 90, 0.2, 3, 6));
  const Problem b = problemOf(randomBlockMap(64, 150, 0.15, 2, 5), 1.0);
  const Grid<double> fa = Solver().solve(a).field.log_q, fb = Solver().solve(b).field.log_q;
  std::vector<std::thread> threads;
  std::vector<int> same(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 3; ++i) {
        const bool first = (t + i) % 2 == 0;
        same[t] += solve(first ? a : b).field.log_q == (first ? fa : fb);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(same, std::vector<int>(4, 3));
  SolverOptions nested;
  bool inner_same = false;
  nested.interrupt = [&] {
    if (!inner_same) inner_same = solve(b).field.log_q == fb;
    return false;
  };
  EXPECT_EQ(solve(a, nested).field.log_q, fa);
  EXPECT_TRUE(inner_same);
}

// A solve's output grid: the same values as a Grid filled in place, at every size (whole huge
// pages inside the buffer are advised, the rest is ordinary memory).
TEST(LevelMemory, OutputGridIsAFilledGrid) {
  for (const auto& [w, h] : {std::pair{0, 0}, {3, 2}, {700, 500}, {1397, 1213}}) {
    const Grid<double> g = detail::outputGrid(w, h, -0.5);
    EXPECT_EQ(g, Grid<double>(w, h, -0.5)) << w << " x " << h;
  }
}

// sizeWithZeroGhosts: every plane's ghost ring is 0 and the interior nodes already there
// keep their values, when an array grows, shrinks, or stays; in the sanitizer build the new
// interior nodes are NaN (the poison that makes a read before write fail the tests).
TEST(LevelMemory, SizeWithZeroGhostsZeroesTheRingOnly) {
  detail::UninitialisedLevelArray<double> v;
  using Shape = std::tuple<std::size_t, std::size_t, int>;  // stride, rows, planes
  for (const auto& [stride, rows, planes] :
       {Shape{5, 4, 1}, {9, 7, 2}, {9, 7, 2}, {4, 3, 3}, {130, 70, 1}}) {
    const std::size_t n = stride * rows;
    const std::size_t kept = std::min(v.size(), n * planes);
    std::fill(v.begin(), v.end(), 7.0);
    detail::sizeWithZeroGhosts(v, stride, rows, planes);
    ASSERT_EQ(v.size(), n * planes);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t at = i % n, row = at / stride, col = at % stride;
      const bool ghost = row == 0 || row + 1 == rows || col == 0 || col + 1 == stride;
      if (ghost) {
        ASSERT_EQ(v[i], 0.0) << stride << " x " << rows << " at " << i;
      } else if (i < kept) {
        ASSERT_EQ(v[i], 7.0) << stride << " x " << rows << " at " << i;
      } else {
#ifdef HBVP_POISON_UNINITIALISED
        ASSERT_TRUE(std::isnan(v[i])) << stride << " x " << rows << " at " << i;
#endif
      }
    }
  }
}

TEST(Grid, FromValuesAdoptsTheBufferAndChecksItsSize) {
  std::vector<int> v{1, 2, 3, 4, 5, 6};
  const int* data = v.data();
  const Grid<int> g = Grid<int>::fromValues(3, 2, std::move(v));
  EXPECT_EQ(g.data(), data);  // no copy
  EXPECT_EQ(g(2, 1), 6);
  EXPECT_EQ(g(0, 1), 4);
  EXPECT_THROW(Grid<int>::fromValues(4, 2, {1, 2, 3}), InputError);
  EXPECT_THROW(Grid<int>::fromValues(-1, 0, {}), InputError);
}

}  // namespace
}  // namespace hbvp
