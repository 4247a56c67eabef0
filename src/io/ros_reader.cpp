// ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh,
// free_thresh, mode) naming a PGM or PNG image. Occupancy follows map_server:
//   p = (255 - v) / 255 (negate = 0) or v / 255 (negate = 1);
//   p > occupied_thresh -> obstacle, p < free_thresh -> free, otherwise unknown.
// See docs/map-formats.md for scale and raw modes in our three-state model.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <string>

#include "hbvp/costs.hpp"
#include "hbvp/io/map_reader.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {
namespace {

enum class RosMode { Trinary, Scale, Raw };

struct RosMapInfo {
  std::filesystem::path image;
  double resolution = 0.0;
  Pose2 origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  RosMode mode = RosMode::Trinary;
};

/// 1-based line of a node, or of the document start when yaml-cpp has no mark.
std::int64_t lineOf(const YAML::Node& n) {
  const int line = n.Mark().line;
  return line >= 0 ? line + 1 : 1;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return detail::quoted(n.Scalar());
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
      return "an empty value";
    default:
      return "nothing";
  }
}

class YamlFields {
 public:
  YamlFields(const YAML::Node& doc, const std::string& name) : doc_(doc), name_(name) {}

  /// The value of a top-level key; InputError naming the key when it is missing.
  YAML::Node required(const char* key) const {
    const YAML::Node n = doc_[key];
    if (!n.IsDefined())
      detail::failAtLine(name_, lineOf(doc_), std::string("the key '") + key + "'",
                         "no such key in the top-level mapping");
    return n;
  }

  double number(const YAML::Node& n, const std::string& what) const {
    const auto v = n.IsScalar() ? detail::parseDouble(n.Scalar()) : std::nullopt;
    if (!v) detail::failAtLine(name_, lineOf(n), "a number for " + what, describe(n));
    return *v;
  }

  double threshold(const char* key) const {
    const YAML::Node n = required(key);
    const double v = number(n, key);
    if (v < 0.0 || v > 1.0)
      detail::failAtLine(name_, lineOf(n), std::string(key) + " in [0, 1]", describe(n));
    return v;
  }

 private:
  const YAML::Node& doc_;
  const std::string& name_;
};

RosMapInfo interpretYaml(const YAML::Node& doc, const std::string& name,
                         const std::filesystem::path& yaml_dir);

