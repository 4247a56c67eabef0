#pragma once
// Map readers: Moving AI .map/.scen, ROS map_server YAML + image, plain PNG/PGM images.
// Every error is an InputError with one line naming the file and the place:
//   text formats:   "<file>:<line>: expected ..., found ..."
//   binary formats: "<file>: byte <offset>: ..."
// Headers whose dimensions exceed kMaxCells are rejected before anything is allocated.
// See docs/map-formats.md for the conventions.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hbvp/occupancy_map.hpp"

namespace hbvp::io {

struct MapReadOptions {
  /// Plain images: pixels whose 8-bit grey value is exactly this are goal cells (and free).
  std::optional<int> goal_value;
  /// Plain images: grey < threshold is an obstacle, grey >= threshold is free.
  int obstacle_threshold = 128;
  /// Throws InputError unless goal_value and obstacle_threshold lie in [0, 255].
  void validate() const;
};

/// Reads a map, choosing the format by extension (case-insensitive): .map (Moving AI),
/// .yaml/.yml (ROS map_server), .png/.pgm (plain image). Other extensions: InputError.
OccupancyMap readMap(const std::filesystem::path& file, const MapReadOptions& options = {});

OccupancyMap readMovingAiMap(const std::filesystem::path& file);
/// Parses Moving AI map text; `name` is used in error messages.
OccupancyMap parseMovingAiMap(const std::string& text, const std::string& name);

OccupancyMap readRosMap(const std::filesystem::path& yaml_file);
/// A costmap as nav2 saves it (hbvp/costs.hpp): an 8-bit PGM or PNG of costmap_2d's cost
/// values (0-252 cost, 253 inscribed and 254 lethal as obstacles, 255 unknown; as
/// Costmap2D::saveMap writes them), or a map_server YAML with `mode: raw` whose image holds the
/// costmap topic's occupancy values (map_saver_cli: 0-98 costs, 99 inscribed, 100 lethal, 255
/// unknown), translated back to costs; its resolution and origin are kept.
OccupancyMap readCostmap(const std::filesystem::path& file);
OccupancyMap readRosCostmap(const std::filesystem::path& yaml_file);
/// The values of such a file, to lay over a map of the same size (hbvp::layCosts).
Grid<std::uint8_t> readCostLayer(const std::filesystem::path& file);
/// Parses ROS map_server YAML text; a relative `image` is resolved against `yaml_dir`.
OccupancyMap parseRosMap(const std::string& yaml_text, const std::string& name,
                         const std::filesystem::path& yaml_dir);

OccupancyMap readImageMap(const std::filesystem::path& file, const MapReadOptions& options = {});

/// An 8-bit grey image decoded from PGM or PNG; row 0 is the file's first (top) row.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> grey;   // width * height, row-major
  std::vector<std::uint8_t> alpha;  // empty, or width * height (PNG with alpha / tRNS)
};
/// Hand-written PGM decoder (P5 binary and P2 ASCII, maxval 1..65535, scaled to 8 bits).
GreyImage decodePgm(std::string_view bytes, const std::string& name);
/// libpng decoder: colour -> grey (libpng rgb_to_gray, Rec. 709 weights), 16 -> 8 bits,
/// palette and low bit depths expanded, alpha kept in `alpha`.
GreyImage decodePng(std::string_view bytes, const std::string& name);
/// Either of the above, chosen by the file's magic bytes ("P2"/"P5" or the PNG signature).
GreyImage decodeImage(std::string_view bytes, const std::string& name);
/// Plain-image occupancy: grey < obstacle_threshold is an obstacle, otherwise free; pixels
/// equal to goal_value are goals (free, listed in row-major order).
OccupancyMap imageToMap(const GreyImage& image, const MapReadOptions& options = {});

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

/// Reads a whole file into memory; InputError if it cannot be opened or is larger than
/// `max_bytes`.
std::string readFileBytes(const std::filesystem::path& file,
                          std::uintmax_t max_bytes = std::uintmax_t{1} << 31);

}  // namespace hbvp::io
