// nav2's inflation layer on a map's costs (hbvp/costs.hpp), from the distance to obstacles.
#include <algorithm>
#include <cmath>
#include <string>

#include "hbvp/costs.hpp"
#include "hbvp/error.hpp"
#include "hbvp/path.hpp"
#include "hbvp/problem.hpp"
#include "util/format.hpp"

namespace hbvp {

void InflationOptions::validate() const {
  auto check = [](const char* name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw InputError(std::string("inflation.") + name + " = " + detail::formatNumber(v) +
                       ": must be a finite number >= 0");
    }
  };
  check("inflation_radius", inflation_radius);
  check("cost_scaling_factor", cost_scaling_factor);
  check("inscribed_radius", inscribed_radius);
}

void inflate(OccupancyMap& map, const InflationOptions& o) {
  o.validate();
  if (o.inflation_radius <= 0.0 && o.inscribed_radius <= 0.0) return;
  // Distances in cells from every cell centre to the nearest obstacle cell centre (the edge of
  // the map counts as one, as for the planner).
  Problem p;
  p.nodes = Grid<Node>(map.width(), map.height(), Node::Free);
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    if (map.cells.values()[i] == Occupancy::Obstacle) p.nodes.values()[i] = Node::Obstacle;
  }
  const Grid<double> d = clearanceMap(p);
  const double unit = map.geometry ? map.geometry->resolution : 1.0;  // metres per cell
  Grid<std::uint8_t> layer(map.width(), map.height(), 0);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (map.cells.values()[i] == Occupancy::Obstacle) continue;
    const double dist = d.values()[i] * unit;
    if (dist <= o.inscribed_radius) {
      layer.values()[i] = kCostInscribed;
    } else if (dist <= o.inflation_radius) {
      const double c = 252.0 * std::exp(-o.cost_scaling_factor * (dist - o.inscribed_radius));
      layer.values()[i] = static_cast<std::uint8_t>(std::lround(std::min(c, 252.0)));
    }
  }
  layCosts(map, layer);
}

}  // namespace hbvp
