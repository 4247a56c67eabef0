#pragma once
// Map readers: Moving AI .map/.scen, ROS map_server YAML + image, plain PNG/PGM images.
// Every error is an InputError naming the file, the line or byte offset, and what was expected.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hbvp/occupancy_map.hpp"

namespace hbvp::io {

struct MapReadOptions {
  /// Plain images: pixels whose 8-bit grey value is exactly this are goal cells (and free).
  std::optional<int> goal_value;
  /// Plain images: grey < threshold is an obstacle, grey >= threshold is free.
  int obstacle_threshold = 128;
  void validate() const;
};

/// Reads a map, choosing the format by extension: .map (Moving AI), .yaml/.yml (ROS
/// map_server), .png/.pgm (plain image).
OccupancyMap readMap(const std::filesystem::path& file, const MapReadOptions& options = {});

OccupancyMap readMovingAiMap(const std::filesystem::path& file);
/// Parses Moving AI map text; `name` is used in error messages.
OccupancyMap parseMovingAiMap(const std::string& text, const std::string& name);

OccupancyMap readRosMap(const std::filesystem::path& yaml_file);
OccupancyMap readImageMap(const std::filesystem::path& file, const MapReadOptions& options = {});

/// One row of a Moving AI scenario file.
struct ScenarioRow {
  int bucket = 0;
  std::string map;
  int map_width = 0;
  int map_height = 0;
  Cell start;
  Cell goal;
  double optimal_length = 0.0;  // cells, octile
};
std::vector<ScenarioRow> readScenario(const std::filesystem::path& file);
std::vector<ScenarioRow> parseScenario(const std::string& text, const std::string& name);

}  // namespace hbvp::io
