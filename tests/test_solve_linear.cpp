// Linear (q-space) solvers: BVP-GS (lexicographic, red-black), BVP-SOR and the paper-mode HBVP.
// Core tests: no files on disk.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "hbvp/solver.hpp"
#include "solve_oracle.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using testing::directSolveQ;
using testing::problemOf;
using testing::randomBlockMap;

double qAt(const Field& f, int x, int y) {
  return std::exp(f.log_q(x, y));
}

SolverOptions tight(Method m, double tol = 1e-13) {
  SolverOptions o;
  o.method = m;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = tol;
  o.max_iterations = 200000;
  return o;
}

SolverOptions paper(PaperMultigridOptions::CoarseMask mask, double tol = 1e-13) {
  SolverOptions o = tight(Method::HbvpPaper, tol);
  o.paper.coarse_mask = mask;
  o.paper.coarsest_cells = 4;
  o.paper.max_cycles = 200;
  return o;
}

struct Named {
  const char* name;
  SolverOptions options;
};
std::vector<Named> allLinear(double tol = 1e-13) {
  return {{"gs", tight(Method::Gs, tol)},
          {"gs-rb", tight(Method::GsRedBlack, tol)},
          {"sor", tight(Method::Sor, tol)},
          {"hbvp-paper-injection", paper(PaperMultigridOptions::CoarseMask::Injection, tol)},
          {"hbvp-paper-dilated", paper(PaperMultigridOptions::CoarseMask::Dilated, tol)},
          {"hbvp-galerkin", paper(PaperMultigridOptions::CoarseMask::Galerkin, tol)}};
}

// Rectangle: column 0 is the goal, columns 1..n are free, h rows; the map border is an
// obstacle. With v = (1, 0) the exact discrete solution separates: q = sum_k c_k S_k(y) X_k(x)
// with S_k(y) = sin(k pi (y+1)/(h+1)) (a discrete sine series of the all-ones goal column) and
// X_k solving w_r X(x+1) - (1 - cos(theta_k)/2) X(x) + w_l X(x-1) = 0, X(0) = 1, X(n+1) = 0.
// h = 1 is the 1-D channel q_x = sinh((N-x)t)/sinh(Nt), cosh t = 2 (for eps = 0), N = n + 1.
double closedForm(int n, int h, double eps, int x, int y) {
  const Stencil s = stencilFor(eps, {1.0, 0.0});
  double q = 0.0;
  for (int k = 1; k <= h; ++k) {
    const double th = k * std::numbers::pi / (h + 1);
    double ck = 0.0;
    for (int j = 0; j < h; ++j) ck += std::sin(th * (j + 1));
    ck *= 2.0 / (h + 1);
    const double a = 1.0 - std::cos(th) / 2.0;
    const double disc = std::sqrt(a * a - 4.0 * s.right * s.left);
    const double lp = (a + disc) / (2.0 * s.right), lm = (a - disc) / (2.0 * s.right);
    const double r = std::pow(lp / lm, n + 1);
    const double X = (r * std::pow(lm, x) - std::pow(lp, x)) / (r - 1.0);
    q += ck * std::sin(th * (y + 1)) * X;
  }
  return q;
}

OccupancyMap rectangle(int n, int h) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(n + 1, h, Occupancy::Free);
  for (int y = 0; y < h; ++y) m.goals.push_back({0, y});
  return m;
}

// Solves with `m`. The paper's SOR omega is tuned for eps = 0: for eps = 1.5 its iteration
// matrix is strongly non-normal and the update grows transiently by more than 1e3 (measured
// x9000 on these maps) before decaying, which the solver reports as Diverging. There SOR is
// checked to say so, and then rerun with a user omega of 1.3.
Solution solveNamed(const Problem& pb, SolverOptions o) {
  Solution s = solve(pb, o);
  if (o.method == Method::Sor && pb.epsilon >= 1.5 && o.sor_omega == 0.0) {
    EXPECT_EQ(s.report.reason, StopReason::Diverging) << "paper SOR at eps = 1.5";
    o.sor_omega = 1.3;
    s = solve(pb, o);
  }
  return s;
}

