// Local relaxation at the goal (multigrid/goal_relaxation.hpp, PaperMultigridOptions::goal_sweeps):
// which nodes it relaxes, that it relaxes them towards eq. (2), and that it buys the paper-mode
// solves their cycles without moving the field. Core tests: no files on disk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/solver.hpp"
#include "multigrid/goal_relaxation.hpp"
#include "qspace/q_level.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using detail::QLevel;
using Mask = PaperMultigridOptions::CoarseMask;

// The free nodes within `radius` (Chebyshev) of a goal node with a free 4-neighbour, by brute
// force over all pairs.
std::vector<std::size_t> bruteForce(const QLevel& L, int radius) {
  std::vector<std::size_t> out;
  const std::ptrdiff_t s = L.stride;
  std::vector<std::pair<int, int>> singular;
  for (int py = 1; py <= L.h; ++py) {
    for (int px = 1; px <= L.w; ++px) {
      const std::size_t i = L.at(px, py);
      if (L.node[i] != Node::Goal) continue;
      for (const std::ptrdiff_t o : {std::ptrdiff_t{1}, std::ptrdiff_t{-1}, s, -s}) {
        if (L.node[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + o)] == Node::Free) {
          singular.emplace_back(px, py);
          break;
        }
      }
    }
  }
  for (int py = 1; py <= L.h; ++py) {
    for (int px = 1; px <= L.w; ++px) {
      if (L.node[L.at(px, py)] != Node::Free) continue;
      for (const auto& [gx, gy] : singular) {
        if (std::max(std::abs(px - gx), std::abs(py - gy)) <= radius) {
          out.push_back(L.at(px, py));
          break;
        }
      }
    }
  }
  return out;
}

TEST(GoalRelaxation, NeighbourhoodIsTheFreeNodesNearPointGoals) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    OccupancyMap m = testing::randomBlockMap(41, 29, 0.2, 3, seed);
    // A second goal near the border (boxes are clipped) and a 2 x 2 goal blob.
    m.cells(2, 1) = Occupancy::Free;
    m.goals.push_back({2, 1});
    for (const Cell c : {Cell{30, 20}, Cell{31, 20}, Cell{30, 21}, Cell{31, 21}}) {
      m.cells[c] = Occupancy::Free;
      m.goals.push_back(c);
    }
    const QLevel L = detail::makeFineLevel(testing::problemOf(m));
    for (const int radius : {1, 3, 8}) {
      std::vector<std::size_t> got;
      detail::findGoalNeighbourhood(L, radius, got);
      EXPECT_EQ(got, bruteForce(L, radius)) << "seed " << seed << ", radius " << radius;
    }
  }
}

TEST(GoalRelaxation, LargeGoalRegionsGetNone) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(60, 40, Occupancy::Free);
  for (int x = 5; x < 55; ++x) m.goals.push_back({x, 20});  // a wall of goals: 50 x 1 cells
  std::vector<std::size_t> got;
  detail::findGoalNeighbourhood(detail::makeFineLevel(testing::problemOf(m)), 4, got);
  EXPECT_FALSE(got.empty()) << "50 boundary cells are within the limit";
  for (int x = 5; x < 55; ++x) m.goals.push_back({x, 21});  // 100 boundary cells
  detail::findGoalNeighbourhood(detail::makeFineLevel(testing::problemOf(m)), 4, got);
  EXPECT_TRUE(got.empty());
}

// With everything outside the box held fixed, repeated sweeps over the box solve eq. (2)
// there: each relaxed node ends up equal to its weighted neighbour sum.
TEST(GoalRelaxation, SweepsSolveEquationTwoOnTheBox) {
  for (const bool per_node : {false, true}) {
    Problem pb = testing::problemOf(testing::randomBlockMap(33, 33, 0.15, 2, 3), 1.1, {0.6, 0.8});
    if (per_node) {
      pb.direction_field = Grid<Vec2>(33, 33);
      for (int y = 0; y < 33; ++y) {
        for (int x = 0; x < 33; ++x)
          pb.direction_field(x, y) = {std::cos(0.2 * x), std::sin(0.2 * x)};
      }
    }
    QLevel L = detail::makeFineLevel(pb);
    for (std::size_t i = 0; i < L.padded(); ++i) {
      if (L.mask[i] != 0.0) L.u[i] = 0.5 + 0.01 * static_cast<double>(i % 17);
    }
    std::vector<std::size_t> box;
    detail::findGoalNeighbourhood(L, 5, box);
    ASSERT_GT(box.size(), 50u);
    const auto before = L.u;
    detail::relaxGoalNeighbourhood(L, box, 400);
    const std::ptrdiff_t s = L.stride;
    double worst = 0.0;
    for (const std::size_t n : box) {
      const auto i = static_cast<std::ptrdiff_t>(n);
      const Stencil w = L.uniform ? L.s : Stencil{L.wl[n], L.wr[n], L.wu[n], L.wd[n]};
      const double sum =
          w.left * L.u[i - 1] + w.right * L.u[i + 1] + w.up * L.u[i - s] + w.down * L.u[i + s];
      worst = std::max(worst, std::abs(sum - L.u[n]));
    }
    EXPECT_LT(worst, 1e-12) << (per_node ? "per-node" : "uniform");
    // Nodes outside the box are untouched.
    for (std::size_t i = 0; i < L.padded(); ++i) {
      if (std::find(box.begin(), box.end(), i) != box.end()) continue;
      ASSERT_EQ(L.u[i], before[i]) << i;
    }
  }
}

