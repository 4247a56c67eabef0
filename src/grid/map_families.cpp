// The map families of hbvp/map_families.hpp.
#include "hbvp/map_families.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "grid/map_random.hpp"
#include "hbvp/error.hpp"
#include "util/format.hpp"

namespace hbvp {
namespace {

[[noreturn]] void bad(const char* family, const std::string& field, const std::string& value,
                      const std::string& rule) {
  throw InputError(std::string(family) + "." + field + " = " + value + ": " + rule);
}

void requireSize(const char* family, int width, int height, int min_side) {
  if (width < min_side || height < min_side ||
      static_cast<std::int64_t>(width) * height > kMaxCells) {
    bad(family, "width x height", std::to_string(width) + "x" + std::to_string(height),
        "each side must be >= " + std::to_string(min_side) + " and the map at most " +
            std::to_string(kMaxCells) + " cells");
  }
}

void requireUnit(const char* family, const char* field, double v, double hi) {
  if (!(v >= 0.0 && v <= hi)) {
    bad(family, field, detail::formatNumber(v),
        "must lie in [0, " + detail::formatNumber(hi) + "]");
  }
}

void requireAtLeast(const char* family, const char* field, int v, int lo) {
  if (v < lo) bad(family, field, std::to_string(v), "must be >= " + std::to_string(lo));
}

OccupancyMap filled(int width, int height, Occupancy o) {
  OccupancyMap map;
  map.cells = Grid<Occupancy>(width, height, o);
  return map;
}

void fillRect(Grid<Occupancy>& g, int x0, int y0, int x1, int y1, Occupancy o) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, g.width() - 1), y1 = std::min(y1, g.height() - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g(x, y) = o;
  }
}

// Square blocks of `side` cells behind walls `wall` cells thick (1 unless said), block (i, j)
// with its top-left cell at (wall + i pitch, wall + j pitch): the corridors of a maze, the rooms
// of a floor plan. What the lattice leaves at the right and bottom edges stays wall.
struct Lattice {
  int side, wall, pitch, nx, ny;
  Lattice(int side_cells, int width, int height, int wall_cells = 1)
      : side(side_cells),
        wall(wall_cells),
        pitch(side_cells + wall_cells),
        nx((width - wall_cells) / pitch),
        ny((height - wall_cells) / pitch) {}
  // Block (i, j): its first cell, after the wall before it.
  int origin(int i) const { return wall + i * pitch; }
  void carve(Grid<Occupancy>& g, int i, int j) const {
    fillRect(g, origin(i), origin(j), origin(i) + side - 1, origin(j) + side - 1, Occupancy::Free);
  }
};

// Union-find over `n` items, for the rooms' spanning tree.
struct Forest {
  std::vector<int> parent;
  explicit Forest(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int root(int i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      i = parent[static_cast<std::size_t>(i)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    }
    return i;
  }
  bool join(int a, int b) {
    a = root(a), b = root(b);
    if (a == b) return false;
    parent[static_cast<std::size_t>(a)] = b;
    return true;
  }
};

template <class T>
void shuffle(std::vector<T>& v, detail::SplitMix64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    std::swap(v[i - 1], v[rng.next() % i]);
  }
}

}  // namespace

void CaveOptions::validate() const {
  requireSize("cave", width, height, 3);
  requireUnit("cave", "fill", fill, 1.0);
  if (steps < 0 || steps > 100) bad("cave", "steps", std::to_string(steps), "must lie in [0, 100]");
}

OccupancyMap generateCave(const CaveOptions& o) {
  o.validate();
  detail::SplitMix64 rng(o.seed);
  const int w = o.width, h = o.height;
  // Rock counts on a grid with a 1-cell rock border, so the 3 x 3 sums need no bounds checks.
  const int pw = w + 2;
  std::vector<std::uint8_t> rock(static_cast<std::size_t>(pw) * (h + 2), 1), next = rock;
  for (int y = 1; y <= h; ++y) {
    for (int x = 1; x <= w; ++x) rock[static_cast<std::size_t>(y) * pw + x] = rng.unit() < o.fill;
  }
  for (int s = 0; s < o.steps; ++s) {
    for (int y = 1; y <= h; ++y) {
      for (int x = 1; x <= w; ++x) {
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          const std::uint8_t* row = &rock[static_cast<std::size_t>(y + dy) * pw + x];
          n += row[-1] + row[0] + row[1];
        }
        next[static_cast<std::size_t>(y) * pw + x] = n >= 5;
      }
    }
    rock.swap(next);
  }
  OccupancyMap map = filled(w, h, Occupancy::Free);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (rock[static_cast<std::size_t>(y + 1) * pw + x + 1]) map.cells(x, y) = Occupancy::Obstacle;
    }
  }
  detail::placeGoal(map, rng, "cave");
  return map;
}

void ClutterOptions::validate() const {
  requireSize("clutter", width, height, 3);
  requireUnit("clutter", "density", density, 0.9);
}

OccupancyMap generateClutter(const ClutterOptions& o) {
  o.validate();
  detail::SplitMix64 rng(o.seed);
  OccupancyMap map = filled(o.width, o.height, Occupancy::Free);
  for (Occupancy& c : map.cells.values()) {
    if (rng.unit() < o.density) c = Occupancy::Obstacle;
  }
  detail::placeGoal(map, rng, "clutter");
  return map;
}

void MazeOptions::validate() const {
  requireAtLeast("maze", "corridor", corridor, 1);
  requireSize("maze", width, height, corridor + 2);
}

