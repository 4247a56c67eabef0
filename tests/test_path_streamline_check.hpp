#pragma once
// Shared body of the "1000 random starts" streamline property tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "hbvp/path.hpp"
#include "hbvp/reachability.hpp"
#include "hbvp/search.hpp"
#include "shared_maps.hpp"
#include "test_path_support.hpp"

namespace hbvp::testing {

/// Random starts per map in the streamline property tests. The sanitizer build checks memory
/// and UB, not statistics, so it traces fewer.
#ifdef HBVP_SANITIZED_BUILD
inline constexpr int kRandomStarts = 100;
#else
inline constexpr int kRandomStarts = 1000;
#endif

/// l = -k * (8-connected distance to the nearest goal), -inf where unreachable: a legitimate
/// descent field with no maxima other than the goals (every cell has a strictly closer
/// neighbour), used until/besides the BVP solver.
inline Field distanceDescentField(const Problem& pb, double k = 0.05) {
  const Grid<double> d = dijkstraField(pb);
  Field f{Grid<double>(pb.width(), pb.height())};
  for (std::size_t i = 0; i < d.size(); ++i) {
    f.log_q.values()[i] =
        std::isinf(d.values()[i]) ? -std::numeric_limits<double>::infinity() : -k * d.values()[i];
  }
  return f;
}

/// Traces `n` streamlines from random sub-cell starts in random free cells 4-connected to a
/// goal. Fails the test if any path touches a blocked cell or cuts a corner (independent
/// segment check), or reports reached without ending within goal_radius of a goal cell centre.
/// Returns how many reached.
inline int checkRandomStreamlines(const std::string& name, const Problem& pb, const Field& f, int n,
                                  std::uint32_t seed = 12345) {
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  std::vector<Cell> candidates, goals;
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (reach(x, y) && pb.nodes(x, y) == Node::Free) candidates.push_back({x, y});
      if (pb.nodes(x, y) == Node::Goal) goals.push_back({x, y});
    }
  }
  if (candidates.empty()) {
    ADD_FAILURE() << name << ": no free cell reaches a goal";
    return 0;
  }
  // Goal lookup for the end-point check: nearest goal by brute force over the goal list.
  auto goalDistance = [&](GridPoint p) {
    double best = std::numeric_limits<double>::infinity();
    for (Cell g : goals) best = std::min(best, std::hypot(p.x - g.x, p.y - g.y));
    return best;
  };
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  std::uniform_real_distribution<double> jitter(-0.45, 0.45);
  const StreamlineOptions options;
  int reached = 0;
  long points = 0;
  for (int i = 0; i < n; ++i) {
    const Cell c = candidates[pick(rng)];
    const GridPoint s{c.x + jitter(rng), c.y + jitter(rng)};
    const StreamlineResult r = traceStreamline(pb, f, s, options);
    points += static_cast<long>(r.points.size());
    const long bad = firstBadSegment(pb, r.points);
    if (bad >= 0) {
      ADD_FAILURE() << name << " start (" << s.x << ", " << s.y << "): segment " << bad
                    << " touches a blocked cell or cuts a corner";
      continue;
    }
    if (!r.reached()) {
      if (r.reason.empty()) ADD_FAILURE() << name << ": unreached path without a reason";
      continue;
    }
    ++reached;
    EXPECT_LE(goalDistance(r.points.back()), options.goal_radius + 1e-12)
        << name << " start (" << s.x << ", " << s.y << ")";
  }
  std::printf("%s: %d/%d reached, %ld points\n", name.c_str(), reached, n, points);
  return reached;
}

}  // namespace hbvp::testing
