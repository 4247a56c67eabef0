// The default Method::Hbvp chooses its path: the q-space FMG where q stays far above
// underflow, the log-space solver where the attempt gives up. Both must meet the same
// stopping rule, give the same field, and say which one ran. No files on disk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "hbvp/environment.hpp"
#include "hbvp/map_families.hpp"
#include "hbvp/path.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/solver.hpp"
#include "multigrid/attempt_monitor.hpp"
#include "multigrid/fmg.hpp"
#include "qspace/q_level.hpp"
#include "shared_maps.hpp"
#include "solve_oracle.hpp"
#include "test_field_checks.hpp"
#include "test_logspace_util.hpp"

namespace hbvp {
namespace {

Problem environment(int n, double eps) {
  EnvironmentOptions eo;
  eo.width = n;
  eo.height = n;
  eo.seed = 1000 * static_cast<std::uint64_t>(n);
  ProblemOptions po;
  po.perturbation.epsilon = eps;
  return makeProblem(randomEnvironment(eo), {}, po);
}

/// A 1-wide corridor snaking through a (2k+1) x (2k+1) box, the goal at one end: q falls by
/// about e^-1.317 per cell (eps = 0), so it underflows double after some 540 cells.
Problem serpentine(int k) {
  const int n = 2 * k + 1;
  OccupancyMap m;
  m.cells = Grid<Occupancy>(n, n, Occupancy::Obstacle);
  for (int row = 0; row < k; ++row) {
    const int y = 2 * row + 1;
    for (int x = 1; x < n - 1; ++x) m.cells[{x, y}] = Occupancy::Free;
    if (row + 1 < k) m.cells[{row % 2 == 0 ? n - 2 : 1, y + 1}] = Occupancy::Free;
  }
  const Cell goal{1, 1};
  return makeProblem(m, std::span<const Cell>(&goal, 1));
}

void expectComplete(const Problem& pb, const Solution& s) {
  EXPECT_TRUE(s.report.converged()) << toString(s.report.reason) << ": " << s.report.note;
  EXPECT_LE(s.report.max_relative_residual, SolverOptions{}.tolerance);
  EXPECT_NEAR(s.report.max_relative_residual, maxRelativeResidual(pb, s.field), 1e-12);
  EXPECT_EQ(testutil::validFraction(pb, s.field), 1.0);
  const ValidityReport v = checkValidity(pb, s.field);
  EXPECT_EQ(v.valid_cells, v.reachable_cells);
  testutil::expectInfExactlyAtCutCells(pb, s.field);
}

// The default solver on `map` and its own goal: its one q-space attempt kept, complete.
Solution expectOneQSpaceAttempt(const OccupancyMap& map) {
  const Problem pb = makeProblem(map, map.goals);
  Solution s = solve(pb);
  EXPECT_EQ(s.report.path, SolvePath::QSpaceFmg) << s.report.note;
  EXPECT_EQ(s.report.attempts.size(), 1u) << s.report.note;
  expectComplete(pb, s);
  return s;
}

TEST(DefaultSolver, OpenEnvironmentsTakeTheLinearPathAndAgreeWithLogSpace) {
  for (const int n : {65, 129, 257}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Problem pb = environment(n, 0.0);
    const Solution fast = solve(pb);
    EXPECT_EQ(fast.report.path, SolvePath::QSpaceFmg) << fast.report.note;
    ASSERT_EQ(fast.report.attempts.size(), 1u);
    EXPECT_TRUE(fast.report.attempts[0].kept);
    EXPECT_FALSE(fast.report.warm_started);
    EXPECT_EQ(fast.report.method, Method::Hbvp);
    EXPECT_GE(fast.report.levels, 3);
    expectComplete(pb, fast);

    SolverOptions log_only;
    log_only.hbvp.linear_first = false;
    const Solution slow = solve(pb, log_only);
    EXPECT_EQ(slow.report.path, SolvePath::LogSpace);
    expectComplete(pb, slow);
    // Two fields with relative residuals <= 1e-6 differ by little in ln q.
    double worst = 0.0;
    for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
      const double a = fast.field.log_q.values()[i], b = slow.field.log_q.values()[i];
      if (std::isfinite(a)) worst = std::max(worst, std::abs(a - b));
    }
    EXPECT_LT(worst, 1e-3);
  }
}

TEST(DefaultSolver, UnderflowFallsBackToLogSpaceAndSaysSo) {
  const Problem pb = serpentine(30);  // a corridor of about 30 x 59 = 1800 cells
  SolverOptions so;
  so.hbvp.tree_solve = false;  // a corridor is a tree (test_log_tree)
  const Solution s = solve(pb, so);
  // The attempts say so: the q-space FMG first, not kept (q underflowed), then log space.
  EXPECT_EQ(s.report.path, SolvePath::LogSpace);
  ASSERT_GE(s.report.attempts.size(), 2u);
  EXPECT_EQ(s.report.attempts.front().path, SolvePath::QSpaceFmg);
  EXPECT_FALSE(s.report.attempts.front().kept);
  EXPECT_NE(s.report.attempts.front().why.find("underflow"), std::string::npos)
      << s.report.attempts.front().why;
  EXPECT_EQ(s.report.attempts.back().path, SolvePath::LogSpace);
  EXPECT_TRUE(s.report.attempts.back().kept);
  expectComplete(pb, s);
  // The far end lies far below double's range: ln q < -709.
  double lowest = 0.0;
  for (const double l : s.field.log_q.values())
    if (std::isfinite(l)) lowest = std::min(lowest, l);
  EXPECT_LT(lowest, -1000.0);
}

TEST(SolveReport, BriefNamesThePathTheReasonAndTheNumbers) {
  const Problem open = makeProblem(randomEnvironment({.width = 65, .height = 65, .seed = 3}),
                                   std::span<const Cell>{});
  SolverOptions one;
  one.threads = 1;
  const Solution s = solve(open, one);
  const std::string b = s.report.brief();
  EXPECT_EQ(b.rfind("hbvp: converged, q-space, ", 0), 0u) << b;
  EXPECT_NE(b.find(std::to_string(s.report.iterations) + " cycle"), std::string::npos) << b;
  EXPECT_NE(b.find("on 1 thread"), std::string::npos) << b;
  SolverOptions tree;  // a corridor is a tree: the exact elimination
  const std::string t = solve(serpentine(10), tree).report.brief();
  EXPECT_NE(t.find("exact-tree"), std::string::npos) << t;
  SolverOptions no_tree;
  no_tree.hbvp.tree_solve = false;
  const std::string l = solve(serpentine(30), no_tree).report.brief();
  EXPECT_NE(l.find("log-space"), std::string::npos) << l;
  SolverOptions gs;
  gs.method = Method::Gs;
  gs.max_iterations = 3;
  const std::string g = solve(open, gs).report.brief();
  EXPECT_EQ(g.rfind("gs: iteration-limit, stationary, 3 sweeps", 0), 0u) << g;
}

TEST(DefaultSolver, LinearFirstOffOrUpdateCriterionUseLogSpace) {
  const Problem pb = environment(65, 0.0);
  SolverOptions off;
  off.hbvp.linear_first = false;
  EXPECT_EQ(solve(pb, off).report.path, SolvePath::LogSpace);
  SolverOptions update;
  update.criterion = StopCriterion::UpdateMaxNorm;
  update.tolerance = 1e-9;
  const Solution s = solve(pb, update);
  EXPECT_EQ(s.report.path, SolvePath::LogSpace);
  EXPECT_TRUE(s.report.converged());
}

TEST(DefaultSolver, PerturbedFieldsAreCompleteOnEitherPath) {
  for (const double eps : {0.5, 1.5}) {
    SCOPED_TRACE("eps = " + std::to_string(eps));
    const Problem pb = environment(129, eps);
    expectComplete(pb, solve(pb));
  }
}

// The drift's exponential factored out (qspace/q_level.hpp, Gauge): u = q / g.
TEST(DefaultSolver, SymmetricGaugeOnlyForAUniformDriftWithinRange) {
  Problem pb = environment(65, 0.0);
  EXPECT_FALSE(detail::symmetricGauge(pb));  // eps = 0: already symmetric
  pb.epsilon = 1.0;
  pb.direction = {1.0, 0.0};
  const std::optional<detail::Gauge> g = detail::symmetricGauge(pb);
  ASSERT_TRUE(g);
  EXPECT_DOUBLE_EQ(g->ax, 0.5 * std::log(1.0 / 3.0));  // w_l / w_r = (1/8) / (3/8)
  EXPECT_EQ(g->ay, 0.0);
  detail::QLevel L;
  detail::makeFineLevel(pb, L, &*g);
  EXPECT_DOUBLE_EQ(L.s.left, std::sqrt(3.0) / 8.0);
  EXPECT_EQ(L.s.left, L.s.right);
  EXPECT_EQ(L.s.up, L.s.down);
  // q = 1 at the goals, and the largest goal value of u = q / g is e^kRangeShift (u never
  // exceeds it: the rest of double's range lies below).
  double top = 0.0;
  for (const std::size_t i : L.goals) {
    const auto px = static_cast<double>(i % static_cast<std::size_t>(L.stride));
    const auto py = static_cast<double>(i / static_cast<std::size_t>(L.stride));
    EXPECT_DOUBLE_EQ(L.u[i], std::exp(-g->logAt(px, py)));
    top = std::max(top, -g->logAt(px, py));
  }
  EXPECT_NEAR(top, detail::kRangeShift, 1e-9);
  // Per-cell directions: no single exponential to factor out.
  Problem field = pb;
  field.direction_field = Grid<Vec2>(pb.width(), pb.height(), Vec2{0.0, 1.0});
  EXPECT_FALSE(detail::symmetricGauge(field));
  // A corner farther along the drift from the goal than double's range: there u = q / g
  // underflows for certain (it falls by |ax| = 1.83 a cell, 3,660 over the map).
  Problem wide = pb;
  wide.nodes = Grid<Node>(2000, 3, Node::Free);
  wide.nodes[{0, 1}] = Node::Goal;
  wide.epsilon = 1.9;
  EXPECT_FALSE(detail::symmetricGauge(wide));
}

TEST(DefaultSolver, GaugedAttemptMatchesTheDirectSolve) {
  // A diagonal drift (ax and ay both non-zero) and two goals whose values 1 / g differ by
  // about e^40: every goal must keep its own through the FMG.
  EnvironmentOptions eo;
  eo.width = 97;
  eo.height = 81;
  eo.seed = 7;
  OccupancyMap m = randomEnvironment(eo);
  const Cell first = m.goals.at(0);
  for (int d = 0; d < 40 && m.goals.size() < 2; ++d) {
    const Cell c{first.x < eo.width / 2 ? eo.width - 2 - d : 1 + d,
                 first.y < eo.height / 2 ? eo.height - 2 : 1};
    if (m.cells[c] == Occupancy::Free) m.goals.push_back(c);
  }
  ASSERT_EQ(m.goals.size(), 2u);
  ProblemOptions po;
  po.perturbation.epsilon = 1.5;
  po.perturbation.direction = {0.6, 0.8};
  const Problem pb = makeProblem(m, {}, po);
  const std::optional<detail::Gauge> g = detail::symmetricGauge(pb);
  ASSERT_TRUE(g);
  ASSERT_NE(g->ay, 0.0);
  const Solution s = detail::solveLinearAttempt(pb, SolverOptions{}, nullptr, nullptr, &*g);
  EXPECT_TRUE(s.report.converged()) << s.report.note;
  EXPECT_LE(maxRelativeResidual(pb, s.field), SolverOptions{}.tolerance);
  const Grid<double> q = testing::directSolveQ(pb);
  int compared = 0;
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (!(q(x, y) > 1e-250)) continue;
      EXPECT_NEAR(std::exp(s.field.log_q(x, y)) / q(x, y), 1.0, 1e-4) << x << "," << y;
      ++compared;
    }
  }
  EXPECT_GT(compared, pb.width() * pb.height() / 2);
}