OccupancyMap generateMaze(const MazeOptions& o) {
  o.validate();
  detail::SplitMix64 rng(o.seed);
  const Lattice lattice(o.corridor, o.width, o.height);
  const int c = o.corridor, pitch = lattice.pitch, nx = lattice.nx, ny = lattice.ny;
  OccupancyMap map = filled(o.width, o.height, Occupancy::Obstacle);
  auto carveNode = [&](int i, int j) { lattice.carve(map.cells, i, j); };
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(nx) * ny, 0);
  std::vector<std::pair<int, int>> stack{{rng.uniform(0, nx - 1), rng.uniform(0, ny - 1)}};
  visited[static_cast<std::size_t>(stack[0].second) * nx + stack[0].first] = 1;
  carveNode(stack[0].first, stack[0].second);
  constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    int options[4], n = 0;
    for (int d = 0; d < 4; ++d) {
      const int a = i + kDx[d], b = j + kDy[d];
      if (a >= 0 && b >= 0 && a < nx && b < ny && !visited[static_cast<std::size_t>(b) * nx + a]) {
        options[n++] = d;
      }
    }
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.next() % static_cast<std::uint64_t>(n)];
    const int a = i + kDx[d], b = j + kDy[d];
    visited[static_cast<std::size_t>(b) * nx + a] = 1;
    carveNode(a, b);
    // The wall between the two blocks: one column (or row) of c cells.
    const int lo_i = std::min(i, a), lo_j = std::min(j, b);
    if (kDx[d] != 0) {
      const int x = (lo_i + 1) * pitch;
      fillRect(map.cells, x, 1 + j * pitch, x, j * pitch + c, Occupancy::Free);
    } else {
      const int y = (lo_j + 1) * pitch;
      fillRect(map.cells, 1 + i * pitch, y, i * pitch + c, y, Occupancy::Free);
    }
    stack.emplace_back(a, b);
  }
  detail::placeGoal(map, rng, "maze");
  return map;
}

void RoomsOptions::validate() const {
  requireAtLeast("rooms", "room", room, 2);
  requireAtLeast("rooms", "wall", wall, 1);
  requireSize("rooms", width, height, room + 2 * wall);
  requireUnit("rooms", "extra_doors", extra_doors, 1.0);
}

OccupancyMap generateRooms(const RoomsOptions& o) {
  o.validate();
  detail::SplitMix64 rng(o.seed);
  const Lattice lattice(o.room, o.width, o.height, o.wall);
  const int s = o.room, t = o.wall, pitch = lattice.pitch, nx = lattice.nx, ny = lattice.ny;
  OccupancyMap map = filled(o.width, o.height, Occupancy::Obstacle);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) lattice.carve(map.cells, i, j);
  }
  // Walls between neighbouring rooms: (room, +x) and (room, +y).
  struct Wall {
    int i, j;
    bool vertical;  // between (i, j) and (i + 1, j)
  };
  std::vector<Wall> walls;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (i + 1 < nx) walls.push_back({i, j, true});
      if (j + 1 < ny) walls.push_back({i, j, false});
    }
  }
  shuffle(walls, rng);
  Forest rooms(nx * ny);
  for (const Wall& wall : walls) {
    const int a = wall.j * nx + wall.i, b = wall.vertical ? a + 1 : a + nx;
    const bool tree = rooms.join(a, b);
    if (!tree && !(rng.unit() < o.extra_doors)) continue;
    // The door: a tunnel 1 cell wide through the wall's t cells.
    const int offset = rng.uniform(0, s - 1);
    if (wall.vertical) {
      const int x = (wall.i + 1) * pitch, y = lattice.origin(wall.j) + offset;
      fillRect(map.cells, x, y, x + t - 1, y, Occupancy::Free);
    } else {
      const int x = lattice.origin(wall.i) + offset, y = (wall.j + 1) * pitch;
      fillRect(map.cells, x, y, x, y + t - 1, Occupancy::Free);
    }
  }
  detail::placeGoal(map, rng, "rooms");
  return map;
}

void WarehouseOptions::validate() const {
  requireSize("warehouse", width, height, 3);
  requireAtLeast("warehouse", "rack_depth", rack_depth, 1);
  requireAtLeast("warehouse", "rack_length", rack_length, 1);
  requireAtLeast("warehouse", "aisle", aisle, 1);
  requireUnit("warehouse", "pallet_fraction", pallet_fraction, 0.3);
}

OccupancyMap generateWarehouse(const WarehouseOptions& o) {
  o.validate();
  detail::SplitMix64 rng(o.seed);
  const int w = o.width, h = o.height;
  OccupancyMap map = filled(w, h, Occupancy::Obstacle);
  fillRect(map.cells, 1, 1, w - 2, h - 2, Occupancy::Free);
  // Racks fill the floor right of a staging area a quarter of the width wide; rows run along
  // x with `aisle` cells between them and a cross aisle after every rack.
  const int x_begin = 1 + std::max(o.aisle, (w - 2) / 4), x_end = w - 1 - o.aisle;
  for (int y = 1 + o.aisle; y + o.rack_depth <= h - 1 - o.aisle; y += o.rack_depth + o.aisle) {
    for (int x = x_begin; x + o.rack_length <= x_end; x += o.rack_length + o.aisle) {
      fillRect(map.cells, x, y, x + o.rack_length - 1, y + o.rack_depth - 1, Occupancy::Obstacle);
    }
  }
  // Pallets on the floor that is still free.
  std::int64_t floor = 0;
  for (const Occupancy c : map.cells.values()) floor += c == Occupancy::Free;
  const auto target = static_cast<std::int64_t>(o.pallet_fraction * static_cast<double>(floor));
  detail::scatterBlocks(map.cells, rng, target, 1, 3, 1, w - 1, 1, h - 1);
  detail::placeGoal(map, rng, "warehouse");
  return map;
}

}  // namespace hbvp
