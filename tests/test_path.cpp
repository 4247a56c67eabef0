// Streamlines, clearance and path metrics on synthetic fields (no files needed).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hbvp/error.hpp"
#include "hbvp/path.hpp"
#include "hbvp/search.hpp"
#include "hbvp/solver.hpp"
#include "test_path_support.hpp"

namespace hbvp {
namespace {

using testing::distanceToGoal;
using testing::firstBadSegment;
using testing::passable;
using testing::randomMap;

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

Problem withGoal(const OccupancyMap& m, Cell g) {
  OccupancyMap copy = m;
  copy.cells[g] = Occupancy::Free;
  return makeProblem(copy, std::span<const Cell>(&g, 1));
}

/// A descent field for tests: l = -k * (8-connected path length), -inf where unreachable.
/// It has no local maxima other than the goals (every cell has a strictly closer neighbour).
Field distanceField(const Problem& pb, double k = 0.1) {
  const Grid<double> d = dijkstraField(pb);
  Field f{Grid<double>(pb.width(), pb.height())};
  for (std::size_t i = 0; i < d.size(); ++i) {
    f.log_q.values()[i] = std::isinf(d.values()[i]) ? kNegInf : -k * d.values()[i];
  }
  return f;
}

TEST(Streamline, StraightLineOnARadialField) {
  const Cell g{30, 20};
  const Problem pb = withGoal(randomMap(50, 40, 0.0, 1), g);
  Field f{Grid<double>(50, 40)};
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) f.log_q(x, y) = -0.05 * std::hypot(x - g.x, y - g.y);
  for (GridPoint s : {GridPoint{2.3, 3.7}, GridPoint{47.0, 38.0}, GridPoint{30.0, 1.0}}) {
    const StreamlineResult r = traceStreamline(pb, f, s);
    ASSERT_TRUE(r.reached()) << r.reason;
    EXPECT_TRUE(r.reason.empty());
    EXPECT_LE(distanceToGoal(pb, r.points.back()), 1.0 + 1e-12);
    double len = 0.0;
    for (std::size_t i = 1; i < r.points.size(); ++i)
      len += std::hypot(r.points[i].x - r.points[i - 1].x, r.points[i].y - r.points[i - 1].y);
    const double straight = std::hypot(s.x - g.x, s.y - g.y);
    // The path ends on the goal centre: a straight line, with no detour.
    EXPECT_NEAR(distanceToGoal(pb, r.points.back()), 0.0, 1e-12);
    EXPECT_GT(len, straight - 1e-9);
    EXPECT_LT(len, straight * (1.0 + 1e-3));  // bilinear gradients bend it very slightly
    EXPECT_EQ(firstBadSegment(pb, r.points), -1);
  }
}

TEST(Streamline, RandomMapsReachWithoutTouchingObstacles) {
  int reached = 0, total = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const Problem pb = withGoal(randomMap(40, 30, 0.25, seed), {20, 15});
    const Field f = distanceField(pb);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.45, 0.45);
    for (int y = 0; y < 30; ++y) {
      for (int x = 0; x < 40; ++x) {
        if (!passable(pb, x, y) || std::isinf(f.log_q(x, y))) continue;
        const GridPoint s{x + jitter(rng), y + jitter(rng)};
        const StreamlineResult r = traceStreamline(pb, f, s);
        ++total;
        for (const GridPoint& p : r.points) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
        ASSERT_EQ(firstBadSegment(pb, r.points), -1)
            << "seed " << seed << " start " << x << "," << y;
        if (!r.reached()) {
          EXPECT_FALSE(r.reason.empty());
          continue;
        }
        ++reached;
        EXPECT_LE(distanceToGoal(pb, r.points.back()), 1.0 + 1e-12);
      }
    }
  }
  // The distance field has no spurious maxima: the tracer must not stall on it.
  EXPECT_EQ(reached, total);
}

/// A converged harmonic field (eq. (2) with eps = 0) on a small map, by SOR in q: the kind of
/// field the BVP solvers produce, with weak gradients far from the goal and around obstacles.
Field harmonicField(const Problem& pb) {
  Grid<double> q(pb.width(), pb.height(), 0.0);
  for (int y = 0; y < pb.height(); ++y)
    for (int x = 0; x < pb.width(); ++x)
      if (pb.nodes(x, y) == Node::Goal) q(x, y) = 1.0;
  auto at = [&](int x, int y) { return q.contains(x, y) ? q(x, y) : 0.0; };
  for (int sweep = 0; sweep < 6000; ++sweep) {
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        if (pb.nodes(x, y) != Node::Free) continue;
        const double gs = 0.25 * (at(x + 1, y) + at(x - 1, y) + at(x, y + 1) + at(x, y - 1));
        q(x, y) += 1.9 * (gs - q(x, y));
      }
    }
  }
  Field f{Grid<double>(pb.width(), pb.height())};
  for (std::size_t i = 0; i < q.size(); ++i) {
    f.log_q.values()[i] = q.values()[i] > 0.0 ? std::log(q.values()[i]) : kNegInf;
  }
  return f;
}