// The q-space attempt's give-up rule (multigrid/attempt_monitor.hpp): the reachable cells at
// q = 0 after each fine cycle.
TEST(AttemptMonitor, OnlyLastingUnderflowGivesUp) {
  constexpr int W = detail::AttemptMonitor::kWindow;
  detail::AttemptMonitor converging, shrinking, slow, staying;
  // No cell at q = 0: the attempt runs to its budget, however slow (no pace rule).
  for (int j = 1; j <= 200; ++j) ASSERT_FALSE(converging.record(j, 0)) << "cycle " << j;
  // A region q has not reached yet shrinks fast: no verdict.
  EXPECT_FALSE(shrinking.record(1, 5000));
  EXPECT_FALSE(shrinking.record(2, 2000));
  EXPECT_FALSE(shrinking.record(3, 500));
  EXPECT_FALSE(shrinking.record(4, 0));
  // One that shrinks by 2% a cycle (behind thick walls, the first cycles): 10% within the
  // window, so no verdict either.
  long long n = 100000;
  for (int j = 1; j <= 3 * W; ++j, n = n * 98 / 100) {
    ASSERT_FALSE(slow.record(j, n)) << "cycle " << j;
  }
  // q below double's range for good: the count levels off, and the window tells.
  for (int j = 1; j <= W; ++j) ASSERT_FALSE(staying.record(j, 5000 - 10 * j)) << "cycle " << j;
  EXPECT_TRUE(staying.record(W + 1, 4900));
  EXPECT_NE(staying.why().find("underflow"), std::string::npos) << staying.why();
}

