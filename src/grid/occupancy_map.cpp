#include "hbvp/occupancy_map.hpp"

#include <cmath>

namespace hbvp {

MapCounts countCells(const OccupancyMap& map) {
  MapCounts n;
  for (Occupancy o : map.cells.values()) {
    switch (o) {
      case Occupancy::Free:
        ++n.free;
        break;
      case Occupancy::Obstacle:
        ++n.obstacle;
        break;
      case Occupancy::Unknown:
        ++n.unknown;
        break;
    }
  }
  // Goals are Free cells; duplicates in the list are counted once.
  Grid<std::uint8_t> seen(map.width(), map.height(), 0);
  for (Cell c : map.goals) {
    if (!map.cells.contains(c) || seen[c]) continue;
    seen[c] = 1;
    if (map.cells[c] == Occupancy::Free) {
      --n.free;
      ++n.goal;
    }
  }
  return n;
}

Point toWorld(const MapGeometry& g, int map_height, GridPoint p) {
  // Local frame: x right, y up, (0, 0) at the lower-left corner of the map.
  const double lx = (p.x + 0.5) * g.resolution;
  const double ly = (static_cast<double>(map_height) - 0.5 - p.y) * g.resolution;
  const double c = std::cos(g.origin.yaw), s = std::sin(g.origin.yaw);
  return {g.origin.x + c * lx - s * ly, g.origin.y + s * lx + c * ly};
}

GridPoint toGrid(const MapGeometry& g, int map_height, Point p) {
  const double dx = p.x - g.origin.x, dy = p.y - g.origin.y;
  const double c = std::cos(g.origin.yaw), s = std::sin(g.origin.yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return {lx / g.resolution - 0.5, static_cast<double>(map_height) - 0.5 - ly / g.resolution};
}

}  // namespace hbvp
