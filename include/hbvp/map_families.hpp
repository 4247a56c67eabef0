#pragma once
// Seeded generators of the map families that the solver is tuned and benchmarked on, beyond
// the paper-like random blocks of environment.hpp: cellular-automaton caves, single-cell
// clutter, perfect mazes of a given corridor width, rooms joined by one-cell doors, and open
// warehouses of racks and pallets. Same seed, same map, on every platform. Each map has one
// goal, drawn uniformly from its largest 4-connected free region.
#include <cstdint>

#include "hbvp/occupancy_map.hpp"

namespace hbvp {

/// Caves: each cell starts as rock with probability `fill`, then `steps` rounds of the
/// 5-of-9 rule (a cell becomes rock when at least 5 of the 9 cells of its 3 x 3 block are
/// rock, outside the map counting as rock; free otherwise).
struct CaveOptions {
  int width = 1025;   // cells
  int height = 1025;  // cells
  std::uint64_t seed = 1;
  double fill = 0.45;     // initial rock probability, [0, 1]
  int steps = 5;          // smoothing rounds, [0, 100]
  void validate() const;  // throws InputError naming field, value and rule
};
OccupancyMap generateCave(const CaveOptions& options);

/// Clutter: each cell an obstacle on its own with probability `density`.
struct ClutterOptions {
  int width = 1025;   // cells
  int height = 1025;  // cells
  std::uint64_t seed = 1;
  double density = 0.2;  // obstacle probability per cell, [0, 0.9]
  void validate() const;
};
OccupancyMap generateClutter(const ClutterOptions& options);

/// A perfect maze (exactly one route between any two of its cells; recursive backtracker):
/// corridors `corridor` cells wide between walls 1 cell thick, on a lattice of pitch
/// corridor + 1 from the top-left corner; what the lattice leaves at the right and bottom
/// edges is wall.
struct MazeOptions {
  int width = 1025;   // cells
  int height = 1025;  // cells
  std::uint64_t seed = 1;
  int corridor = 1;  // corridor width, cells, >= 1
  void validate() const;
};
OccupancyMap generateMaze(const MazeOptions& options);

/// Rooms of `room` x `room` cells behind walls `wall` cells thick, each wall between two
/// neighbouring rooms holding a door 1 cell wide (a tunnel through a thicker wall): on a random
/// spanning tree of the rooms (all rooms are joined), and on each other wall with probability
/// `extra_doors` (loops).
struct RoomsOptions {
  int width = 1025;   // cells
  int height = 1025;  // cells
  std::uint64_t seed = 1;
  int room = 30;             // room side, cells, >= 2
  double extra_doors = 0.3;  // probability of a door in a wall off the tree, [0, 1]
  int wall = 1;              // wall thickness, cells, >= 1 (buildings' walls: 2-3 cells of 5 cm)
  void validate() const;
};
OccupancyMap generateRooms(const RoomsOptions& options);

/// An open warehouse: an outer wall; right of a staging area a quarter of the width wide,
/// racks in rows (`rack_depth` cells deep, `rack_length` long, cross aisles between them)
/// with `aisle` cells between rows; and pallets,
/// small boxes of 1-3 cells a side scattered over the aisles and the open floor, covering
/// about `pallet_fraction` of it.
struct WarehouseOptions {
  int width = 1025;   // cells
  int height = 1025;  // cells
  std::uint64_t seed = 1;
  int rack_depth = 2;             // cells, >= 1
  int rack_length = 24;           // cells, >= 1
  int aisle = 6;                  // cells between rack rows, >= 1
  double pallet_fraction = 0.03;  // of the floor, [0, 0.3]
  void validate() const;
};
OccupancyMap generateWarehouse(const WarehouseOptions& options);

}  // namespace hbvp