TEST(DefaultSolver, RoomsBehindThickWallsStayInQSpace) {
  // Walls 3 cells thick: the FMG start leaves most cells at q = 0 and the first cycles fill
  // them slowly (1-3% a cycle), yet q stays inside double's range (ln q >= -430). A give-up
  // rule that looked two cycles back sent this map to the log-space path, 14 times slower.
#ifdef HBVP_SANITIZED_BUILD
  GTEST_SKIP() << "513^2, 34 cycles: Release build only";
#endif
  expectOneQSpaceAttempt(generateRooms({.width = 513, .height = 513, .seed = 1, .wall = 3}));
}

TEST(DefaultSolver, FittedCoarseLevelsStayFiniteOnDeepSmallRooms) {
  // Rooms of 8 cells behind walls 2 thick, ln q down to -625: refitted to that field, some
  // coarse rows' centres fell below float's range, 1 / centre was infinite, and the next cycle
  // turned the whole field to NaN (then reported as diverging, and the log-space path ran).
  // Such rows are now dead (galerkin_setup.cpp, kLiveCentre).
#ifdef HBVP_SANITIZED_BUILD
  GTEST_SKIP() << "513^2, 58 cycles: Release build only";
#endif
  expectOneQSpaceAttempt(
      generateRooms({.width = 513, .height = 513, .seed = 1, .room = 8, .wall = 2}));
}

