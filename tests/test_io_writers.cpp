// Result writers: .npy round trip and header bytes, paths CSV, field PNG (size, colours,
// re-readable), atomic replacement and clean failure.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/io/writers.hpp"
#include "hbvp/problem.hpp"
#include "test_io_support.hpp"

namespace hbvp::io {
namespace {

using testing::slurp;
using testing::spit;
using testing::TempDir;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::filesystem::path> listDir(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path());
  return out;
}

TEST(Npy, RoundTripAndHeaderBytes) {
  TempDir dir("npy");
  Grid<double> g(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) g(x, y) = x + 10.0 * y + 0.125;
  g(4, 2) = -kInf;
  g(0, 1) = -1e-300;
  const auto file = dir / "f.npy";
  writeNpy(file, g);
  const std::string b = slurp(file);

  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(b[6], '\x01');  // version 1.0
  EXPECT_EQ(b[7], '\x00');
  const std::size_t len = static_cast<unsigned char>(b[8]) |
                          (static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8);
  EXPECT_EQ((10 + len) % 64, 0u);
  const std::string dict = b.substr(10, len);
  EXPECT_EQ(dict.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 5), }", 0), 0u)
      << dict;
  EXPECT_EQ(dict.back(), '\n');
  ASSERT_EQ(b.size(), 10 + len + 15 * 8);
  // Row-major, little-endian float64: element (x=1, y=2) is at flat index 11.
  std::uint64_t u = 0;
  for (int i = 0; i < 8; ++i)
    u |= std::uint64_t{static_cast<unsigned char>(b[10 + len + 11 * 8 + i])} << (8 * i);
  EXPECT_EQ(std::bit_cast<double>(u), 21.125);

  const Grid<double> back = readNpy(file);
  EXPECT_EQ(back, g);
  EXPECT_TRUE(std::isinf(back(4, 2)) && back(4, 2) < 0);
}

TEST(Npy, ReadRejectsOtherLayouts) {
  TempDir dir("npy-bad");
  Grid<double> g(2, 2, 1.0);
  writeNpy(dir / "ok.npy", g);
  std::string b = slurp(dir / "ok.npy");
  std::string f4 = b;
  f4.replace(f4.find("<f8"), 3, "<f4");
  spit(dir / "f4.npy", f4);
  EXPECT_THROW(readNpy(dir / "f4.npy"), InputError);
  std::string fortran = b;
  fortran.replace(fortran.find("False"), 5, "True ");
  spit(dir / "fortran.npy", fortran);
  EXPECT_THROW(readNpy(dir / "fortran.npy"), InputError);
  spit(dir / "short.npy", b.substr(0, b.size() - 1));
  EXPECT_THROW(readNpy(dir / "short.npy"), InputError);
  spit(dir / "junk.npy", "not numpy");
  EXPECT_THROW(readNpy(dir / "junk.npy"), InputError);
}

TEST(PathsCsv, CellsAndWorldCoordinates) {
  TempDir dir("csv");
  const std::vector<std::vector<GridPoint>> paths = {{{0, 3}, {1.5, 2.25}}, {{2, 0}}};
  writePathsCsv(dir / "p.csv", paths, std::nullopt, 4);
  EXPECT_EQ(slurp(dir / "p.csv"), "path,index,x,y\n0,0,0,3\n0,1,1.5,2.25\n1,0,2,0\n");

  // resolution 0.5, origin (1, 2): cell (0, 3) of a 4-row map is the lower-left cell, whose
  // centre is half a cell from the origin: (1.25, 2.25). Row 0 is the top: y grows upwards.
  MapGeometry geo{0.5, {1.0, 2.0, 0.0}};
  writePathsCsv(dir / "w.csv", paths, geo, 4);
  EXPECT_EQ(slurp(dir / "w.csv"),
            "path,index,x,y,wx,wy\n0,0,0,3,1.25,2.25\n0,1,1.5,2.25,2,2.625\n1,0,2,0,2.25,3.75\n");
}

/// A fake field for rendering: ln q = -0.05 * (4-connected BFS distance to the goals).
Field bfsField(const Problem& p) {
  Field f{Grid<double>(p.width(), p.height(), -kInf)};
  std::deque<Cell> queue;
  for (int y = 0; y < p.height(); ++y)
    for (int x = 0; x < p.width(); ++x)
      if (p.nodes(x, y) == Node::Goal) f.log_q(x, y) = 0.0, queue.push_back({x, y});
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (Cell d : {Cell{1, 0}, Cell{-1, 0}, Cell{0, 1}, Cell{0, -1}}) {
      const Cell n{c.x + d.x, c.y + d.y};
      if (p.at(n) != Node::Free || f.log_q[n] != -kInf) continue;
      f.log_q[n] = f.log_q[c] - 0.05;
      queue.push_back(n);
    }
  }
  return f;
}

