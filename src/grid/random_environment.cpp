#include <algorithm>
#include <string>
#include <vector>

#include "grid/map_random.hpp"
#include "hbvp/environment.hpp"
#include "hbvp/error.hpp"

namespace hbvp {

void EnvironmentOptions::validate() const {
  auto bad = [](const std::string& field, const std::string& value, const std::string& rule) {
    throw InputError("environment." + field + " = " + value + ": " + rule);
  };
  if (width < 3 || height < 3 || static_cast<std::int64_t>(width) * height > kMaxCells) {
    bad("width x height", std::to_string(width) + "x" + std::to_string(height),
        "each side must be >= 3 and the map at most " + std::to_string(kMaxCells) + " cells");
  }
  if (!(obstacle_fraction >= 0.0 && obstacle_fraction <= 0.6)) {
    bad("obstacle_fraction", std::to_string(obstacle_fraction), "must lie in [0, 0.6]");
  }
  if (min_block < 1) bad("min_block", std::to_string(min_block), "must be >= 1");
  if (max_block != 0 && max_block < min_block) {
    bad("max_block", std::to_string(max_block), "must be 0 or >= min_block");
  }
}

OccupancyMap randomEnvironment(const EnvironmentOptions& o) {
  o.validate();
  detail::SplitMix64 rng(o.seed);
  OccupancyMap map;
  map.cells = Grid<Occupancy>(o.width, o.height, Occupancy::Free);
  const int max_block = o.max_block ? o.max_block : std::max(3, std::min(o.width, o.height) / 12);
  const int lo = std::min(o.min_block, max_block);
  const auto target = static_cast<std::int64_t>(o.obstacle_fraction * o.width * o.height);
  detail::scatterBlocks(map.cells, rng, target, lo, max_block, 0, o.width, 0, o.height);
  detail::placeGoal(map, rng, "environment");
  return map;
}

}  // namespace hbvp
