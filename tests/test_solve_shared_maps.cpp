// Linear solvers on the shared third-party maps (../shared/maps): agreement with a direct
// sparse solve on a real-map crop, the paper-mode HBVP convergence per V-cycle, W-cycles
// against V-cycles on the Galerkin levels, and how the Gauss-Seidel baselines report a field
// that underflows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "galerkin_driver.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/solver.hpp"
#include "shared_maps.hpp"
#include "solve_oracle.hpp"
#include "solve_support.hpp"

namespace hbvp {
namespace {

using Mask = PaperMultigridOptions::CoarseMask;

SolverOptions options(Method m, double tol) {
  SolverOptions o;
  o.method = m;
  o.criterion = StopCriterion::UpdateMaxNorm;
  o.tolerance = tol;
  o.max_iterations = 200000;
  return o;
}

SolverOptions paper(Mask mask, double tol) {
  SolverOptions o = options(Method::HbvpPaper, tol);
  o.paper.coarse_mask = mask;
  o.paper.coarsest_cells = 8;
  o.paper.max_cycles = 100;
  return o;
}

// On large_mine q underflows far from the goal. Under the relative criterion the front of the
// early sweeps puts a subnormal q next to a normal one, and the ratio overflows to +inf; that is
// "not converged", not divergence (which GS reported after 7 sweeps before): the update
// decides divergence, and the report says why the residual is undefined.
TEST(SolveSharedMaps, GaussSeidelUnderflowIsNotDivergence) {
  const Problem pb = makeProblem(testing::loadSharedMap("large_mine"), {});
  for (const Method m : {Method::Gs, Method::GsRedBlack, Method::Sor}) {
    SolverOptions o;
    o.method = m;
    o.max_iterations = 12;
    const Solution s = solve(pb, o);
    EXPECT_EQ(s.report.reason, StopReason::IterationLimit) << toString(m);
    EXPECT_EQ(s.report.iterations, 12) << toString(m);
    EXPECT_NE(s.report.note.find("underflow"), std::string::npos) << toString(m);
  }
}

// W-cycles on the Galerkin levels (the default solver's attempts, fmg_linear.cpp) need fewer
// cycles than V-cycles to the default's relative criterion on real maps, and reach the same
// field. From the Dirichlet data, without the solver's FMG start; counts measured: arena2
// 18 -> 16, small_mine 14 -> 10.
TEST(SolveSharedMaps, WCyclesNeedFewerCyclesThanVCycles) {
  for (const std::string name : {"arena2", "small_mine"}) {
    const Problem pb = makeProblem(testing::loadSharedMap(name), {});
    detail::QLevel v = detail::makeFineLevel(pb);
    detail::QLevel w = v;
    const int v_cycles = testing::galerkinCyclesToRelative(v, 1, 5e-7);
    const int w_cycles = testing::galerkinCyclesToRelative(w, 2, 5e-7);
    ASSERT_GT(v_cycles, 0) << name;
    ASSERT_GT(w_cycles, 0) << name;
    EXPECT_LT(w_cycles, v_cycles) << name;
    double worst = 0.0;
    for (std::size_t i = 0; i < v.u.size(); ++i) {
      if (v.reach[i] != 0 && v.mask[i] != 0.0) {
        worst = std::max(worst, std::abs(std::log(w.u[i] / v.u[i])));
      }
    }
    EXPECT_LE(worst, 1e-4) << name;
  }
}

TEST(SolveSharedMaps, Arena2CropAgreesWithSparseLu) {
  const OccupancyMap full = io::readMovingAiMap(testing::sharedMapPath("movingai/arena2.map"));
  ASSERT_EQ(full.width(), 281);
  OccupancyMap crop = testing::crop(full, 100, 60, 64, 64);
  crop.goals = {testing::firstFreeFrom(crop, 32, 32)};
  for (double eps : {0.0, 0.5, 1.5}) {
    const Problem pb = testing::problemOf(crop, eps, {0.8, 0.6});
    const Grid<double> exact = testing::directSolveQ(pb);
    // Point-injected coarse masks (the paper's) do not converge on this crop; see the next test.
    struct Case {
      const char* name;
      SolverOptions o;
    };
    SolverOptions sor = options(Method::Sor, 1e-12);
    if (eps >= 1.5) sor.sor_omega = 1.3;  // the paper's omega grows transiently there
    const Case cases[] = {{"gs", options(Method::Gs, 1e-12)},
                          {"gs-rb", options(Method::GsRedBlack, 1e-12)},
                          {"sor", sor},
                          {"hbvp-dilated", paper(Mask::Dilated, 1e-12)},
                          {"hbvp-galerkin", paper(Mask::Galerkin, 1e-12)}};
    for (const Case& c : cases) {
      const Solution s = solve(pb, c.o);
      ASSERT_TRUE(s.report.converged()) << c.name << " eps=" << eps;
      double worst = 0.0;
      for (int y = 0; y < pb.height(); ++y)
        for (int x = 0; x < pb.width(); ++x)
          worst = std::max(worst, std::abs(std::exp(s.field.log_q(x, y)) - exact(x, y)));
      EXPECT_LT(worst, 1e-8) << c.name << " eps=" << eps;
    }
  }
}

class PaperModeOnSharedMap : public ::testing::TestWithParam<const char*> {};

// Dilated coarse masks: the update norm falls every V-cycle (factor < 1) on every shared
// Moving AI map. Point injection (the paper's representation) diverges on most of them; that
// must be detected and reported, never hang or produce NaN silently.
TEST_P(PaperModeOnSharedMap, DilatedConvergesInjectionIsReported) {
  const Problem pb = makeProblem(testing::loadSharedMap(GetParam()), {});

  SolverOptions dil = paper(Mask::Dilated, 1e-9);
  dil.paper.max_cycles = 12;
  const Solution s = solve(pb, dil);
  const std::vector<double>& h = s.report.history;
  ASSERT_FALSE(h.empty());
  EXPECT_NE(s.report.reason, StopReason::Diverging);
  for (std::size_t i = 1; i < h.size(); ++i) {
    EXPECT_LT(h[i], h[i - 1]) << GetParam() << " cycle " << i;
  }
  for (int y = 0; y < pb.height(); y += 7)
    for (int x = 0; x < pb.width(); x += 7) ASSERT_FALSE(std::isnan(s.field.log_q(x, y)));

  SolverOptions inj = paper(Mask::Injection, 1e-9);
  inj.paper.max_cycles = 12;
  const Solution t = solve(pb, inj);
  if (t.report.reason == StopReason::Diverging) {
    if (t.report.iterations == 0) {
      EXPECT_FALSE(t.report.note.empty()) << GetParam();
    }
    for (int y = 0; y < pb.height(); y += 7)
      for (int x = 0; x < pb.width(); x += 7) ASSERT_FALSE(std::isnan(t.field.log_q(x, y)));
  } else if (t.report.converged()) {
    EXPECT_LE(t.report.residual, 1e-9) << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(MovingAi, PaperModeOnSharedMap,
                         ::testing::Values("arena2", "AR0500SR", "random512-10-0", "8room_000",
                                           "Berlin_0_512", "maze512-1-0", "Milan_1_1024"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace hbvp
