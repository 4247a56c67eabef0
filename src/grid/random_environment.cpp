#include <algorithm>
#include <string>
#include <vector>

#include "hbvp/environment.hpp"
#include "hbvp/error.hpp"

namespace hbvp {
namespace {

// SplitMix64: tiny, fast and fully specified, so maps are identical across standard libraries
// (std::uniform_int_distribution is not).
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

 private:
  std::uint64_t state_;
};

// Labels 4-connected free regions; returns the cells of the largest.
std::vector<Cell> largestFreeRegion(const Grid<Occupancy>& cells) {
  Grid<int> label(cells.width(), cells.height(), -1);
  std::vector<Cell> best, current, stack;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells.values()[i] != Occupancy::Free || label.values()[i] >= 0) continue;
    current.clear();
    stack.assign(1, cells.cellAt(i));
    label.values()[i] = 1;
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      current.push_back(c);
      const Cell nbs[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
      for (Cell n : nbs) {
        if (!cells.contains(n) || label[n] >= 0 || cells[n] != Occupancy::Free) continue;
        label[n] = 1;
        stack.push_back(n);
      }
    }
    if (current.size() > best.size()) best.swap(current);
  }
  return best;
}

}  // namespace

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
  SplitMix64 rng(o.seed);
  OccupancyMap map;
  map.cells = Grid<Occupancy>(o.width, o.height, Occupancy::Free);
  const int max_block = o.max_block ? o.max_block : std::max(3, std::min(o.width, o.height) / 12);
  const int lo = std::min(o.min_block, max_block);
  const auto target = static_cast<std::int64_t>(o.obstacle_fraction * o.width * o.height);
  std::int64_t covered = 0;
  // Bounded: each block adds at least one cell with positive probability; cap the attempts.
  for (std::int64_t attempt = 0; covered < target && attempt < 64 * (target + 1); ++attempt) {
    const int bw = rng.uniform(lo, max_block), bh = rng.uniform(lo, max_block);
    const int x0 = rng.uniform(0, o.width - 1), y0 = rng.uniform(0, o.height - 1);
    for (int y = y0; y < std::min(o.height, y0 + bh); ++y) {
      for (int x = x0; x < std::min(o.width, x0 + bw); ++x) {
        if (map.cells(x, y) == Occupancy::Free) {
          map.cells(x, y) = Occupancy::Obstacle;
          ++covered;
        }
      }
    }
  }
  const std::vector<Cell> region = largestFreeRegion(map.cells);
  if (region.empty()) throw InputError("environment: no free cell left for the goal");
  map.goals.push_back(region[rng.next() % region.size()]);
  return map;
}

}  // namespace hbvp