TEST(DefaultSolver, FieldsBelowDoublesRangeStayInQSpace) {
  // Clutter of 30% at 513^2: ln q falls to -829, below double's e^-708. The q-space attempt
  // solves for u = q e^600 (q_level.hpp, kRangeShift), representable down to ln q = -1308, so
  // it converges there instead of giving up on underflow for the log-space path.
#ifdef HBVP_SANITIZED_BUILD
  GTEST_SKIP() << "513^2, 58 cycles: Release build only";
#endif
  const Solution s = expectOneQSpaceAttempt(
      generateClutter({.width = 513, .height = 513, .seed = 2, .density = 0.3}));
  double deepest = 0.0;
  for (const double l : s.field.log_q.values()) {
    if (std::isfinite(l)) deepest = std::min(deepest, l);
  }
  EXPECT_LT(deepest, -708.0);  // the test means something: q itself would underflow
}

TEST(DefaultSolver, DeepRoomsConvergeInQSpaceAfterALongPlateau) {
  // Rooms joined by one-cell doors: the max-norm plateaus while the front moves through the
  // deep rooms, then converges (eps = 0: near 0.2 for about 30 cycles, 78 in all; eps = 1, for
  // u = q / g: 125 cycles; for q it stayed at 0.31-0.33 from cycle 21 to 131, 150 in all).
  // Rules that judged the pace gave up here and paid for the log-space path, 5-7 times slower.
#ifdef HBVP_SANITIZED_BUILD
  GTEST_SKIP() << "513^2, up to 150 cycles: Release build only";
#endif
  const OccupancyMap map = generateRooms({.width = 513, .height = 513, .seed = 2});
  for (const double eps : {0.0, 1.0}) {
    ProblemOptions po;
    po.perturbation.epsilon = eps;
    const Problem pb = makeProblem(map, map.goals, po);
    const Solution s = solve(pb);
    EXPECT_EQ(s.report.path, eps == 0.0 ? SolvePath::QSpaceFmg : SolvePath::GaugedQSpaceFmg)
        << "eps " << eps << ": " << s.report.note;
    EXPECT_EQ(s.report.attempts.size(), 1u) << "eps " << eps << ": " << s.report.note;
    expectComplete(pb, s);
  }
}