TEST(Streamline, HarmonicFieldFromEveryFreeCell) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    OccupancyMap m = randomMap(36, 24, 0.0, seed);
    std::mt19937 rng(seed);
    for (int b = 0; b < 9; ++b) {  // rectangular blocks
      const int x0 = static_cast<int>(rng() % 30), y0 = static_cast<int>(rng() % 20);
      for (int y = y0; y < y0 + 1 + static_cast<int>(rng() % 4); ++y)
        for (int x = x0; x < x0 + 1 + static_cast<int>(rng() % 6); ++x)
          if (m.cells.contains(x, y)) m.cells(x, y) = Occupancy::Obstacle;
    }
    const Problem pb = withGoal(m, {2, 2});
    const Field f = harmonicField(pb);
    const ValidityReport v = checkValidity(pb, f);
    EXPECT_EQ(v.valid_cells, v.reachable_cells) << "seed " << seed;
    int total = 0, reached = 0;
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        if (pb.nodes(x, y) != Node::Free || std::isinf(f.log_q(x, y))) continue;
        const StreamlineResult r = traceStreamline(pb, f, {x + 0.3, y - 0.2});
        ++total;
        ASSERT_EQ(firstBadSegment(pb, r.points), -1) << "seed " << seed << " " << x << "," << y;
        if (!r.reached()) {
          ADD_FAILURE() << "seed " << seed << " start " << x << "," << y << ": " << r.reason;
          continue;
        }
        ++reached;
        EXPECT_LE(distanceToGoal(pb, r.points.back()), 1.0 + 1e-12);
      }
    }
    EXPECT_EQ(reached, total);
  }
}

/// Turns between consecutive segments of more than 120 degrees (a step back).
int sharpTurns(const std::vector<GridPoint>& pts) {
  int n = 0;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double ax = pts[i].x - pts[i - 1].x, ay = pts[i].y - pts[i - 1].y;
    const double bx = pts[i + 1].x - pts[i].x, by = pts[i + 1].y - pts[i].y;
    const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
    if (na > 0.0 && nb > 0.0 && (ax * bx + ay * by) < -0.5 * na * nb) ++n;
  }
  return n;
}

// Rooms of 15 x 15 cells behind 1-cell doors, the solved field (eps = 0). A streamline that
// meets a door's jamb at an angle takes the discrete move into the door straight from where it
// stands. Stepping back to its cell's centre first turned 4.4% of these paths by more than 120
// degrees (332 of 7488); now one.
TEST(Streamline, IntoADoorWithoutSteppingBack) {
  int total = 0, sharp = 0;
  for (std::uint32_t seed : {2u, 3u}) {
    constexpr int n = 64, room = 16;
    OccupancyMap m = randomMap(n, n, 0.0, seed);
    std::mt19937 rng(seed);
    for (int k = room; k < n; k += room) {
      for (int i = 0; i < n; ++i) {
        m.cells(k, i) = Occupancy::Obstacle;
        m.cells(i, k) = Occupancy::Obstacle;
      }
    }
    for (int a = 0; a < n; a += room) {
      for (int k = room; k < n; k += room) {
        m.cells(k, a + 1 + static_cast<int>(rng() % (room - 1))) = Occupancy::Free;
        m.cells(a + 1 + static_cast<int>(rng() % (room - 1)), k) = Occupancy::Free;
      }
    }
    const Problem pb = withGoal(m, {3, 3});
    const Field f = solve(pb).field;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        if (pb.nodes(x, y) != Node::Free) continue;
        const StreamlineResult r = traceStreamline(pb, f, {x + 0.2, y + 0.1});
        ASSERT_TRUE(r.reached()) << "seed " << seed << " " << x << "," << y << ": " << r.reason;
        ASSERT_EQ(firstBadSegment(pb, r.points), -1) << "seed " << seed << " " << x << "," << y;
        ++total;
        sharp += sharpTurns(r.points) > 0 ? 1 : 0;
      }
    }
  }
  EXPECT_LE(sharp, total / 200) << sharp << " of " << total << " paths step back";
}

