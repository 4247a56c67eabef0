// ROS map_server YAML + image reader, on both ROS maps in shared/maps and on small maps made
// here. Expected counts come from decoding the PGM bytes in this file with map_server's rule.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "test_io_support.hpp"

namespace hbvp::io {
namespace {

using testing::makePng;
using testing::slurp;
using testing::spit;
using testing::TempDir;

const std::string kRos = std::string(HBVP_SHARED_DIR) + "/maps/ros/";

struct RawPgm {
  int width = 0, height = 0, maxval = 0;
  std::string pixels;
};

/// Minimal independent P5 decoder: magic, then width, height, maxval separated by whitespace
/// or '#' comments, one whitespace byte, raw 8-bit pixels.
RawPgm decodeP5(const std::string& b) {
  RawPgm r;
  std::size_t p = 2;
  auto next = [&]() {
    for (;;) {
      while (p < b.size() && std::isspace(static_cast<unsigned char>(b[p]))) ++p;
      if (p < b.size() && b[p] == '#') {
        while (p < b.size() && b[p] != '\n') ++p;
        continue;
      }
      break;
    }
    int v = 0;
    while (p < b.size() && std::isdigit(static_cast<unsigned char>(b[p])))
      v = v * 10 + (b[p++] - '0');
    return v;
  };
  r.width = next();
  r.height = next();
  r.maxval = next();
  r.pixels = b.substr(p + 1);
  return r;
}

struct RosCase {
  const char* yaml;
  const char* pgm;
  double resolution, ox, oy, oyaw;
  double occupied_thresh, free_thresh;
  std::int64_t readme_free, readme_occupied, readme_unknown;
};

class RosFiles : public ::testing::TestWithParam<RosCase> {};

TEST_P(RosFiles, CountsFollowMapServerAndTheReadme) {
  const RosCase rc = GetParam();
  const OccupancyMap map = readMap(kRos + rc.yaml);
  const RawPgm raw = decodeP5(slurp(kRos + rc.pgm));
  ASSERT_EQ(raw.maxval, 255);
  ASSERT_EQ(raw.pixels.size(), static_cast<std::size_t>(raw.width) * raw.height);
  EXPECT_EQ(map.width(), raw.width);
  EXPECT_EQ(map.height(), raw.height);

  MapCounts want;
  for (std::size_t i = 0; i < raw.pixels.size(); ++i) {
    const double p = (255.0 - static_cast<unsigned char>(raw.pixels[i])) / 255.0;
    const Occupancy o = p > rc.occupied_thresh ? Occupancy::Obstacle
                        : p < rc.free_thresh   ? Occupancy::Free
                                               : Occupancy::Unknown;
    want.free += o == Occupancy::Free;
    want.obstacle += o == Occupancy::Obstacle;
    want.unknown += o == Occupancy::Unknown;
    // Row 0 of the file is row 0 of the map.
    if (i % 9973 == 0) {
      ASSERT_EQ(map.cells.values()[i], o) << "pixel " << i;
    }
  }
  const MapCounts n = countCells(map);
  EXPECT_EQ(n.free, want.free);
  EXPECT_EQ(n.obstacle, want.obstacle);
  EXPECT_EQ(n.unknown, want.unknown);
  EXPECT_EQ(n.goal, 0);
  EXPECT_EQ(n.free, rc.readme_free);
  EXPECT_EQ(n.obstacle, rc.readme_occupied);
  EXPECT_EQ(n.unknown, rc.readme_unknown);

  ASSERT_TRUE(map.geometry.has_value());
  EXPECT_DOUBLE_EQ(map.geometry->resolution, rc.resolution);
  EXPECT_DOUBLE_EQ(map.geometry->origin.x, rc.ox);
  EXPECT_DOUBLE_EQ(map.geometry->origin.y, rc.oy);
  EXPECT_DOUBLE_EQ(map.geometry->origin.yaw, rc.oyaw);
  // The origin is the lower-left corner: the centre of the bottom-left cell is half a cell in.
  const Point p = toWorld(*map.geometry, map.height(), {0.0, map.height() - 1.0});
  EXPECT_NEAR(p.x, rc.ox + 0.5 * rc.resolution, 1e-12);
  EXPECT_NEAR(p.y, rc.oy + 0.5 * rc.resolution, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    SharedMaps, RosFiles,
    ::testing::Values(RosCase{"turtlebot3_world/map.yaml", "turtlebot3_world/map.pgm", 0.05, -10,
                              -10, 0, 0.65, 0.196, 7939, 795, 138722},
                      RosCase{"nav2_warehouse/warehouse.yaml", "nav2_warehouse/warehouse.pgm", 0.03,
                              -15.1, -25, 0, 0.65, 0.1, 1422292, 30951, 230801}),
    [](const auto& info) { return info.index == 0 ? std::string("turtlebot3") : "warehouse"; });

/// A 6 x 1 P5 image holding the given grey values, and a YAML naming it.
struct SmallRos {
  TempDir dir{"ros"};
  std::filesystem::path yaml;
  SmallRos(const std::string& pixels, const std::string& extra_yaml, const char* image = "m.pgm") {
    spit(dir / "m.pgm", "P5\n# comment\n" + std::to_string(pixels.size()) + " 1\n255\n" + pixels);
    yaml = dir / "m.yaml";
    spit(yaml, std::string("image: ") + image +
                   "\nresolution: 0.1\norigin: [1.0, 2.0, 0.5]\noccupied_thresh: 0.65\n"
                   "free_thresh: 0.196\n" +
                   extra_yaml);
  }
};

std::vector<Occupancy> cellsOf(const OccupancyMap& m) {
  return m.cells.values();
}

const Occupancy F = Occupancy::Free, X = Occupancy::Obstacle, U = Occupancy::Unknown;

TEST(RosMap, TrinaryThresholdsAndNegate) {
  // v = 0 -> p = 1 (occupied); 89 -> p = 0.651 (occupied); 90 -> p = 0.647 (unknown);
  // 205 -> unknown; 206 -> p = 0.192 (free); 255 -> free.
  const std::string px = {'\0', '\x59', '\x5a', '\xcd', '\xce', '\xff'};
  EXPECT_EQ(cellsOf(readRosMap(SmallRos(px, "negate: 0\n").yaml)),
            (std::vector<Occupancy>{X, X, U, U, F, F}));
  // negate: p = v / 255 (0, 0.349, 0.353, 0.804, 0.808, 1), the same thresholds.
  EXPECT_EQ(cellsOf(readRosMap(SmallRos(px, "negate: 1\nmode: trinary\n").yaml)),
            (std::vector<Occupancy>{F, U, U, X, X, X}));
}

TEST(RosMap, RawModeReadsPercentages) {
  // raw: the value is the occupancy in percent; > 100 is unknown; thresholds apply to v/100.
  const std::string px = {'\0', '\x13', '\x32', '\x41', '\x64', '\x65'};  // 0 19 50 65 100 101
  EXPECT_EQ(cellsOf(readRosMap(SmallRos(px, "negate: 0\nmode: raw\n").yaml)),
            (std::vector<Occupancy>{F, F, U, U, X, U}));
}

TEST(RosMap, ScaleModeTreatsTransparentPixelsAsUnknown) {
  SmallRos s(std::string(6, '\0'), "negate: 0\nmode: scale\n", "m.png");
  // Grey + alpha: black opaque, black transparent, white opaque, white transparent, grey.
  spit(s.dir / "m.png", makePng(5, 1, 4, {0, 255, 0, 0, 255, 255, 255, 0, 128, 255}));
  EXPECT_EQ(cellsOf(readRosMap(s.yaml)), (std::vector<Occupancy>{X, U, F, U, U}));
  // trinary ignores alpha, as map_server does.
  SmallRos t(std::string(6, '\0'), "negate: 0\n", "m.png");
  spit(t.dir / "m.png", makePng(5, 1, 4, {0, 255, 0, 0, 255, 255, 255, 0, 128, 255}));
  EXPECT_EQ(cellsOf(readRosMap(t.yaml)), (std::vector<Occupancy>{X, X, F, F, U}));
}

TEST(RosMap, AbsoluteImagePathAndGeometry) {
  SmallRos s(std::string(6, '\xff'), "negate: 0\n");
  const std::string abs = (s.dir / "m.pgm").string();
  spit(s.yaml, "image: " + abs +
                   "\nresolution: 0.25\norigin: [-1, 3.5, 1.5707963267948966]\nnegate: 0\n"
                   "occupied_thresh: 0.9\nfree_thresh: 0.1\n");
  const OccupancyMap m = readMap(s.yaml);
  ASSERT_TRUE(m.geometry);
  EXPECT_DOUBLE_EQ(m.geometry->resolution, 0.25);
  EXPECT_DOUBLE_EQ(m.geometry->origin.x, -1.0);
  EXPECT_DOUBLE_EQ(m.geometry->origin.y, 3.5);
  EXPECT_DOUBLE_EQ(m.geometry->origin.yaw, 1.5707963267948966);
  EXPECT_EQ(countCells(m).free, 6);
}

TEST(RosMap, CrlfYamlAndAsciiPgm) {
  SmallRos s(std::string(6, '\xff'), "negate: 0\n");
  spit(s.dir / "m.pgm", "P2\r\n3 1\r\n255\r\n0 205 254\r\n");
  spit(s.yaml,
       "image: m.pgm\r\nresolution: 0.1\r\norigin: [0, 0, 0]\r\nnegate: 0\r\n"
       "occupied_thresh: 0.65\r\nfree_thresh: 0.196\r\n");
  EXPECT_EQ(cellsOf(readMap(s.yaml)), (std::vector<Occupancy>{X, U, F}));
}

TEST(RosMap, BadFieldsNameTheKeyAndLine) {
  SmallRos s(std::string(6, '\xff'), "negate: 0\n");
  auto message = [&](const std::string& yaml) {
    spit(s.yaml, yaml);
    try {
      readRosMap(s.yaml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string ok_tail = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::string m = message("image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\n" + ok_tail);
  EXPECT_NE(m.find("m.yaml:2: expected a number for resolution, found 'fine'"), std::string::npos)
      << m;
  m = message("image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n" + ok_tail);
  EXPECT_NE(m.find(":3: expected origin as a sequence [x, y, yaw]"), std::string::npos) << m;
  m = message(
      "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 1.5\nfree_thresh: 0.1\n");
  EXPECT_NE(m.find(":5: expected occupied_thresh in [0, 1], found '1.5'"), std::string::npos) << m;
  m = message("image: m.pgm\norigin: [0, 0, 0]\n" + ok_tail);
  EXPECT_NE(m.find("expected the key 'resolution'"), std::string::npos) << m;
  m = message("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n" + ok_tail + "mode: fancy\n");
  EXPECT_NE(m.find(":7: expected mode trinary, scale or raw, found 'fancy'"), std::string::npos)
      << m;
  m = message("image: m.pgm\nresolution: [0.1\n");
  EXPECT_NE(m.find("expected valid YAML"), std::string::npos) << m;
}

}  // namespace
}  // namespace hbvp::io