TEST(SolveLinear, ChannelMatchesSinhClosedForm) {
  const int N = 30;  // goal at x = 0, free x = 1..29, the outside at x = 30 holds q = 0
  const double t = std::acosh(2.0);
  const Problem pb = problemOf(rectangle(N - 1, 1));
  for (Named m : allLinear()) {
    // q spans 1 .. 1e-17 here: stop on the relative residual so every cell is accurate.
    m.options.criterion = StopCriterion::RelativeResidual;
    m.options.tolerance = 1e-13;
    const Solution s = solve(pb, m.options);
    ASSERT_TRUE(s.report.converged()) << m.name;
    for (int x = 1; x < N; ++x) {
      const double exact = std::sinh((N - x) * t) / std::sinh(N * t);
      EXPECT_NEAR(qAt(s.field, x, 0) / exact, 1.0, 1e-9) << m.name << " x=" << x;
    }
  }
}

TEST(SolveLinear, RectangleMatchesSeparableClosedForm) {
  const int n = 36, h = 17;
  for (double eps : {0.0, 1.0}) {
    const Problem pb = problemOf(rectangle(n, h), eps);
    for (const Named& m : allLinear()) {
      const Solution s = solve(pb, m.options);
      ASSERT_TRUE(s.report.converged()) << m.name << " eps=" << eps;
      double worst = 0.0;
      for (int y = 0; y < h; ++y) {
        for (int x = 1; x <= n; ++x) {
          worst = std::max(worst, std::abs(qAt(s.field, x, y) - closedForm(n, h, eps, x, y)));
        }
      }
      EXPECT_LT(worst, 1e-9) << m.name << " eps=" << eps;
    }
  }
}

TEST(SolveLinear, AgreesWithSparseLuOnRandomMaps) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const OccupancyMap map = randomBlockMap(37, 26, 0.2, 3, seed);
    for (double eps : {0.0, 0.5, 1.5}) {
      const Problem pb = problemOf(map, eps, {0.6, -0.8});
      const Grid<double> exact = directSolveQ(pb);
      for (const Named& m : allLinear(1e-12)) {
        const Solution s = solveNamed(pb, m.options);
        ASSERT_TRUE(s.report.converged())
            << m.name << " seed=" << seed << " eps=" << eps << " " << toString(s.report.reason);
        double worst = 0.0;
        for (int y = 0; y < pb.height(); ++y) {
          for (int x = 0; x < pb.width(); ++x) {
            worst = std::max(worst, std::abs(qAt(s.field, x, y) - exact(x, y)));
          }
        }
        EXPECT_LT(worst, 1e-9) << m.name << " seed=" << seed << " eps=" << eps;
      }
    }
  }
}

TEST(SolveLinear, PaperModeWithLargeCoarsestGridAndStrongPerturbation) {
  // coarsest_cells = 64: the coarsest level is solved by SOR, on a stencil with eps_k = 1.9.
  // The paper's omega would grow transiently by > 1e3 there; the level's own omega must not.
  const OccupancyMap map = randomBlockMap(120, 90, 0.01, 2, 9);
  for (double eps : {0.5, 1.5}) {
    const Problem pb = problemOf(map, eps, {0.6, 0.8});
    SolverOptions o = paper(PaperMultigridOptions::CoarseMask::Dilated, 1e-12);
    o.paper.coarsest_cells = 64;
    const Solution s = solve(pb, o);
    ASSERT_EQ(s.report.levels, 2);
    EXPECT_GT(s.report.per_level.front().iterations, 5);  // a real coarsest solve happened
    ASSERT_TRUE(s.report.converged()) << "eps=" << eps << " " << toString(s.report.reason);
    const Grid<double> exact = directSolveQ(pb);
    double worst = 0.0;
    for (int y = 0; y < pb.height(); ++y)
      for (int x = 0; x < pb.width(); ++x)
        worst = std::max(worst, std::abs(qAt(s.field, x, y) - exact(x, y)));
    EXPECT_LT(worst, 1e-9) << "eps=" << eps;
  }
}