TEST(Streamline, EdgeCases) {
  OccupancyMap m = randomMap(8, 4, 0.0, 1);
  for (int y = 0; y < 4; ++y) m.cells(4, y) = Occupancy::Obstacle;
  const Problem pb = withGoal(m, {1, 1});
  const Field f = distanceField(pb);
  // Start equals goal: reached with one point.
  const StreamlineResult same = traceStreamline(pb, f, {1.0, 1.0});
  EXPECT_TRUE(same.reached());
  EXPECT_EQ(same.points.size(), 1u);
  // Start on an obstacle, outside, NaN: InputError.
  EXPECT_THROW(traceStreamline(pb, f, {4.0, 2.0}), InputError);
  EXPECT_THROW(traceStreamline(pb, f, {4.4, 2.0}), InputError);
  EXPECT_THROW(traceStreamline(pb, f, {-0.6, 2.0}), InputError);
  EXPECT_THROW(traceStreamline(pb, f, {std::nan(""), 2.0}), InputError);
  // Cut off from every goal.
  const StreamlineResult cut = traceStreamline(pb, f, {6.0, 2.0});
  EXPECT_EQ(cut.status, PathStatus::Unreachable);
  EXPECT_FALSE(cut.reason.empty());
  EXPECT_EQ(toString(cut.status), "unreachable");
  // An underflowed cell (ln q = -inf) next to finite ones is not cut off: it steps out.
  Field rim = f;
  rim.log_q(3, 3) = kNegInf;
  const StreamlineResult out = traceStreamline(pb, rim, {3.2, 2.9});
  EXPECT_TRUE(out.reached()) << out.reason;
  EXPECT_EQ(out.points[1], (GridPoint{3.0, 3.0}));
  EXPECT_EQ(firstBadSegment(pb, out.points), -1);
  // Wrong field size.
  EXPECT_THROW(traceStreamline(pb, Field{Grid<double>(3, 3)}, {1.0, 1.0}), InputError);
}

TEST(Streamline, GoalInsideSmallRadiusEndsAtTheGoalCentre) {
  const Problem pb = withGoal(randomMap(10, 10, 0.0, 1), {5, 5});
  const Field f = distanceField(pb);
  StreamlineOptions o;
  o.goal_radius = 0.2;
  const StreamlineResult r = traceStreamline(pb, f, {5.4, 5.4}, o);
  ASSERT_TRUE(r.reached());
  EXPECT_EQ(r.points.back(), (GridPoint{5.0, 5.0}));
}

TEST(Streamline, StallsAreReportedNotLooped) {
  const Problem pb = withGoal(randomMap(30, 10, 0.0, 1), {0, 0});
  // Flat field: every free cell has the same ln q.
  Field flat{Grid<double>(30, 10, -5.0)};
  flat.log_q(0, 0) = 0.0;
  const StreamlineResult r = traceStreamline(pb, flat, {25.2, 5.1});
  EXPECT_EQ(r.status, PathStatus::FlatField);
  EXPECT_NE(r.reason.find("local minimum"), std::string::npos) << r.reason;
  // A planted maximum of ln q (a local minimum of p) traps descent from nearby.
  Field bump = distanceField(pb);
  bump.log_q(20, 5) = 0.0 - 1e-3;
  const StreamlineResult t = traceStreamline(pb, bump, {21.3, 5.2});
  EXPECT_FALSE(t.reached());
  EXPECT_FALSE(t.reason.empty());
  EXPECT_EQ(firstBadSegment(pb, t.points), -1);
  // Step limit.
  StreamlineOptions few;
  few.max_steps = 3;
  const StreamlineResult s = traceStreamline(pb, distanceField(pb), {25.0, 5.0}, few);
  EXPECT_EQ(s.status, PathStatus::StepLimit);
  EXPECT_EQ(s.points.size(), 4u);
  EXPECT_NE(s.reason.find("max_steps"), std::string::npos);
}