/// yaml-cpp parses flow collections recursively; refuse absurd nesting before it could
/// exhaust the stack. (Quotes are ignored: a map YAML has no reason for deep brackets.)
void checkNesting(const std::string& text, const std::string& name) {
  constexpr int kMaxDepth = 64;
  int depth = 0;
  std::int64_t line = 1;
  for (char c : text) {
    if (c == '\n') ++line;
    if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        detail::failAtLine(name, line,
                           "at most " + std::to_string(kMaxDepth) + " nested [ ] or { } levels",
                           "deeper nesting");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

RosMapInfo parseYaml(const std::string& text, const std::string& name,
                     const std::filesystem::path& yaml_dir) {
  checkNesting(text, name);
  try {
    return interpretYaml(YAML::Load(text), name, yaml_dir);
  } catch (const YAML::Exception& e) {
    const std::int64_t line = e.mark.line >= 0 ? e.mark.line + 1 : 1;
    detail::failAtLine(name, line, "valid YAML", "an error (" + detail::printable(e.msg) + ")");
  }
}

RosMapInfo interpretYaml(const YAML::Node& doc, const std::string& name,
                         const std::filesystem::path& yaml_dir) {
  if (!doc.IsMap())
    detail::failAtLine(name, lineOf(doc), "a YAML mapping with the key 'image'",
                       doc.IsDefined() && !doc.IsNull() ? describe(doc) : "an empty document");
  const YamlFields f(doc, name);
  RosMapInfo info;

  const YAML::Node image = f.required("image");
  if (!image.IsScalar() || image.Scalar().empty())
    detail::failAtLine(name, lineOf(image), "an image file name for 'image'", describe(image));
  info.image = std::filesystem::path(image.Scalar());
  if (info.image.is_relative()) info.image = yaml_dir / info.image;

  const YAML::Node res = f.required("resolution");
  info.resolution = f.number(res, "resolution");
  if (!(info.resolution > 0.0))
    detail::failAtLine(name, lineOf(res), "a resolution > 0 (metres per pixel)", describe(res));

  const YAML::Node origin = f.required("origin");
  if (!origin.IsSequence() || origin.size() != 3)
    detail::failAtLine(name, lineOf(origin), "origin as a sequence [x, y, yaw]", describe(origin));
  info.origin = {f.number(origin[0], "origin x"), f.number(origin[1], "origin y"),
                 f.number(origin[2], "origin yaw")};

  const YAML::Node negate = f.required("negate");
  const std::string neg = negate.IsScalar() ? negate.Scalar() : std::string();
  if (neg == "0" || neg == "false") {
    info.negate = false;
  } else if (neg == "1" || neg == "true") {
    info.negate = true;
  } else {
    detail::failAtLine(name, lineOf(negate), "negate as 0 or 1", describe(negate));
  }

  info.occupied_thresh = f.threshold("occupied_thresh");
  info.free_thresh = f.threshold("free_thresh");
  if (info.free_thresh > info.occupied_thresh)
    detail::failAtLine(
        name, lineOf(doc["free_thresh"]),
        "free_thresh <= occupied_thresh (" + std::to_string(info.occupied_thresh) + ")",
        describe(doc["free_thresh"]));

  if (const YAML::Node mode = doc["mode"]; mode.IsDefined()) {
    const std::string m = mode.IsScalar() ? mode.Scalar() : std::string();
    if (m == "trinary") {
      info.mode = RosMode::Trinary;
    } else if (m == "scale") {
      info.mode = RosMode::Scale;
    } else if (m == "raw") {
      info.mode = RosMode::Raw;
    } else {
      detail::failAtLine(name, lineOf(mode), "mode trinary, scale or raw", describe(mode));
    }
  }

  std::error_code ec;
  if (!std::filesystem::is_regular_file(info.image, ec))
    detail::failAtLine(
        name, lineOf(image), "an existing image file for 'image'",
        detail::quoted(image.Scalar(), 200) + " (no such file: " + info.image.string() + ")");
  return info;
}

/// Occupancy for every 8-bit grey value under the YAML's mode, negate and thresholds.
std::array<Occupancy, 256> occupancyTable(const RosMapInfo& info) {
  std::array<Occupancy, 256> t{};
  for (int v = 0; v < 256; ++v) {
    if (info.mode == RosMode::Raw) {
      // nav2 map_server: the value is the occupancy in percent, 0..100; anything else
      // (255 by convention) is unknown. negate does not apply, as in nav2.
      const double p = v / 100.0;
      t[v] = v > 100                    ? Occupancy::Unknown
             : p > info.occupied_thresh ? Occupancy::Obstacle
             : p < info.free_thresh     ? Occupancy::Free
                                        : Occupancy::Unknown;
      continue;
    }
    // map_server: occ = (255 - v) / 255, computed on the (negated) grey value.
    const double shade = info.negate ? 255.0 - v : static_cast<double>(v);
    const double p = (255.0 - shade) / 255.0;
    t[v] = p > info.occupied_thresh ? Occupancy::Obstacle
           : p < info.free_thresh   ? Occupancy::Free
                                    : Occupancy::Unknown;  // scale: graded cost, here unknown
  }
  return t;
}

OccupancyMap toMap(const RosMapInfo& info, const GreyImage& img) {
  const auto table = occupancyTable(info);
  OccupancyMap map;
  map.cells = Grid<Occupancy>(img.width, img.height);
  const bool transparent_unknown = info.mode == RosMode::Scale && !img.alpha.empty();
  for (std::size_t i = 0; i < img.grey.size(); ++i) {
    map.cells.values()[i] =
        transparent_unknown && img.alpha[i] == 0 ? Occupancy::Unknown : table[img.grey[i]];
  }
  map.geometry = MapGeometry{info.resolution, info.origin};
  return map;
}

}  // namespace

OccupancyMap parseRosMap(const std::string& yaml_text, const std::string& name,
                         const std::filesystem::path& yaml_dir) {
  const RosMapInfo info = parseYaml(yaml_text, name, yaml_dir);
  const std::string image_name = info.image.string();
  return toMap(info, decodeImage(readFileBytes(info.image), image_name));
}

OccupancyMap readRosCostmap(const std::filesystem::path& yaml_file) {
  const std::string name = yaml_file.string();
  const std::string text = readFileBytes(yaml_file, std::uintmax_t{1} << 20);
  const RosMapInfo info = parseYaml(text, name, yaml_file.parent_path());
  if (info.mode != RosMode::Raw) {
    throw InputError(name +
                     ": a costmap's YAML must say mode: raw (map_saver_cli --mode raw "
                     "on the costmap topic)");
  }
  GreyImage img = decodeImage(readFileBytes(info.image), info.image.string());
  // The costmap topic is a nav_msgs/OccupancyGrid: nav2 publishes its costs 1-252 as 1-98,
  // 253 (inscribed) as 99, 254 (lethal) as 100 and 255 (unknown) as -1, which a raw image
  // stores as 255. Back to costs with the inverse of nav2's translation.
  for (std::size_t i = 0; i < img.grey.size(); ++i) {
    std::uint8_t& v = img.grey[i];
    if (v == 0 || v == kCostUnknown) continue;
    if (v > 100) {
      throw InputError(info.image.string() + ": pixel (" + std::to_string(i % img.width) + "," +
                       std::to_string(i / img.width) + ") = " + std::to_string(v) +
                       ": a raw costmap holds occupancy values 0-100 and 255 (unknown); for "
                       "costmap_2d's 0-255 costs, pass the image itself with --costmap");
    }
    v = v == 99    ? kCostInscribed
        : v == 100 ? kCostLethal
                   : static_cast<std::uint8_t>(1 + (251 * (v - 1)) / 97);
  }
  OccupancyMap map = costmapToMap(Grid<std::uint8_t>::fromValues(img.width, img.height, img.grey));
  map.geometry = MapGeometry{info.resolution, info.origin};
  return map;
}

OccupancyMap readRosMap(const std::filesystem::path& yaml_file) {
  // YAML files are small; a huge one is not a map description.
  const std::string text = readFileBytes(yaml_file, std::uintmax_t{1} << 20);
  return parseRosMap(text, yaml_file.string(), yaml_file.parent_path());
}

}  // namespace hbvp::io
