#pragma once
// Traversal costs in nav2's terms (costmap_2d): a cell's cost is 0 (free) to 252, 253 means
// inscribed (a robot centred there collides), 254 lethal, 255 unknown. The BVP takes them as
// absorption (Problem::costs, ProblemOptions::cost_weight): a costly cell lowers q by a factor
// 1 / (1 + sigma), which keeps the discrete maximum principle, so the field still has no local
// minima (docs/costs.md).
#include <cstdint>

#include "hbvp/grid.hpp"
#include "hbvp/occupancy_map.hpp"

namespace hbvp {

inline constexpr std::uint8_t kMaxCost = 252;        // the dearest traversable cost
inline constexpr std::uint8_t kCostInscribed = 253;  // an obstacle for the robot's centre
inline constexpr std::uint8_t kCostLethal = 254;     // an obstacle
inline constexpr std::uint8_t kCostUnknown = 255;    // an unknown cell
inline constexpr double kMaxCostWeight = 10.0;       // the largest W (ProblemOptions)

/// Lays a cost layer of the map's size over it: 253 and 254 make obstacles, 255 unknown cells,
/// 0-252 the cells' costs (the map's own obstacles stay; the higher of two layers' costs
/// counts). Throws InputError when the sizes differ.
void layCosts(OccupancyMap& map, const Grid<std::uint8_t>& costs);

/// A map whose cells come from a costmap's values alone (as layCosts on a free map).
OccupancyMap costmapToMap(const Grid<std::uint8_t>& costs);

/// nav2's inflation layer. Lengths in metres where the map has a resolution, else in cells.
struct InflationOptions {
  double inflation_radius = 0.0;     // cost spreads this far from obstacles; 0: no inflation
  double cost_scaling_factor = 3.0;  // F, per metre (or cell): how fast the cost falls
  double inscribed_radius = 0.0;     // r: cells this close to an obstacle get 253
  void validate() const;             // throws InputError naming field, value and rule
};

/// Adds the inflation layer to the map's costs: at distance d from the nearest obstacle cell
/// centre, 253 within the inscribed radius r (those cells become obstacles for the planner),
/// beyond it up to the inflation radius 252 exp(-F (d - r)); the higher of that and the
/// map's own cost counts.
void inflate(OccupancyMap& map, const InflationOptions& options);

}  // namespace hbvp