TEST(Streamline, NarrowGapAndBlockedCornerAreRespected) {
  // A wall with a diagonal-only "gap": passing it would cut a blocked corner.
  //   col 10 blocked except row 5; col 11 blocked except row 6 -> (10,5)->(11,6) is a cut.
  OccupancyMap m = randomMap(20, 12, 0.0, 1);
  for (int y = 0; y < 12; ++y) {
    if (y != 5) m.cells(10, y) = Occupancy::Obstacle;
    if (y != 6) m.cells(11, y) = Occupancy::Obstacle;
  }
  const Problem pb = withGoal(m, {18, 6});
  Field f{Grid<double>(20, 12)};
  // A made-up field that pulls straight toward the goal through the wall.
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 20; ++x) f.log_q(x, y) = -0.1 * std::hypot(x - 18, y - 6);
  for (int y = 0; y < 12; ++y) {
    if (y != 5) f.log_q(10, y) = kNegInf;
    if (y != 6) f.log_q(11, y) = kNegInf;
  }
  const StreamlineResult r = traceStreamline(pb, f, {3.0, 5.0});
  EXPECT_FALSE(r.reached());
  EXPECT_EQ(firstBadSegment(pb, r.points), -1);
  for (const GridPoint& p : r.points) EXPECT_LT(p.x, 10.5);
}

TEST(Streamline, OptionsAreValidated) {
  for (auto bad : {StreamlineOptions{0.0}, StreamlineOptions{1.5}, StreamlineOptions{0.5, 0},
                   StreamlineOptions{0.5, 10, 0.0}, StreamlineOptions{0.5, 10, 1.0, -1.0},
                   StreamlineOptions{0.5, 10, 1.0, 1e-12, 0}}) {
    EXPECT_THROW(bad.validate(), InputError);
  }
  try {
    StreamlineOptions{2.0}.validate();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("streamline.step"), std::string::npos);
  }
  StreamlineOptions{}.validate();
}

TEST(Streamline, WorldCoordinates) {
  const MapGeometry g{0.05, {-10.0, -10.0, 0.3}};
  const std::vector<GridPoint> pts = {{0.0, 0.0}, {3.5, 7.25}};
  const std::vector<Point> w = polylineToWorld(g, 100, pts);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[1], toWorld(g, 100, pts[1]));
}

TEST(Clearance, MatchesBruteForce) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const OccupancyMap m = randomMap(17 + static_cast<int>(seed), 11, 0.1 * seed, seed);
    const Problem pb = withGoal(m, {0, 0});
    const Grid<double> c = clearanceMap(pb);
    for (int y = 0; y < pb.height(); ++y) {
      for (int x = 0; x < pb.width(); ++x) {
        // Brute force over obstacle cells and the ring just outside the map.
        double best = std::numeric_limits<double>::infinity();
        for (int oy = -1; oy <= pb.height(); ++oy)
          for (int ox = -1; ox <= pb.width(); ++ox)
            if (!passable(pb, ox, oy)) best = std::min(best, std::hypot(ox - x, oy - y));
        ASSERT_NEAR(c(x, y), best, 1e-12) << x << "," << y;
      }
    }
  }
}

TEST(Metrics, LShapedPath) {
  const Problem pb = withGoal(randomMap(12, 12, 0.0, 1), {0, 0});
  const Grid<double> c = clearanceMap(pb);
  const std::vector<GridPoint> pts = {{2, 2}, {5, 2}, {5, 6}};
  const PathMetrics m = measurePath(pts, c, 0.05);
  EXPECT_DOUBLE_EQ(m.length_cells, 7.0);
  ASSERT_TRUE(m.length_m.has_value());
  EXPECT_NEAR(*m.length_m, 0.35, 1e-12);
  EXPECT_NEAR(m.turning_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(m.max_curvature, (M_PI / 2) / 3.5, 1e-12);
  EXPECT_EQ(m.points, 3);
  EXPECT_DOUBLE_EQ(m.min_clearance_cells, 3.0);  // (2,2) is 3 cells from the outside ring
  EXPECT_NEAR(m.mean_clearance_cells, (3.0 + 3.0 + 6.0) / 3.0, 1e-12);
  // Bilinear sampling between centres, and no metres without a resolution.
  const std::vector<GridPoint> mid = {{2.5, 2.0}, {2.5, 2.0}};
  const PathMetrics h = measurePath(mid, c);
  EXPECT_DOUBLE_EQ(h.min_clearance_cells, 3.0);
  EXPECT_FALSE(h.length_m.has_value());
  EXPECT_EQ(h.turning_rad, 0.0);
  EXPECT_EQ(measurePath({}, c).points, 0);
  // A zig-zag: turning adds up |heading changes| both ways.
  const std::vector<GridPoint> zig = {{1, 1}, {2, 2}, {3, 1}, {4, 2}};
  EXPECT_NEAR(measurePath(zig, c).turning_rad, M_PI, 1e-12);
}

}  // namespace
}  // namespace hbvp
