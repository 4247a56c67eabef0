// Paths as CSV: one row per path point, "path,index,x,y" in cell units, plus "wx,wy" in
// metres (ROS world frame) when the map has geometry.
#include <charconv>
#include <string>

#include "hbvp/io/writers.hpp"
#include "io/atomic_file.hpp"

namespace hbvp::io {
namespace {

/// Shortest text that reads back as the same double.
void appendNumber(std::string& out, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? end : buf);
}

}  // namespace

void writePathsCsv(const std::filesystem::path& file, std::span<const std::vector<GridPoint>> paths,
                   const std::optional<MapGeometry>& geometry, int map_height) {
  std::string out = geometry ? "path,index,x,y,wx,wy\n" : "path,index,x,y\n";
  for (std::size_t p = 0; p < paths.size(); ++p) {
    for (std::size_t i = 0; i < paths[p].size(); ++i) {
      const GridPoint g = paths[p][i];
      out += std::to_string(p);
      out += ',';
      out += std::to_string(i);
      out += ',';
      appendNumber(out, g.x);
      out += ',';
      appendNumber(out, g.y);
      if (geometry) {
        const Point w = toWorld(*geometry, map_height, g);
        out += ',';
        appendNumber(out, w.x);
        out += ',';
        appendNumber(out, w.y);
      }
      out += '\n';
    }
  }
  detail::writeFileAtomic(file, out);
}

}  // namespace hbvp::io
