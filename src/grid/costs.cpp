#include "hbvp/costs.hpp"

#include <algorithm>
#include <string>

#include "hbvp/error.hpp"

namespace hbvp {

void layCosts(OccupancyMap& map, const Grid<std::uint8_t>& costs) {
  if (costs.width() != map.width() || costs.height() != map.height()) {
    throw InputError("cost layer: " + std::to_string(costs.width()) + "x" +
                     std::to_string(costs.height()) + " for a " + std::to_string(map.width()) +
                     "x" + std::to_string(map.height()) + " map");
  }
  if (map.costs.empty()) map.costs = Grid<std::uint8_t>(map.width(), map.height(), 0);
  for (std::size_t i = 0; i < costs.size(); ++i) {
    const std::uint8_t c = costs.values()[i];
    Occupancy& cell = map.cells.values()[i];
    if (c == kCostLethal || c == kCostInscribed) {
      cell = Occupancy::Obstacle;
    } else if (c == kCostUnknown) {
      if (cell != Occupancy::Obstacle) cell = Occupancy::Unknown;
    } else {
      map.costs.values()[i] = std::max(map.costs.values()[i], c);
    }
  }
  // Goals on cells the layer blocked are no goals.
  std::erase_if(map.goals, [&](Cell g) { return map.cells[g] != Occupancy::Free; });
}

OccupancyMap costmapToMap(const Grid<std::uint8_t>& costs) {
  OccupancyMap map;
  map.cells = Grid<Occupancy>(costs.width(), costs.height(), Occupancy::Free);
  layCosts(map, costs);
  return map;
}

}  // namespace hbvp
