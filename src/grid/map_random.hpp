#pragma once
// Shared pieces of the seeded map generators (random_environment.cpp, map_families.cpp).
#include <cstdint>
#include <vector>

#include "hbvp/grid.hpp"
#include "hbvp/occupancy_map.hpp"

namespace hbvp::detail {

/// SplitMix64: tiny, fast and fully specified, so maps are identical across standard
/// libraries (std::uniform_int_distribution is not).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [lo, hi] (the modulo bias is negligible for map-sized ranges).
  int uniform(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  /// Uniform in [0, 1), 53 bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// The cells of the largest 4-connected free region (empty when no cell is free).
std::vector<Cell> largestFreeRegion(const Grid<Occupancy>& cells);

/// Random rectangles of `min_side`..`max_side` cells a side, each at a uniform position in the
/// columns [x_begin, x_end) and rows [y_begin, y_end) and clipped to them, until `target` free
/// cells have become obstacles (or 64 (target + 1) rectangles were drawn).
void scatterBlocks(Grid<Occupancy>& cells, SplitMix64& rng, std::int64_t target, int min_side,
                   int max_side, int x_begin, int x_end, int y_begin, int y_end);

/// Sets `map.goals` to one cell drawn uniformly from the largest free region, so that most of
/// the free space is reachable. Throws InputError when no cell is free.
void placeGoal(OccupancyMap& map, SplitMix64& rng, const char* generator);

}  // namespace hbvp::detail