TEST(SolveLinear, DiscreteMaximumPrinciple) {
  const OccupancyMap map = randomBlockMap(45, 31, 0.25, 4, 7);
  for (double eps : {0.0, 1.5}) {
    const Problem pb = problemOf(map, eps, {-0.28, 0.96});
    for (const Named& m : allLinear(1e-12)) {
      const Solution s = solveNamed(pb, m.options);
      ASSERT_TRUE(s.report.converged()) << m.name << " eps=" << eps;
      const Grid<double> p = s.field.potentialGrid();
      int checked = 0;
      for (int y = 0; y < pb.height(); ++y) {
        for (int x = 0; x < pb.width(); ++x) {
          if (pb.nodes(x, y) != Node::Free || !std::isfinite(s.field.log_q(x, y))) continue;
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (Cell c : {Cell{x - 1, y}, Cell{x + 1, y}, Cell{x, y - 1}, Cell{x, y + 1}}) {
            const double v = p.contains(c) ? p[c] : 1.0;  // outside the map: p = 1
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
          ++checked;
          EXPECT_FALSE(p(x, y) < lo - 1e-12) << m.name << " strict local min at " << x << "," << y;
          EXPECT_FALSE(p(x, y) > hi + 1e-12) << m.name << " strict local max at " << x << "," << y;
        }
      }
      EXPECT_GT(checked, 500) << m.name;
    }
  }
}

TEST(SolveLinear, GaussSeidelUpdateAndErrorDecreaseMonotonically) {
  const OccupancyMap map = randomBlockMap(30, 22, 0.2, 3, 11);
  const Problem pb = problemOf(map, 0.5, {0.6, 0.8});
  const Grid<double> exact = directSolveQ(pb);
  for (Method method : {Method::Gs, Method::GsRedBlack}) {
    SolverOptions o = tight(method);
    o.max_iterations = 400;
    const Solution full = solve(pb, o);
    ASSERT_GE(full.report.history.size(), 100u);
    for (std::size_t i = 1; i < full.report.history.size(); ++i) {
      EXPECT_LE(full.report.history[i], full.report.history[i - 1] * (1.0 + 1e-12))
          << toString(method) << " sweep " << i;
    }
    double last = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= 60; k += 3) {
      o.max_iterations = k;
      const Solution s = solve(pb, o);
      double err = 0.0;
      for (int y = 0; y < pb.height(); ++y)
        for (int x = 0; x < pb.width(); ++x)
          err = std::max(err, std::abs(qAt(s.field, x, y) - exact(x, y)));
      EXPECT_LE(err, last * (1.0 + 1e-12)) << toString(method) << " after " << k << " sweeps";
      last = err;
    }
    EXPECT_LT(last, 0.5);
  }
}

TEST(SolveLinear, ReportIsFilled) {
  const Problem pb = problemOf(randomBlockMap(70, 50, 0.15, 3, 5), 0.5, {1.0, 0.0});
  SolverOptions o = paper(PaperMultigridOptions::CoarseMask::Dilated, 1e-10);
  o.paper.coarsest_cells = 8;
  const Solution s = solve(pb, o);
  const SolveReport& r = s.report;
  EXPECT_EQ(r.method, Method::HbvpPaper);
  EXPECT_EQ(r.criterion, StopCriterion::UpdateMaxNorm);
  EXPECT_TRUE(r.converged()) << toString(r.reason);
  EXPECT_EQ(r.levels, 4);  // 70x50 -> 35x25 -> 17x12 -> 8x6
  ASSERT_EQ(r.per_level.size(), 4u);
  EXPECT_EQ(r.per_level.front().width, 8);
  EXPECT_EQ(r.per_level.front().height, 6);
  EXPECT_EQ(r.per_level.back().width, 70);
  EXPECT_EQ(r.per_level.back().height, 50);
  EXPECT_EQ(static_cast<std::size_t>(r.iterations), r.history.size());
  EXPECT_EQ(r.residual, r.history.back());
  EXPECT_LE(r.residual, 1e-10);
  EXPECT_GT(r.time_ms, 0.0);
  EXPECT_LT(r.max_relative_residual, 1e-6);
  for (const LevelReport& l : r.per_level) EXPECT_GT(l.iterations, 0);
}

