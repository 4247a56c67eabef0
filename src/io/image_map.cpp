// Plain image maps (PNG, PGM) and the extension-based dispatch of readMap.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>

#include "hbvp/costs.hpp"
#include "hbvp/io/map_reader.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {

void MapReadOptions::validate() const {
  if (goal_value && (*goal_value < 0 || *goal_value > 255))
    throw InputError("goal_value = " + std::to_string(*goal_value) +
                     ": must be an 8-bit grey value in [0, 255]");
  if (obstacle_threshold < 0 || obstacle_threshold > 255)
    throw InputError("obstacle_threshold = " + std::to_string(obstacle_threshold) +
                     ": must lie in [0, 255] (grey < threshold is an obstacle)");
}

std::string readFileBytes(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string() + ": expected a file, found a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file (missing or unreadable)");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(file.string() + ": cannot determine the file size");
  if (static_cast<std::uintmax_t>(size) > max_bytes)
    throw InputError(file.string() + ": file is " + std::to_string(size) +
                     " bytes, more than the limit of " + std::to_string(max_bytes));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  if (!in.read(bytes.data(), size)) throw InputError(file.string() + ": read error");
  return bytes;
}

OccupancyMap imageToMap(const GreyImage& image, const MapReadOptions& options) {
  options.validate();
  OccupancyMap map;
  map.cells = Grid<Occupancy>(image.width, image.height);
  const int goal = options.goal_value.value_or(-1);
  const auto threshold = options.obstacle_threshold;
  for (std::size_t i = 0; i < image.grey.size(); ++i) {
    const int v = image.grey[i];
    // A goal pixel is free even if its value lies below the obstacle threshold.
    if (v == goal) {
      map.cells.values()[i] = Occupancy::Free;
      map.goals.push_back(map.cells.cellAt(i));
    } else {
      map.cells.values()[i] = v < threshold ? Occupancy::Obstacle : Occupancy::Free;
    }
  }
  return map;
}

namespace {
std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
}  // namespace

OccupancyMap readImageMap(const std::filesystem::path& file, const MapReadOptions& options) {
  options.validate();
  // The extension picks the decoder, so a ".png" that is not a PNG says exactly that.
  const std::string ext = lowerExtension(file);
  const std::string bytes = readFileBytes(file);
  const std::string name = file.string();
  const GreyImage img = ext == ".png"   ? decodePng(bytes, name)
                        : ext == ".pgm" ? decodePgm(bytes, name)
                                        : decodeImage(bytes, name);
  return imageToMap(img, options);
}

OccupancyMap readCostmap(const std::filesystem::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".yaml" || ext == ".yml") return readRosCostmap(file);
  if (ext != ".png" && ext != ".pgm") {
    throw InputError(file.string() + ": expected a costmap ending in .png, .pgm, .yaml or .yml");
  }
  const GreyImage img = decodeImage(readFileBytes(file), file.string());
  return costmapToMap(Grid<std::uint8_t>::fromValues(img.width, img.height, img.grey));
}

Grid<std::uint8_t> readCostLayer(const std::filesystem::path& file) {
  const OccupancyMap m = readCostmap(file);
  // Back to the values: the costs, and 253, 254 and 255 where the layer blocks or hides.
  Grid<std::uint8_t> out = m.costs;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Occupancy o = m.cells.values()[i];
    if (o == Occupancy::Obstacle) out.values()[i] = kCostLethal;
    if (o == Occupancy::Unknown) out.values()[i] = kCostUnknown;
  }
  return out;
}

OccupancyMap readMap(const std::filesystem::path& file, const MapReadOptions& options) {
  const std::string ext = lowerExtension(file);
  if (ext == ".map") return readMovingAiMap(file);
  if (ext == ".yaml" || ext == ".yml") return readRosMap(file);
  if (ext == ".png" || ext == ".pgm") return readImageMap(file, options);
  throw InputError(file.string() +
                   ": expected a map file ending in .map, .yaml, .yml, .png or .pgm, found " +
                   (ext.empty() ? std::string("no extension") : detail::quoted(ext)));
}

}  // namespace hbvp::io