TEST(FieldPng, RendersARealMapAndReadsBack) {
  TempDir dir("png");
  const OccupancyMap map = readMap(std::string(HBVP_SHARED_DIR) + "/maps/movingai/arena2.map");
  const std::vector<Cell> goal = {{140, 100}};
  ASSERT_EQ(map.at(goal[0]), Occupancy::Free);
  const Problem problem = makeProblem(map, goal);
  const Field field = bfsField(problem);
  std::vector<RenderPath> paths(1);
  for (int i = 0; i <= 20; ++i) paths[0].points.push_back({140.0 - i, 96.0});  // not over the goal
  paths[0].rgb = 0xff0000;
  RenderOptions opt;
  opt.arrows = true;
  const auto file = dir / "field.png";
  writeFieldPng(file, map, problem, field, paths, opt);

  const int s = renderScale(map.width(), map.height(), opt);
  EXPECT_EQ(s, 4);  // 281 x 209 cells: 1024 / 281 rounds to 4
  const GreyImage img = decodePng(slurp(file), file.string());
  EXPECT_EQ(img.width, map.width() * s);
  EXPECT_EQ(img.height, map.height() * s);
  EXPECT_TRUE(img.alpha.empty());
  auto grey = [&](int cx, int cy) {  // pixel at the centre of cell (cx, cy)
    return img.grey[static_cast<std::size_t>(cy * s + s / 2) * img.width + cx * s + s / 2];
  };
  // An obstacle cell is near-black; the goal (magenta) is mid-grey in luminance.
  const Cell wall = [&] {
    for (int i = 0;; ++i)
      if (problem.nodes.values()[i] == Node::Obstacle) return problem.nodes.cellAt(i);
  }();
  EXPECT_LT(grey(wall.x, wall.y), 40);
  EXPECT_GT(grey(goal[0].x, goal[0].y), 60);
  EXPECT_NE(grey(goal[0].x, goal[0].y), grey(wall.x, wall.y));

  // Without the map: same size, fixed scale honoured.
  RenderOptions two;
  two.scale = 2;
  writeFieldPng(dir / "two.png", problem, field, {}, two);
  const GreyImage img2 = decodePng(slurp(dir / "two.png"), "two.png");
  EXPECT_EQ(img2.width, map.width() * 2);
  EXPECT_EQ(img2.height, map.height() * 2);
  // Paths far outside the map, or with non-finite points, are clipped, not a crash.
  std::vector<RenderPath> wild(1);
  wild[0].points = {{-1e300, 5}, {1e300, 7}, {kInf, 0}, {3, std::nan("")}, {10, 10}};
  writeFieldPng(dir / "wild.png", problem, field, wild, two);
  EXPECT_EQ(decodePng(slurp(dir / "wild.png"), "wild.png").width, map.width() * 2);
  // Readable through readMap as a plain image, too.
  EXPECT_EQ(readMap(dir / "two.png").width(), map.width() * 2);
}

TEST(FieldPng, RejectsMismatchedFieldAndBadOptions) {
  TempDir dir("png-bad");
  OccupancyMap m;
  m.cells = Grid<Occupancy>(4, 3, Occupancy::Free);
  const std::vector<Cell> goal = {{0, 0}};
  const Problem p = makeProblem(m, goal);
  Field wrong{Grid<double>(3, 3, 0.0)};
  EXPECT_THROW(writeFieldPng(dir / "x.png", p, wrong, {}), InputError);
  RenderOptions bad;
  bad.scale = -1;
  EXPECT_THROW(writeFieldPng(dir / "x.png", p, Field{Grid<double>(4, 3, 0.0)}, {}, bad),
               InputError);
  EXPECT_TRUE(listDir(dir.path()).empty());
}

TEST(Atomic, MissingDirectoryThrowsAndLeavesNothing) {
  TempDir dir("atomic");
  const auto target = dir / "no" / "such" / "dir" / "f.npy";
  try {
    writeNpy(target, Grid<double>(2, 2, 0.0));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listDir(dir.path()).empty());
  const std::vector<std::vector<GridPoint>> paths = {{{0, 0}}};
  EXPECT_THROW(writePathsCsv(dir / "missing" / "p.csv", paths, std::nullopt, 1), Error);
  EXPECT_TRUE(listDir(dir.path()).empty());
}

TEST(Atomic, FailedRenameRemovesTheTemporary) {
  TempDir dir("atomic2");
  // The target is a non-empty directory: the temporary is written, the rename fails.
  std::filesystem::create_directories(dir / "taken" / "child");
  EXPECT_THROW(writeNpy(dir / "taken", Grid<double>(2, 2, 0.0)), Error);
  const auto entries = listDir(dir.path());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].filename(), "taken");
}

TEST(Atomic, ReplacesAnExistingFileWhole) {
  TempDir dir("atomic3");
  spit(dir / "p.csv", std::string(10000, 'x'));
  const std::vector<std::vector<GridPoint>> paths = {{{1, 2}}};
  writePathsCsv(dir / "p.csv", paths, std::nullopt, 3);
  EXPECT_EQ(slurp(dir / "p.csv"), "path,index,x,y\n0,0,1,2\n");
  EXPECT_EQ(listDir(dir.path()).size(), 1u);
}

}  // namespace
}  // namespace hbvp::io
