#pragma once
// Seeded generator of paper-like test environments (Section IV: "environments with arbitrary
// obstacles and goal configurations"): square maps with random rectangular blocks and a goal.
#include <cstdint>

#include "hbvp/occupancy_map.hpp"

namespace hbvp {

struct EnvironmentOptions {
  int width = 257;                 // cells
  int height = 257;                // cells
  std::uint64_t seed = 1;          // same seed, same map, on every platform
  double obstacle_fraction = 0.2;  // target fraction of cells covered by blocks, [0, 0.6]
  int min_block = 2;               // block side range, cells
  int max_block = 0;               // 0: max(3, min(width, height) / 12)
  void validate() const;           // throws InputError naming field, value and rule
};

/// Random blocks until `obstacle_fraction` is covered; one goal cell, chosen uniformly among
/// the cells of the largest 4-connected free region (so most of the map is reachable).
OccupancyMap randomEnvironment(const EnvironmentOptions& options);

}  // namespace hbvp
