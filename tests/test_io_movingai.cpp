// Moving AI .map and .scen readers on every Moving AI file in shared/maps. Expected counts
// are computed here from the raw text, independently of the reader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"

namespace hbvp::io {
namespace {

const std::string kDir = std::string(HBVP_SHARED_DIR) + "/maps/movingai/";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RawCounts {
  int width = -1, height = -1;
  std::int64_t passable = 0, blocked = 0, rows = 0;
};

/// Independent count: header numbers via istringstream, then every character after the
/// "map" line that is not CR/LF, classified by the Moving AI rules.
RawCounts countRaw(const std::string& text) {
  RawCounts c;
  std::istringstream in(text);
  std::string word;
  while (in >> word && word != "map") {
    if (word == "height") in >> c.height;
    if (word == "width") in >> c.width;
  }
  const std::size_t body = text.find("map", text.find("width")) + 3;
  bool in_row = false;
  for (std::size_t i = body; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n' || ch == '\r') {
      in_row = false;
      continue;
    }
    if (!in_row) ++c.rows, in_row = true;
    if (ch == '.' || ch == 'G' || ch == 'S')
      ++c.passable;
    else
      ++c.blocked;
  }
  return c;
}

struct MapCase {
  const char* file;
  std::int64_t readme_passable;  // README.md table
  std::size_t scen_rows;         // README.md table
};

class MovingAiFiles : public ::testing::TestWithParam<MapCase> {};

TEST_P(MovingAiFiles, SizesAndCountsMatchTheRawText) {
  const MapCase mc = GetParam();
  const std::string path = kDir + mc.file;
  const RawCounts raw = countRaw(slurp(path));
  const OccupancyMap map = readMap(path);
  EXPECT_EQ(map.width(), raw.width);
  EXPECT_EQ(map.height(), raw.height);
  EXPECT_EQ(raw.rows, raw.height);
  const MapCounts n = countCells(map);
  EXPECT_EQ(n.free, raw.passable);
  EXPECT_EQ(n.obstacle, raw.blocked);
  EXPECT_EQ(n.unknown, 0);
  EXPECT_EQ(n.goal, 0);
  EXPECT_TRUE(map.goals.empty());
  EXPECT_FALSE(map.geometry.has_value());
  EXPECT_EQ(n.free, mc.readme_passable);
}

TEST_P(MovingAiFiles, ScenarioRowsMatchTheRawText) {
  const MapCase mc = GetParam();
  const std::string path = kDir + mc.file + std::string(".scen");
  const std::string text = slurp(path);
  const std::vector<ScenarioRow> rows = readScenario(path);
  EXPECT_EQ(rows.size(), mc.scen_rows);
  // Row count from the raw text: non-empty lines after the version line.
  std::istringstream lines(text);
  std::string line, first_row;
  std::getline(lines, line);
  std::size_t count = 0;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (count++ == 0) first_row = line;
  }
  EXPECT_EQ(rows.size(), count);
  ASSERT_FALSE(rows.empty());

  std::istringstream f(first_row);
  ScenarioRow want;
  f >> want.bucket >> want.map >> want.map_width >> want.map_height >> want.start.x >>
      want.start.y >> want.goal.x >> want.goal.y >> want.optimal_length;
  ASSERT_TRUE(f);
  EXPECT_EQ(rows[0].bucket, want.bucket);
  EXPECT_EQ(rows[0].map, want.map);
  EXPECT_EQ(rows[0].map_width, want.map_width);
  EXPECT_EQ(rows[0].map_height, want.map_height);
  EXPECT_EQ(rows[0].start, want.start);
  EXPECT_EQ(rows[0].goal, want.goal);
  EXPECT_DOUBLE_EQ(rows[0].optimal_length, want.optimal_length);

  // Every start and goal is on a passable cell of the map (README, "Checks done").
  const OccupancyMap map = readMovingAiMap(kDir + mc.file);
  for (const ScenarioRow& r : rows) {
    ASSERT_EQ(r.map_width, map.width());
    ASSERT_EQ(r.map_height, map.height());
    ASSERT_EQ(map.at(r.start), Occupancy::Free) << r.start.x << "," << r.start.y;
    ASSERT_EQ(map.at(r.goal), Occupancy::Free) << r.goal.x << "," << r.goal.y;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, MovingAiFiles,
                         ::testing::Values(MapCase{"maze512-1-0.map", 131071, 12120},
                                           MapCase{"8room_000.map", 206642, 2140},
                                           MapCase{"random512-10-0.map", 235900, 1780},
                                           MapCase{"arena2.map", 24311, 910},
                                           MapCase{"Berlin_0_512.map", 196667, 1870},
                                           MapCase{"AR0500SR.map", 29160, 200},
                                           MapCase{"Milan_1_1024.map", 795765, 200}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(MovingAiMap, BerlinCrlfWithoutFinalNewlineEqualsLfVersion) {
  const std::string crlf = slurp(kDir + "Berlin_0_512.map");
  ASSERT_NE(crlf.find("\r\n"), std::string::npos);  // the quirk this test is about
  ASSERT_NE(crlf.back(), '\n');
  std::string lf;
  for (char c : crlf)
    if (c != '\r') lf += c;
  lf += "\n\n\n";  // extra trailing blank lines are fine
  const OccupancyMap a = parseMovingAiMap(crlf, "crlf");
  const OccupancyMap b = parseMovingAiMap(lf, "lf");
  EXPECT_EQ(a.cells, b.cells);
}

TEST(MovingAiMap, SymbolsAndLayout) {
  const std::string text = "type octile\nheight 2\nwidth 4\nmap\n.GS@\nOTW.\n";
  const OccupancyMap m = parseMovingAiMap(text, "inline");
  ASSERT_EQ(m.width(), 4);
  ASSERT_EQ(m.height(), 2);
  const Occupancy F = Occupancy::Free, X = Occupancy::Obstacle;
  const std::vector<Occupancy> want = {F, F, F, X, X, X, X, F};
  EXPECT_EQ(m.cells.values(), want);
  // Row 0 is the file's first map row; (x, y) = (column, row).
  EXPECT_EQ(m.at({3, 0}), X);
  EXPECT_EQ(m.at({3, 1}), F);
  EXPECT_EQ(m.at({4, 0}), X);  // outside the map
}

TEST(MovingAiMap, WidthBeforeHeightIsAccepted) {
  const OccupancyMap m = parseMovingAiMap("type octile\nwidth 3\nheight 1\nmap\n.@.", "x");
  EXPECT_EQ(m.width(), 3);
  EXPECT_EQ(m.height(), 1);
}

TEST(MovingAiMap, BadCharacterNamesLineAndColumn) {
  try {
    parseMovingAiMap("type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", "bad.map");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.map:6:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
}

TEST(Scenario, ParsesTabRowsAndCrlf) {
  const auto rows =
      parseScenario("version 1\r\n3\ta.map\t10\t8\t1\t2\t9\t7\t12.5\r\n\r\n", "s.scen");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].bucket, 3);
  EXPECT_EQ(rows[0].map, "a.map");
  EXPECT_EQ(rows[0].start, (Cell{1, 2}));
  EXPECT_EQ(rows[0].goal, (Cell{9, 7}));
  EXPECT_DOUBLE_EQ(rows[0].optimal_length, 12.5);
}

TEST(Scenario, StartOutsideTheMapIsRejected) {
  EXPECT_THROW(parseScenario("version 1\n0\ta.map\t10\t8\t10\t2\t9\t7\t1\n", "s"), InputError);
}

}  // namespace
}  // namespace hbvp::io
