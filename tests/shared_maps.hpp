#pragma once
// The catalogue of third-party maps in ../shared/maps, loaded through hbvp::io, each with the
// goal convention the issues use: Moving AI maps take the goal of their scen file's longest
// row; epic PNGs their goal pixels (grey 255); ROS maps the free cell nearest the centre of
// the free cells' bounding box. Shared by tests and benchmarks.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "hbvp/io/map_reader.hpp"
#include "hbvp/occupancy_map.hpp"

namespace hbvp::testing {

enum class MapKind { MovingAi, Epic, Ros };

struct SharedMap {
  std::string name;  // short name, e.g. "maze512-1-0"
  std::string file;  // path relative to shared/maps
  MapKind kind;
};

inline std::string sharedMapPath(const std::string& relative) {
  return std::string(HBVP_SHARED_DIR) + "/maps/" + relative;
}

inline const std::vector<SharedMap>& sharedMaps() {
  static const std::vector<SharedMap> maps = {
      {"arena2", "movingai/arena2.map", MapKind::MovingAi},
      {"AR0500SR", "movingai/AR0500SR.map", MapKind::MovingAi},
      {"maze512-1-0", "movingai/maze512-1-0.map", MapKind::MovingAi},
      {"8room_000", "movingai/8room_000.map", MapKind::MovingAi},
      {"random512-10-0", "movingai/random512-10-0.map", MapKind::MovingAi},
      {"Berlin_0_512", "movingai/Berlin_0_512.map", MapKind::MovingAi},
      {"Milan_1_1024", "movingai/Milan_1_1024.map", MapKind::MovingAi},
      {"umass", "epic/umass.png", MapKind::Epic},
      {"c_space", "epic/c_space.png", MapKind::Epic},
      {"small_maze", "epic/small_maze.png", MapKind::Epic},
      {"large_maze", "epic/large_maze.png", MapKind::Epic},
      {"small_mine", "epic/small_mine.png", MapKind::Epic},
      {"large_mine", "epic/large_mine.png", MapKind::Epic},
      {"willow_garage", "epic/willow_garage.png", MapKind::Epic},
      {"turtlebot3_world", "ros/turtlebot3_world/map.yaml", MapKind::Ros},
      {"nav2_warehouse", "ros/nav2_warehouse/warehouse.yaml", MapKind::Ros},
  };
  return maps;
}

inline const SharedMap& sharedMap(const std::string& name) {
  for (const SharedMap& m : sharedMaps()) {
    if (m.name == name) return m;
  }
  throw std::runtime_error("no shared map named " + name);
}

/// Names of the shared maps of one kind (for parameterised tests).
inline std::vector<std::string> sharedMapNames(std::initializer_list<MapKind> kinds) {
  std::vector<std::string> names;
  for (const SharedMap& m : sharedMaps()) {
    if (std::find(kinds.begin(), kinds.end(), m.kind) != kinds.end()) names.push_back(m.name);
  }
  return names;
}

/// The goal of a scen file's longest row (as in shared/notes/numerics.md).
inline Cell longestRowGoal(const std::vector<io::ScenarioRow>& rows) {
  const auto it = std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.optimal_length < b.optimal_length;
  });
  return it->goal;
}

/// The map with `goals` set by the convention above.
inline OccupancyMap loadSharedMap(const SharedMap& m) {
  io::MapReadOptions o;
  if (m.kind == MapKind::Epic) o.goal_value = 255;
  OccupancyMap map = io::readMap(sharedMapPath(m.file), o);
  if (m.kind == MapKind::MovingAi) {
    map.goals = {longestRowGoal(io::readScenario(sharedMapPath(m.file + ".scen")))};
  } else if (m.kind == MapKind::Ros) {
    int x0 = map.width(), x1 = -1, y0 = map.height(), y1 = -1;
    for (int y = 0; y < map.height(); ++y) {
      for (int x = 0; x < map.width(); ++x) {
        if (map.cells(x, y) != Occupancy::Free) continue;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
    Cell goal{-1, -1};
    double best = 1e300;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double d = std::hypot(x - 0.5 * (x0 + x1), y - 0.5 * (y0 + y1));
        if (map.cells(x, y) == Occupancy::Free && d < best) best = d, goal = {x, y};
      }
    }
    map.goals = {goal};
  }
  return map;
}

/// A map's name as a GoogleTest parameter name (letters, digits and '_').
inline std::string testName(std::string s) {
  for (char& ch : s) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return s;
}

inline OccupancyMap loadSharedMap(const std::string& name) {
  return loadSharedMap(sharedMap(name));
}

}  // namespace hbvp::testing
