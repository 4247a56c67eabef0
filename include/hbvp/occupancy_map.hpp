#pragma once
// The map model: a rectangular occupancy grid of any width x height, optional goal cells and
// optional metric geometry (ROS map_server convention).
#include <cstdint>
#include <optional>
#include <vector>

#include "hbvp/geometry.hpp"
#include "hbvp/grid.hpp"

namespace hbvp {

enum class Occupancy : std::uint8_t { Free = 0, Obstacle = 1, Unknown = 2 };

/// Metric geometry of a map, as in a ROS map_server YAML.
struct MapGeometry {
  double resolution = 1.0;  // metres per cell
  Pose2 origin;             // pose of the lower-left pixel's corner, metres / radians
};

struct OccupancyMap {
  Grid<Occupancy> cells;
  /// Goal cells declared by the map itself (e.g. goal pixels). Goal cells are Free in `cells`.
  std::vector<Cell> goals;
  std::optional<MapGeometry> geometry;
  /// Traversal cost of each cell, nav2's 0 (free) to 252 (hbvp/costs.hpp); empty: none. Only
  /// free cells' costs count.
  Grid<std::uint8_t> costs;

  int width() const { return cells.width(); }
  int height() const { return cells.height(); }
  /// Occupancy of c; everything outside the map counts as an obstacle.
  Occupancy at(Cell c) const { return cells.contains(c) ? cells[c] : Occupancy::Obstacle; }
};

/// Cell counts. They partition the map: free + obstacle + unknown + goal = width * height
/// (goal cells are not counted as free).
struct MapCounts {
  std::int64_t free = 0;
  std::int64_t obstacle = 0;
  std::int64_t unknown = 0;
  std::int64_t goal = 0;
};
MapCounts countCells(const OccupancyMap& map);

/// Cell-unit position -> world metres. Rows flip: row 0 is the top of the map, while the
/// origin is the lower-left corner of the lower-left pixel.
Point toWorld(const MapGeometry& g, int map_height, GridPoint p);
/// World metres -> cell-unit position (inverse of toWorld).
GridPoint toGrid(const MapGeometry& g, int map_height, Point p);

}  // namespace hbvp