TEST(SolveLinear, IterationLimitAndRelativeResidualUnderflow) {
  // A 1-wide corridor of 1200 cells: q shrinks ~0.27 per cell, so q underflows to 0 far from
  // the goal and the relative residual cannot be met by a linear method.
  OccupancyMap m;
  m.cells = Grid<Occupancy>(1200, 1, Occupancy::Free);
  m.goals.push_back({0, 0});
  const Problem pb = problemOf(m);
  SolverOptions o;
  o.method = Method::Sor;
  o.criterion = StopCriterion::RelativeResidual;
  o.tolerance = 1e-6;
  o.max_iterations = 3000;
  const Solution s = solve(pb, o);
  EXPECT_EQ(s.report.reason, StopReason::IterationLimit);
  EXPECT_EQ(s.report.iterations, 3000);
  EXPECT_FALSE(s.report.note.empty());
  // Near the goal the field is still right: q_1 = sinh(1199 t)/sinh(1200 t) = e^-t = 2 - sqrt 3.
  EXPECT_NEAR(qAt(s.field, 1, 0), 2.0 - std::sqrt(3.0), 1e-9);
}

// The report's max_relative_residual is computed from q (q_level.hpp); it must be the
// residual of the exported field, also early in a solve (large residuals, cells at q = 0 in
// the corridor, a per-cell direction field).
TEST(SolveLinear, ReportedResidualIsTheFieldsResidual) {
  OccupancyMap corridor;
  corridor.cells = Grid<Occupancy>(900, 3, Occupancy::Free);
  for (int x = 0; x < 900; ++x) corridor.cells(x, 0) = corridor.cells(x, 2) = Occupancy::Obstacle;
  corridor.goals.push_back({0, 1});
  Problem field_dirs = problemOf(randomBlockMap(60, 40, 0.12, 3, 6), 1.0);
  field_dirs.direction_field = Grid<Vec2>(60, 40, Vec2{0.6, 0.8});
  field_dirs.direction_field(10, 10) = Vec2{-1.0, 0.0};
  const std::vector<Problem> problems = {problemOf(randomBlockMap(70, 50, 0.15, 3, 5), 0.5),
                                         problemOf(corridor), field_dirs};
  for (const Problem& pb : problems) {
    for (Named n : allLinear(1e-12)) {
      n.options.max_iterations = 4;  // stopped early on purpose
      n.options.paper.max_cycles = 2;
      const Solution s = solve(pb, n.options);
      const double field = maxRelativeResidual(pb, s.field);
      EXPECT_NEAR(s.report.max_relative_residual, field, 1e-12 * std::max(1.0, field))
          << n.name << " problem " << (&pb - problems.data());
    }
  }
}

TEST(SolveLinear, UnreachableFreeCellsAreMinusInfinity) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(9, 5, Occupancy::Free);
  for (int y = 0; y < 5; ++y) m.cells(4, y) = Occupancy::Obstacle;  // wall cuts the map in two
  m.goals.push_back({1, 2});
  const Problem pb = problemOf(m);
  for (const Named& n : allLinear(1e-10)) {
    const Solution s = solve(pb, n.options);
    EXPECT_EQ(s.field.log_q(1, 2), 0.0) << n.name;
    EXPECT_TRUE(std::isfinite(s.field.log_q(3, 4))) << n.name;
    EXPECT_EQ(s.field.log_q(4, 0), -std::numeric_limits<double>::infinity()) << n.name;
    EXPECT_EQ(s.field.log_q(7, 3), -std::numeric_limits<double>::infinity()) << n.name;
  }
}

TEST(SolveLinear, PaperSorOmegaAndTimeLimit) {
  OccupancyMap m = randomBlockMap(200, 200, 0.1, 3, 3);
  const Problem pb = problemOf(m);
  SolverOptions o = tight(Method::Gs, 1e-15);
  o.time_limit_s = 0.01;
  const Solution s = solve(pb, o);
  EXPECT_EQ(s.report.reason, StopReason::TimeLimit);
  EXPECT_GE(s.report.iterations, 1);
  // SOR needs far fewer sweeps than GS on the same tolerance (the paper's omega at work).
  const Problem small = problemOf(randomBlockMap(48, 48, 0.1, 3, 4));
  const Solution gs = solve(small, tight(Method::Gs, 1e-10));
  const Solution sor = solve(small, tight(Method::Sor, 1e-10));
  ASSERT_TRUE(gs.report.converged());
  ASSERT_TRUE(sor.report.converged());
  EXPECT_LT(sor.report.iterations * 3, gs.report.iterations);
}

}  // namespace
}  // namespace hbvp
