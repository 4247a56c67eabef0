// Plain PNG / PGM image maps: every epic PNG in shared/maps, checked against the README
// table, plus small images built here (PNG colour types, P2/P5, 16-bit PGM, thresholds).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "test_io_support.hpp"

namespace hbvp::io {
namespace {

using testing::encodeWithLibpng;
using testing::makePng;
using testing::spit;
using testing::TempDir;

const std::string kEpic = std::string(HBVP_SHARED_DIR) + "/maps/epic/";

struct EpicCase {
  const char* file;
  int width, height;
  std::int64_t free150, goal255;  // README.md, section 4
  std::int64_t extra_free;        // light anti-aliasing pixels (c_space only)
  std::int64_t extra_obstacle;    // dark anti-aliasing pixels (c_space only)
};

class EpicFiles : public ::testing::TestWithParam<EpicCase> {};

TEST_P(EpicFiles, CountsMatchTheReadme) {
  const EpicCase ec = GetParam();
  MapReadOptions opt;
  opt.goal_value = 255;
  const OccupancyMap map = readMap(kEpic + ec.file, opt);
  EXPECT_EQ(map.width(), ec.width);
  EXPECT_EQ(map.height(), ec.height);
  const MapCounts n = countCells(map);
  const std::int64_t total = std::int64_t{ec.width} * ec.height;
  EXPECT_EQ(n.free, ec.free150 + ec.extra_free);
  EXPECT_EQ(n.goal, ec.goal255);
  EXPECT_EQ(n.obstacle, total - ec.free150 - ec.goal255 - ec.extra_free);
  EXPECT_EQ(n.unknown, 0);
  EXPECT_EQ(static_cast<std::int64_t>(map.goals.size()), ec.goal255);
  // Goals are listed in row-major order and are free cells.
  EXPECT_TRUE(std::is_sorted(map.goals.begin(), map.goals.end(),
                             [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; }));
  for (Cell g : map.goals) ASSERT_EQ(map.at(g), Occupancy::Free);
  EXPECT_FALSE(map.geometry.has_value());

  // Without goal_value the goal pixels are simply free (255 >= 128).
  const MapCounts plain = countCells(readMap(kEpic + ec.file));
  EXPECT_EQ(plain.goal, 0);
  EXPECT_EQ(plain.free, n.free + n.goal);
  // A threshold above 150 turns the free pixels into obstacles.
  MapReadOptions high;
  high.obstacle_threshold = 151;
  high.goal_value = 255;
  const MapCounts h = countCells(readImageMap(kEpic + ec.file, high));
  EXPECT_EQ(h.free, 0);
  EXPECT_EQ(h.goal, ec.goal255);
}

// c_space.png: the README mentions four anti-aliasing pixels of values 1, 144 and 148; an
// independent zlib decode during development found two 148, one 144 and one 1.
INSTANTIATE_TEST_SUITE_P(
    SharedMaps, EpicFiles,
    ::testing::Values(EpicCase{"umass.png", 218, 700, 111753, 142, 0, 0},
                      EpicCase{"c_space.png", 348, 274, 52617, 1, 3, 1},
                      EpicCase{"small_maze.png", 802, 242, 167972, 28, 0, 0},
                      EpicCase{"large_maze.png", 962, 962, 806372, 28, 0, 0},
                      EpicCase{"small_mine.png", 1280, 954, 285780, 1260, 0, 0},
                      EpicCase{"large_mine.png", 1735, 1419, 309012, 1047, 0, 0},
                      EpicCase{"willow_garage.png", 1397, 1213, 1140265, 353, 0, 0}),
    [](const auto& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(ImageDecode, PaletteBitDepthsAndInterlacing) {
  // 3 x 2 palette image: black, white, mid-grey (150), and pure green.
  const std::vector<png_color> pal = {{0, 0, 0}, {255, 255, 255}, {150, 150, 150}, {0, 255, 0}};
  const std::string pal_rows[] = {std::string("\x00\x01\x02", 3), std::string("\x02\x01\x00", 3)};
  const GreyImage p = decodePng(
      encodeWithLibpng(3, 2, 8, PNG_COLOR_TYPE_PALETTE, false, {pal_rows[0], pal_rows[1]}, pal),
      "pal");
  EXPECT_EQ(p.grey, (std::vector<std::uint8_t>{0, 255, 150, 150, 255, 0}));
  // 1-bit grey: 0 -> 0, 1 -> 255 (row of 10 pixels, packed MSB first).
  const GreyImage b = decodePng(
      encodeWithLibpng(10, 1, 1, PNG_COLOR_TYPE_GRAY, false, {std::string("\xa5\xc0", 2)}), "1bit");
  EXPECT_EQ(b.grey, (std::vector<std::uint8_t>{255, 0, 255, 0, 0, 255, 0, 255, 255, 255}));
  // 16-bit grey (big-endian samples) scaled to 8 bits.
  const GreyImage w = decodePng(encodeWithLibpng(3, 1, 16, PNG_COLOR_TYPE_GRAY, false,
                                                 {std::string("\xff\xff\x00\x00\x96\x96", 6)}),
                                "16bit");
  EXPECT_EQ(w.grey, (std::vector<std::uint8_t>{255, 0, 150}));
  // Interlaced (Adam7) 9 x 7 grey gradient decodes to the same pixels as non-interlaced.
  std::vector<std::string> rows;
  for (int y = 0; y < 7; ++y) {
    std::string r;
    for (int x = 0; x < 9; ++x) r += static_cast<char>(x * 20 + y * 3);
    rows.push_back(r);
  }
  const GreyImage plain =
      decodePng(encodeWithLibpng(9, 7, 8, PNG_COLOR_TYPE_GRAY, false, rows), "p");
  const GreyImage adam7 =
      decodePng(encodeWithLibpng(9, 7, 8, PNG_COLOR_TYPE_GRAY, true, rows), "i");
  ASSERT_EQ(plain.grey.size(), 63u);
  EXPECT_EQ(plain.grey[8 + 9 * 6], 8 * 20 + 6 * 3);
  EXPECT_EQ(adam7.grey, plain.grey);
  EXPECT_EQ(adam7.width, 9);
  EXPECT_EQ(adam7.height, 7);
}

std::vector<std::uint8_t> greyOf(const std::string& bytes) {
  return decodeImage(bytes, "mem").grey;
}

TEST(ImageDecode, PngColourTypesBecomeGrey) {
  // Grey, grey+alpha, RGB and RGBA of the same grey levels decode to the same values.
  const std::vector<std::uint8_t> g = {0, 127, 128, 255};
  EXPECT_EQ(greyOf(makePng(4, 1, 0, g)), g);
  EXPECT_EQ(greyOf(makePng(2, 2, 4, {0, 9, 127, 9, 128, 9, 255, 9})), g);
  EXPECT_EQ(greyOf(makePng(4, 1, 2, {0, 0, 0, 127, 127, 127, 128, 128, 128, 255, 255, 255})), g);
  const GreyImage rgba = decodePng(makePng(1, 2, 6, {10, 10, 10, 0, 200, 200, 200, 255}), "rgba");
  EXPECT_EQ(rgba.width, 1);
  EXPECT_EQ(rgba.height, 2);
  EXPECT_EQ(rgba.grey, (std::vector<std::uint8_t>{10, 200}));
  EXPECT_EQ(rgba.alpha, (std::vector<std::uint8_t>{0, 255}));
  // Colour uses luminance weights: pure green is much brighter than pure blue.
  const auto rgb = greyOf(makePng(3, 1, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255}));
  ASSERT_EQ(rgb.size(), 3u);
  EXPECT_GT(rgb[1], rgb[0]);
  EXPECT_GT(rgb[0], rgb[2]);
  EXPECT_GT(rgb[1], 128);  // green is free under the default threshold
  EXPECT_LT(rgb[2], 128);  // blue is an obstacle
}

TEST(ImageDecode, PgmBinaryAndAsciiAgree) {
  const std::string p5 = std::string("P5 3 2 255\n") + '\0' + "\x7f\x80\x96\xff\x01";
  const std::string p2 = "P2\n# a comment\n3 2\n# another\n255\n0 127 128\n150 255 1\n";
  EXPECT_EQ(greyOf(p5), greyOf(p2));
  EXPECT_EQ(greyOf(p2), (std::vector<std::uint8_t>{0, 127, 128, 150, 255, 1}));
  // 16-bit samples (big-endian) and small maxvals are scaled to 8 bits.
  EXPECT_EQ(greyOf(std::string("P5 2 1 65535\n") + std::string("\xff\xff\x80\x00", 4)),
            (std::vector<std::uint8_t>{255, 128}));
  EXPECT_EQ(greyOf("P2 3 1 1\n0 1 1\n"), (std::vector<std::uint8_t>{0, 255, 255}));
}

TEST(ImageMap, ThresholdAndGoalValue) {
  GreyImage img{3, 2, {0, 127, 128, 200, 200, 255}, {}};
  MapReadOptions opt;
  opt.goal_value = 200;
  const OccupancyMap m = imageToMap(img, opt);
  const Occupancy F = Occupancy::Free, X = Occupancy::Obstacle;
  EXPECT_EQ(m.cells.values(), (std::vector<Occupancy>{X, X, F, F, F, F}));
  EXPECT_EQ(m.goals, (std::vector<Cell>{{0, 1}, {1, 1}}));
  // A goal value below the threshold still makes goal (free) cells.
  opt.goal_value = 0;
  const OccupancyMap z = imageToMap(img, opt);
  EXPECT_EQ(z.goals, (std::vector<Cell>{{0, 0}}));
  EXPECT_EQ(z.cells(0, 0), F);
  opt.goal_value = 256;
  EXPECT_THROW(opt.validate(), InputError);
  opt.goal_value.reset();
  opt.obstacle_threshold = -1;
  EXPECT_THROW(opt.validate(), InputError);
}

TEST(ImageMap, PgmFileThroughReadMapWithUpperCaseExtension) {
  TempDir dir("image");
  spit(dir / "m.PGM", "P2 2 2 255\n0 150\n255 150\n");
  MapReadOptions opt;
  opt.goal_value = 255;
  const OccupancyMap m = readMap(dir / "m.PGM", opt);
  const MapCounts n = countCells(m);
  EXPECT_EQ(n.obstacle, 1);
  EXPECT_EQ(n.free, 2);
  EXPECT_EQ(n.goal, 1);
  EXPECT_EQ(m.goals, (std::vector<Cell>{{0, 1}}));
}

}  // namespace
}  // namespace hbvp::io
