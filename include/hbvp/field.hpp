#pragma once
// A solved potential field. Stored as l = ln q with q = 1 - p, because q spans hundreds or
// thousands of decades on large maps (a 1-cell corridor shrinks q by ~0.27 per cell) while
// ln q stays well scaled everywhere.
#include <cmath>
#include <limits>

#include "hbvp/grid.hpp"

namespace hbvp {

struct Field {
  /// ln q: 0.0 at goal cells, -inf at obstacles and at cells cut off from every goal.
  Grid<double> log_q;

  int width() const { return log_q.width(); }
  int height() const { return log_q.height(); }
  /// The paper's potential p = 1 - q (rounds to 1.0 where q < 1e-16).
  double potential(int x, int y) const { return -std::expm1(log_q(x, y)); }
  Grid<double> potentialGrid() const {
    Grid<double> p(width(), height());
    for (std::size_t i = 0; i < p.size(); ++i) p.values()[i] = -std::expm1(log_q.values()[i]);
    return p;
  }
  /// From a q grid (q <= 0 maps to -inf).
  static Field fromQ(const Grid<double>& q) {
    Field f{Grid<double>(q.width(), q.height())};
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double v = q.values()[i];
      f.log_q.values()[i] = v > 0.0 ? std::log(v) : -std::numeric_limits<double>::infinity();
    }
    return f;
  }
};

}  // namespace hbvp
