#pragma once
// Test helpers of the log-space solver tests: small map readers for the shared maps (Moving AI
// text, epic PNGs via libpng, ROS PGM + YAML thresholds), the steepest-descent validity check
// and an Eigen SparseLU oracle.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"

namespace hbvp::testutil {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Moving AI .map; goal = goal of the .scen row with the longest optimal length.
inline OccupancyMap readMovingAi(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line, key;
  int w = 0, h = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    ls >> key;
    if (key == "height") ls >> h;
    if (key == "width") ls >> w;
    if (key == "map") break;
  }
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Obstacle);
  for (int y = 0; y < h && std::getline(in, line); ++y) {
    for (int x = 0; x < w && x < static_cast<int>(line.size()); ++x) {
      const char c = line[static_cast<std::size_t>(x)];
      m.cells(x, y) = (c == '.' || c == 'G' || c == 'S') ? Occupancy::Free : Occupancy::Obstacle;
    }
  }
  std::istringstream scen(slurp(path + ".scen"));
  std::getline(scen, line);  // version 1
  double best = -1.0;
  Cell goal;
  while (std::getline(scen, line)) {
    std::istringstream ls(line);
    int bucket, mw, mh, sx, sy, gx, gy;
    std::string name;
    double len;
    if (!(ls >> bucket >> name >> mw >> mh >> sx >> sy >> gx >> gy >> len)) continue;
    if (len > best) {
      best = len;
      goal = {gx, gy};
    }
  }
  m.goals.push_back(goal);
  return m;
}

/// Epic PNG as 8-bit grey: < 128 obstacle, 255 goal, else free.
inline OccupancyMap readEpicPng(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) {
    throw std::runtime_error("cannot read " + path);
  }
  img.format = PNG_FORMAT_GRAY;
  std::vector<unsigned char> buf(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr)) {
    throw std::runtime_error("cannot decode " + path);
  }
  const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Free);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int v = buf[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                        static_cast<std::size_t>(x)];
      if (v < 128) m.cells(x, y) = Occupancy::Obstacle;
      if (v == 255) m.goals.push_back({x, y});
    }
  }
  return m;
}

/// ROS map_server YAML + binary PGM (negate 0), unknown kept as Unknown. The goal is the free
/// cell closest to the centre of the largest 4-connected free region.
inline OccupancyMap readRos(const std::string& yaml_path) {
  std::istringstream yin(slurp(yaml_path));
  std::string line, image;
  double occ = 0.65, fr = 0.196;
  while (std::getline(yin, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string k = line.substr(0, colon);
    std::string v = line.substr(colon + 1);
    v.erase(0, v.find_first_not_of(" \t"));
    if (k == "image") image = v;
    if (k == "occupied_thresh") occ = std::stod(v);
    if (k == "free_thresh") fr = std::stod(v);
  }
  const std::string dir = yaml_path.substr(0, yaml_path.find_last_of('/') + 1);
  const std::string pgm = slurp(dir + image);
  std::size_t pos = 0;
  auto token = [&]() {
    for (;;) {
      while (pos < pgm.size() && std::isspace(static_cast<unsigned char>(pgm[pos]))) ++pos;
      if (pos < pgm.size() && pgm[pos] == '#') {
        while (pos < pgm.size() && pgm[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    const std::size_t start = pos;
    while (pos < pgm.size() && !std::isspace(static_cast<unsigned char>(pgm[pos]))) ++pos;
    return pgm.substr(start, pos - start);
  };
  if (token() != "P5") throw std::runtime_error("not P5: " + image);
  const int w = std::stoi(token()), h = std::stoi(token());
  token();  // maxval 255
  ++pos;
  OccupancyMap m;
  m.cells = Grid<Occupancy>(w, h, Occupancy::Unknown);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double p =
          (255.0 - static_cast<unsigned char>(pgm[pos + static_cast<std::size_t>(y * w + x)])) /
          255.0;
      m.cells(x, y) = p > occ ? Occupancy::Obstacle : p < fr ? Occupancy::Free : Occupancy::Unknown;
    }
  }
  // Largest free component.
  Grid<int> comp(w, h, -1);
  int best = -1, best_size = 0;
  std::vector<Cell> stack;
  int id = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (m.cells(x, y) != Occupancy::Free || comp(x, y) >= 0) continue;
      int size = 0;
      stack.push_back({x, y});
      comp(x, y) = id;
      while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        ++size;
        const Cell nbs[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
        for (Cell nb : nbs) {
          if (!m.cells.contains(nb) || m.cells[nb] != Occupancy::Free || comp[nb] >= 0) continue;
          comp[nb] = id;
          stack.push_back(nb);
        }
      }
      if (size > best_size) {
        best_size = size;
        best = id;
      }
      ++id;
    }
  }
  double dbest = std::numeric_limits<double>::infinity();
  Cell goal;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (comp(x, y) != best) continue;
      const double d = std::hypot(x - w / 2.0, y - h / 2.0);
      if (d < dbest) {
        dbest = d;
        goal = {x, y};
      }
    }
  }
  m.goals.push_back(goal);
  return m;
}

