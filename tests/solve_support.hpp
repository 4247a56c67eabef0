#pragma once
// Test and bench support for the linear solvers: a seeded random-obstacle map generator and a
// minimal Moving AI .map parser (so these tests do not depend on hbvp::io). Header-only.
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"

namespace hbvp::testing {

/// w x h map with square obstacle blocks of side 1..max_block dropped at seeded random places
/// until `density` of the cells are blocked; one goal cell at the centre (kept free).
inline OccupancyMap randomBlockMap(int w, int h, double density, int max_block,
                                   std::uint64_t seed) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  std::mt19937_64 rng(seed);
  const auto target = static_cast<std::int64_t>(density * w * h);
  std::int64_t blocked = 0;
  while (blocked < target) {
    const int side = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(max_block));
    const int x0 = static_cast<int>(rng() % static_cast<std::uint64_t>(w));
    const int y0 = static_cast<int>(rng() % static_cast<std::uint64_t>(h));
    for (int y = y0; y < y0 + side && y < h; ++y) {
      for (int x = x0; x < x0 + side && x < w; ++x) {
        if (m.cells(x, y) == Occupancy::Free) ++blocked;
        m.cells(x, y) = Occupancy::Obstacle;
      }
    }
  }
  const Cell goal{w / 2, h / 2};
  m.cells[goal] = Occupancy::Free;
  m.goals.push_back(goal);
  return m;
}

/// randomBlockMap's map inside obstacle margins of random width on each row (some rows fully
/// blocked), as building and mine maps have: the sweeps skip the rows' fixed ends
/// (q_level.hpp, ColumnSpan). The goal stays free.
inline OccupancyMap marginMap(int w, int h, std::uint64_t seed) {
  OccupancyMap m = randomBlockMap(w, h, 0.1, 2, seed);
  std::mt19937_64 rng(seed + 1);
  for (int y = 0; y < h; ++y) {
    const bool blocked = rng() % 7 == 0;
    const int left = blocked ? w : static_cast<int>(rng() % static_cast<std::uint64_t>(w / 2 + 1));
    const int right = static_cast<int>(rng() % static_cast<std::uint64_t>(w / 2 + 1));
    for (int x = 0; x < w; ++x) {
      if (x < left || x >= w - right) m.cells(x, y) = Occupancy::Obstacle;
    }
  }
  m.cells[m.goals.front()] = Occupancy::Free;
  return m;
}

/// Problem of a map with its own goals and the given perturbation.
inline Problem problemOf(const OccupancyMap& m, double eps = 0.0, Vec2 dir = {1.0, 0.0}) {
  ProblemOptions o;
  o.perturbation.epsilon = eps;
  o.perturbation.direction = dir;
  return makeProblem(m, {}, o);
}

/// The free cell nearest to (x, y) in scan order from there (for placing goals on real maps).
inline Cell firstFreeFrom(const OccupancyMap& m, int x, int y) {
  for (int k = 0; k < m.width() * m.height(); ++k) {
    const int i = (y * m.width() + x + k) % (m.width() * m.height());
    const Cell c{i % m.width(), i / m.width()};
    if (m.cells[c] == Occupancy::Free) return c;
  }
  throw std::runtime_error("map has no free cell");
}

/// The sub-map [x0, x0 + w) x [y0, y0 + h) of m (no goals).
inline OccupancyMap crop(const OccupancyMap& m, int x0, int y0, int w, int h) {
  OccupancyMap c;
  c.cells = Grid<Occupancy>(w, h, Occupancy::Obstacle);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) c.cells(x, y) = m.at({x0 + x, y0 + y});
  return c;
}

}  // namespace hbvp::testing