TEST(DefaultSolver, DriftThatDefeatsTheQSpaceAttemptIsSolvedForU) {
  // At eps = 1.9 the q-space FMG for q diverges on this map (q spans too much range); the FMG
  // on u = q / g, which goes first where the gauge is offered, converges, so neither the
  // attempt for q nor the log-space solver runs.
  const Problem pb = environment(513, 1.9);
  EXPECT_FALSE(detail::solveLinearAttempt(pb, SolverOptions{}).report.converged());
  const Solution s = solve(pb);
  EXPECT_EQ(s.report.path, SolvePath::GaugedQSpaceFmg) << s.report.note;
  ASSERT_EQ(s.report.attempts.size(), 1u);
  EXPECT_TRUE(s.report.attempts[0].kept);
  expectComplete(pb, s);
}

TEST(DefaultSolver, AttemptForQFollowsWhereUUnderflows) {
#ifdef HBVP_SANITIZED_BUILD
  GTEST_SKIP() << "512^2, two q-space attempts: Release build only";
#endif
  // 8room_000 at eps = 1.9: u = q / g underflows in the dead-end rooms against the drift
  // while q stays in range, so the attempt for q, second, keeps the field.
  const OccupancyMap m = testing::loadSharedMap("8room_000");
  ProblemOptions po;
  po.perturbation.epsilon = 1.9;
  const Problem pb = makeProblem(m, m.goals, po);
  const Solution s = solve(pb);
  EXPECT_EQ(s.report.path, SolvePath::QSpaceFmg) << s.report.note;
  ASSERT_EQ(s.report.attempts.size(), 2u);
  EXPECT_EQ(s.report.attempts[0].path, SolvePath::GaugedQSpaceFmg);
  EXPECT_FALSE(s.report.attempts[0].kept);
  EXPECT_TRUE(s.report.attempts[1].kept);
  EXPECT_LE(s.report.attempts[0].time_ms + s.report.attempts[1].time_ms, s.report.time_ms);
  EXPECT_NE(s.report.note.find("solved for q"), std::string::npos) << s.report.note;
  expectComplete(pb, s);
}

TEST(DefaultSolver, GaugedAttemptKeepsTheRangeBelowItsGoal) {
  // A strip 601 cells long at eps = 1.9 with the goal near its upwind end: q falls by about
  // e^-3.7 a cell downwind, past even the shifted range, and u = q / g by e^-1.83. With g = 1
  // at the map's centre the goal's u would be e^-531 and u would underflow within 100 cells;
  // with the largest goal value at e^600 u stays in range over the whole strip.
  OccupancyMap m;
  m.cells = Grid<Occupancy>(601, 33, Occupancy::Free);
  for (int x = 0; x < m.width(); x += 7) m.cells[{x, (x * 5) % 33}] = Occupancy::Obstacle;
  m.goals = {{10, 16}};
  ProblemOptions po;
  po.perturbation.epsilon = 1.9;
  const Problem pb = makeProblem(m, {}, po);
  const Solution s = solve(pb);
  EXPECT_EQ(s.report.path, SolvePath::GaugedQSpaceFmg) << s.report.note;
  double deepest = 0.0;
  for (const double l : s.field.log_q.values()) {
    if (std::isfinite(l)) deepest = std::min(deepest, l);
  }
  EXPECT_LT(deepest, -1400.0);  // below the plain attempt's shifted range
  expectComplete(pb, s);
}

TEST(DefaultSolver, LogSpacePolishSweepsWhereItsKrylovSolveDiverges) {
#ifdef HBVP_SANITIZED_BUILD
  GTEST_SKIP() << "513^2 in log space: Release build only";
#endif
  // Clutter of 40% at eps = 1.9: both q-space attempts underflow, and the band sweep leaves a
  // relative residual of 1.5e-6. The polish's BiCGStab, preconditioned by the aggregation
  // V-cycle, diverges from its first iteration on this drift; applying its last iterate made
  // every cycle worse (1e6 after five: "diverging", 20% of the cells valid). Its best iterate
  // is d = 0, so the polish goes on by downwind Gauss-Seidel sweeps, and one suffices.
  const OccupancyMap m = generateClutter({.width = 513, .height = 513, .seed = 1, .density = 0.4});
  ProblemOptions po;
  po.perturbation.epsilon = 1.9;
  const Problem pb = makeProblem(m, m.goals, po);
  const Solution s = solve(pb);
  EXPECT_EQ(s.report.path, SolvePath::LogSpace) << s.report.note;
  EXPECT_NE(s.report.note.find("Gauss-Seidel sweeps"), std::string::npos) << s.report.note;
  expectComplete(pb, s);
}

