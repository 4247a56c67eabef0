#pragma once
// Vocabulary types for positions. Three distinct coordinate kinds, never mixed implicitly:
//  - Cell:      an integer grid cell (x = column, y = row of the map as stored in its file,
//               0-based, row 0 = the file's first row). Units: cells.
//  - GridPoint: a continuous position in cell units; integer values are cell centres, so
//               cell (x, y) covers [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]. Units: cells.
//  - Point:     a metric world position (ROS convention, y up). Units: metres.
#include <cmath>
#include <compare>
#include <cstdint>

namespace hbvp {

struct Cell {
  int x = 0;  // column, cells
  int y = 0;  // row from the top of the file, cells
  friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
};

/// A rectangle of cells: `origin` is its top-left cell (smallest x and y). Units: cells.
struct CellBox {
  Cell origin;
  int width = 0;   // cells
  int height = 0;  // cells
  friend constexpr bool operator==(const CellBox&, const CellBox&) = default;
};

struct GridPoint {
  double x = 0.0;  // cells
  double y = 0.0;  // cells
  friend constexpr bool operator==(const GridPoint&, const GridPoint&) = default;
};

inline GridPoint centre(Cell c) {
  return {static_cast<double>(c.x), static_cast<double>(c.y)};
}
/// The cell whose square contains p (cell centres are at integer coordinates).
inline Cell cellOf(GridPoint p) {
  return {static_cast<int>(std::floor(p.x + 0.5)), static_cast<int>(std::floor(p.y + 0.5))};
}

struct Point {
  double x = 0.0;  // metres
  double y = 0.0;  // metres
  friend constexpr bool operator==(const Point&, const Point&) = default;
};

/// A planar pose: position in metres, heading in radians (counter-clockwise from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// A plain 2-vector without units of its own (directions, gradients).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend constexpr bool operator==(const Vec2&, const Vec2&) = default;
};

inline double norm(Vec2 v) {
  return std::hypot(v.x, v.y);
}

}  // namespace hbvp
