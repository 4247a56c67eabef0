// The shared pieces of the seeded map generators (map_random.hpp).
#include "grid/map_random.hpp"

#include <algorithm>
#include <string>

#include "hbvp/error.hpp"

namespace hbvp {
namespace detail {

std::vector<Cell> largestFreeRegion(const Grid<Occupancy>& cells) {
  Grid<std::uint8_t> seen(cells.width(), cells.height(), 0);
  std::vector<Cell> best, current, stack;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells.values()[i] != Occupancy::Free || seen.values()[i] != 0) continue;
    current.clear();
    stack.assign(1, cells.cellAt(i));
    seen.values()[i] = 1;
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      current.push_back(c);
      const Cell nbs[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
      for (Cell n : nbs) {
        if (!cells.contains(n) || seen[n] != 0 || cells[n] != Occupancy::Free) continue;
        seen[n] = 1;
        stack.push_back(n);
      }
    }
    if (current.size() > best.size()) best.swap(current);
  }
  return best;
}

void scatterBlocks(Grid<Occupancy>& cells, SplitMix64& rng, std::int64_t target, int min_side,
                   int max_side, int x_begin, int x_end, int y_begin, int y_end) {
  std::int64_t covered = 0;
  // Bounded: each block adds at least one cell with positive probability; cap the attempts.
  for (std::int64_t attempt = 0; covered < target && attempt < 64 * (target + 1); ++attempt) {
    const int bw = rng.uniform(min_side, max_side), bh = rng.uniform(min_side, max_side);
    const int x0 = rng.uniform(x_begin, x_end - 1), y0 = rng.uniform(y_begin, y_end - 1);
    for (int y = y0; y < std::min(y_end, y0 + bh); ++y) {
      for (int x = x0; x < std::min(x_end, x0 + bw); ++x) {
        if (cells(x, y) == Occupancy::Free) {
          cells(x, y) = Occupancy::Obstacle;
          ++covered;
        }
      }
    }
  }
}

void placeGoal(OccupancyMap& map, SplitMix64& rng, const char* generator) {
  const std::vector<Cell> region = largestFreeRegion(map.cells);
  if (region.empty()) throw InputError(std::string(generator) + ": no free cell left for the goal");
  map.goals.assign(1, region[rng.next() % region.size()]);
}

}  // namespace detail

}  // namespace hbvp