TEST(DefaultSolver, WarmStartKeepsThePathOfTheColdSolve) {
  // Open map: the previous field is within double's range, so V-cycles in q-space from it.
  EnvironmentOptions eo;
  eo.width = eo.height = 129;
  eo.seed = 129000;
  OccupancyMap m = randomEnvironment(eo);
  const Problem before = makeProblem(m, {});
  const Solution first = solve(before);
  ASSERT_EQ(first.report.path, SolvePath::QSpaceFmg);
  int changed = 0;  // a 5x5 obstacle on free cells near the centre
  for (int y = 60; y < 65; ++y)
    for (int x = 60; x < 65; ++x)
      if (m.cells[{x, y}] == Occupancy::Free) {
        m.cells[{x, y}] = Occupancy::Obstacle;
        ++changed;
      }
  ASSERT_GT(changed, 0);
  const Problem after = makeProblem(m, {});
  const Solution warm = solve(after, {}, first.field);
  EXPECT_TRUE(warm.report.warm_started) << warm.report.note;
  EXPECT_EQ(warm.report.path, SolvePath::QSpaceFmg);
  ASSERT_EQ(warm.report.attempts.size(), 1u);
  EXPECT_TRUE(warm.report.attempts[0].warm);
  expectComplete(after, warm);
  const Solution cold = solve(after);
  double worst = 0.0;
  for (std::size_t i = 0; i < after.nodes.size(); ++i) {
    const double a = warm.field.log_q.values()[i], b = cold.field.log_q.values()[i];
    if (std::isfinite(a)) worst = std::max(worst, std::abs(a - b));
  }
  EXPECT_LT(worst, 1e-3);

  // Maze: the previous field lies below double's range, so the warm start stays in log space.
  // (A corridor is a tree, which the default solves exactly, warm or cold: off here.)
  const Problem maze = serpentine(30);
  SolverOptions no_tree;
  no_tree.hbvp.tree_solve = false;
  const Solution m0 = solve(maze, no_tree);
  const Solution m1 = solve(maze, no_tree, m0.field);
  EXPECT_EQ(m1.report.path, SolvePath::LogSpace);
  EXPECT_TRUE(m1.report.warm_started) << m1.report.note;
  expectComplete(maze, m1);
}

TEST(DefaultSolver, TimeLimitStopsTheAttempt) {
  const Problem pb = environment(257, 0.0);
  SolverOptions so;
  so.time_limit_s = 1e-6;
  const Solution s = solve(pb, so);
  EXPECT_EQ(s.report.reason, StopReason::TimeLimit);
  for (const double l : s.field.log_q.values()) ASSERT_FALSE(std::isnan(l));
}

// SolverOptions::interrupt stops every path at its next poll, and the report says so: the
// q-space FMG (a paper-like map), the log-space solver (a map whose q underflows), the
// stationary sweeps and a Solver; polls before the stop run the solve as without the hook.
TEST(DefaultSolver, InterruptStopsEveryPath) {
  struct Case {
    const char* what;
    Problem problem;
    Method method;
    bool linear_first = true;
  };
  SolverOptions no_tree;
  no_tree.hbvp.tree_solve = false;
  const std::vector<Case> cases = {{"q-space", environment(257, 0.0), Method::Hbvp},
                                   {"log-space", serpentine(30), Method::Hbvp, false},
                                   {"gs", environment(129, 0.0), Method::Gs}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    int polls = 0;
    SolverOptions so = no_tree;
    so.method = c.method;
    so.hbvp.linear_first = c.linear_first;
    so.interrupt = [&polls] { return ++polls >= 2; };
    const Solution s = solve(c.problem, so);
    EXPECT_EQ(s.report.reason, StopReason::Interrupted) << s.report.brief();
    EXPECT_FALSE(s.report.converged());
    EXPECT_NE(s.report.note.find("interrupted"), std::string::npos) << s.report.note;
    EXPECT_GE(polls, 2);
    for (const double l : s.field.log_q.values()) ASSERT_FALSE(std::isnan(l));
  }
  // A hook that never stops changes nothing, bit for bit.
  SolverOptions never;
  never.interrupt = [] { return false; };
  const Problem pb = environment(257, 0.0);
  EXPECT_EQ(solve(pb, never).field.log_q, solve(pb).field.log_q);
  Solver solver(never);
  EXPECT_TRUE(solver.solve(pb).report.converged());
}

}  // namespace
}  // namespace hbvp