SolverOptions paperTo(Mask mask, double tol, int goal_sweeps) {
  SolverOptions o;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = tol;
  o.method = Method::HbvpPaper;
  o.paper.coarse_mask = mask;
  o.paper.coarsest_cells = 16;
  o.paper.goal_sweeps = goal_sweeps;
  return o;
}

// The default sweeps on eight random-block maps of each size (seeds 1-8, bench_solve's
// ToToleranceKeptNewMap): the paper's criterion is met in two Galerkin cycles on every one.
// With 8 sweeps (the earlier default) five of the sixteen took a third cycle, their second
// update 1.04e-3 to 1.5e-3, largest next to the goal.
TEST(GoalRelaxation, DefaultSweepsMeetThePaperCriterionInTwoCycles) {
  const int sweeps = PaperMultigridOptions{}.goal_sweeps;
  for (const int n : {257, 513}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const Problem pb = testing::problemOf(testing::randomBlockMap(n, n, 0.10, 4, seed));
      const Solution s = solve(pb, paperTo(Mask::Galerkin, 1e-3, sweeps));
      ASSERT_TRUE(s.report.converged()) << n << "^2, seed " << seed;
      EXPECT_EQ(s.report.iterations, 2) << n << "^2, seed " << seed;
    }
  }
}

// The bench's random-block maps (bench_solve): the paper's criterion, ||update|| <= 1e-3, is
// met in fewer cycles with local relaxation, and the field stays as close to the converged
// one as without it.
TEST(GoalRelaxation, FewerCyclesToThePaperCriterion) {
  for (const int n : {257, 513}) {
    const Problem pb = testing::problemOf(testing::randomBlockMap(n, n, 0.10, 4, 1));
    const Field exact = solve(pb, paperTo(Mask::Galerkin, 1e-12, 0)).field;
    for (const Mask mask : {Mask::Galerkin, Mask::Dilated}) {
      const Solution off = solve(pb, paperTo(mask, 1e-3, 0));
      const Solution on = solve(pb, paperTo(mask, 1e-3, 8));
      ASSERT_TRUE(off.report.converged());
      ASSERT_TRUE(on.report.converged());
      EXPECT_LT(on.report.iterations, off.report.iterations)
          << n << "^2, mask " << static_cast<int>(mask);
      double err_on = 0.0, err_off = 0.0;
      for (std::size_t i = 0; i < exact.log_q.size(); ++i) {
        const double q = std::exp(exact.log_q.values()[i]);
        err_on = std::max(err_on, std::abs(std::exp(on.field.log_q.values()[i]) - q));
        err_off = std::max(err_off, std::abs(std::exp(off.field.log_q.values()[i]) - q));
      }
      EXPECT_LT(err_on, 1e-3) << n << "^2, mask " << static_cast<int>(mask);
      EXPECT_LT(err_off, 1e-3) << n << "^2, mask " << static_cast<int>(mask);
    }
  }
}

TEST(GoalRelaxation, OptionsAreValidated) {
  SolverOptions o;
  o.paper.goal_sweeps = -1;
  EXPECT_THROW(o.validate(), InputError);
  o.paper.goal_sweeps = 101;
  EXPECT_THROW(o.validate(), InputError);
  o.paper.goal_sweeps = 8;
  o.paper.goal_radius = 0;
  try {
    o.validate();
    FAIL() << "goal_radius = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("paper.goal_radius = 0"), std::string::npos) << e.what();
  }
  o.paper.goal_radius = 65;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace hbvp