struct SharedMap {
  std::string name;
  std::string path;  // relative to HBVP_SHARED_DIR/maps
};

inline std::vector<SharedMap> sharedMaps() {
  return {{"arena2", "movingai/arena2.map"},
          {"AR0500SR", "movingai/AR0500SR.map"},
          {"8room_000", "movingai/8room_000.map"},
          {"maze512-1-0", "movingai/maze512-1-0.map"},
          {"random512-10-0", "movingai/random512-10-0.map"},
          {"Berlin_0_512", "movingai/Berlin_0_512.map"},
          {"Milan_1_1024", "movingai/Milan_1_1024.map"},
          {"umass", "epic/umass.png"},
          {"c_space", "epic/c_space.png"},
          {"small_maze", "epic/small_maze.png"},
          {"large_maze", "epic/large_maze.png"},
          {"small_mine", "epic/small_mine.png"},
          {"large_mine", "epic/large_mine.png"},
          {"willow_garage", "epic/willow_garage.png"},
          {"turtlebot3_world", "ros/turtlebot3_world/map.yaml"},
          {"nav2_warehouse", "ros/nav2_warehouse/warehouse.yaml"}};
}

/// Reads a shared map (path relative to `maps_dir`) by its extension.
inline OccupancyMap readShared(const std::string& maps_dir, const std::string& rel) {
  const std::string p = maps_dir + "/" + rel;
  if (rel.ends_with(".map")) return readMovingAi(p);
  if (rel.ends_with(".png")) return readEpicPng(p);
  return readRos(p);
}

/// Fraction of reachable free cells that have an 8-neighbour with strictly larger ln q,
/// diagonal steps only between two free orthogonal neighbours (no corner cutting). Also
/// counts cells whose ln q is NaN or not finite as invalid.
inline double validFraction(const Problem& pb, const Field& f) {
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  const int w = pb.width(), h = pb.height();
  auto blocked = [&](int x, int y) { return pb.at({x, y}) == Node::Obstacle; };
  std::int64_t total = 0, good = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (pb.nodes(x, y) != Node::Free || !reach(x, y)) continue;
      ++total;
      const double lc = f.log_q(x, y);
      if (!std::isfinite(lc)) continue;
      bool ok = false;
      for (int dy = -1; dy <= 1 && !ok; ++dy) {
        for (int dx = -1; dx <= 1 && !ok; ++dx) {
          if ((dx == 0 && dy == 0) || blocked(x + dx, y + dy)) continue;
          if (dx != 0 && dy != 0 && (blocked(x + dx, y) || blocked(x, y + dy))) continue;
          ok = f.log_q(x + dx, y + dy) > lc;
        }
      }
      good += ok;
    }
  }
  return total == 0 ? 1.0 : static_cast<double>(good) / static_cast<double>(total);
}

}  // namespace hbvp::testutil
