// Fuzz-style robustness test: thousands of seeded random mutations (bit flips, byte edits,
// insertions, deletions, truncations, header-number edits) of real files, or crops of them,
// fed to every parser. Only success or hbvp::InputError (one line) may come out; crashes and
// undefined behaviour are caught by the sanitizer build.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "test_io_support.hpp"

namespace hbvp::io {
namespace {

using testing::slurp;
using testing::spit;
using testing::TempDir;

const std::string kMaps = std::string(HBVP_SHARED_DIR) + "/maps/";

/// Deterministic mutator; uses raw engine output only (distributions differ across
/// standard libraries, the engine does not).
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : rng_() % n; }

  std::string mutate(std::string s, bool png) {
    const int edits = below(2) ? 1 : 2 + static_cast<int>(below(3));
    bool touched_png_data = false;
    for (int e = 0; e < edits; ++e) {
      switch (below(8)) {
        case 0:  // flip one bit
          if (!s.empty()) s[below(s.size())] ^= static_cast<char>(1u << below(8));
          touched_png_data = true;
          break;
        case 1:  // overwrite a byte with an interesting or random value
          if (!s.empty()) s[below(s.size())] = interestingByte();
          touched_png_data = true;
          break;
        case 2: {  // insert a few bytes
          const std::size_t at = below(s.size() + 1);
          std::string ins(1 + below(8), '\0');
          for (char& c : ins) c = interestingByte();
          s.insert(at, ins);
          break;
        }
        case 3:  // delete a range
          if (!s.empty()) {
            const std::size_t at = below(s.size());
            s.erase(at, 1 + below(std::min<std::size_t>(64, s.size() - at)));
          }
          break;
        case 4:  // truncate
          s.resize(below(s.size() + 1));
          break;
        case 5:  // duplicate a slice somewhere else
          if (!s.empty()) {
            const std::size_t at = below(s.size());
            const std::string slice = s.substr(at, 1 + below(32));
            s.insert(below(s.size() + 1), slice);
          }
          break;
        case 6:  // header-number edit: replace a digit run near the start
          editNumber(s);
          break;
        default:  // PNG: edit an IHDR field (and below, re-sign CRCs so libpng looks deeper)
          if (png && s.size() > 29) {
            s[16 + below(13)] = interestingByte();
            touched_png_data = true;
          } else {
            editNumber(s);
          }
          break;
      }
    }
    // Half of the PNG mutants get valid chunk CRCs, so the mutation reaches IHDR checks,
    // zlib and the row filters instead of stopping at the CRC check.
    if (png && touched_png_data && below(2) == 0) testing::fixPngCrcs(s);
    return s;
  }

 private:
  char interestingByte() {
    static constexpr unsigned char kBytes[] = {0,   1,   0x7f, 0x80, 0xff, '\n', '\r', '\t',
                                               ' ', '#', '-',  '0',  '9',  'P',  '.',  '@'};
    return below(2) ? static_cast<char>(kBytes[below(sizeof kBytes)])
                    : static_cast<char>(below(256));
  }

  void editNumber(std::string& s) {
    static const char* kNumbers[] = {
        "0",    "-1",  "1",   "2000000000", "65536", "4294967296", "99999999999999999999",
        "8193", "1e9", "nan", "",           "3.5",   "67108865"};
    const std::size_t limit = std::min<std::size_t>(s.size(), 256);
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i < limit; ++i)
      if (std::isdigit(static_cast<unsigned char>(s[i])) &&
          (i == 0 || !std::isdigit(static_cast<unsigned char>(s[i - 1]))))
        starts.push_back(i);
    if (starts.empty()) return;
    const std::size_t at = starts[below(starts.size())];
    std::size_t end = at;
    while (end < s.size() && std::isdigit(static_cast<unsigned char>(s[end]))) ++end;
    s.replace(at, end - at, kNumbers[below(sizeof kNumbers / sizeof *kNumbers)]);
  }

  std::mt19937_64 rng_;
};

struct Outcome {
  int ok = 0, rejected = 0;
};

/// Runs `parse` on `iterations` mutants of `seed_input`; fails on anything but InputError.
Outcome fuzz(const std::string& what, const std::string& seed_input, bool png, int iterations,
             std::uint64_t seed, const std::function<void(const std::string&)>& parse) {
  Mutator m(seed);
  Outcome out;
  parse(seed_input);  // the unmutated input must parse
  for (int i = 0; i < iterations; ++i) {
    const std::string input = m.mutate(seed_input, png);
    try {
      parse(input);
      ++out.ok;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      if (msg.empty() || msg.find('\n') != std::string::npos)
        ADD_FAILURE() << what << " mutant " << i << ": message is not one line: " << msg;
      ++out.rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << " mutant " << i << " (seed " << seed
                    << "): unexpected exception: " << e.what();
    } catch (...) {
      ADD_FAILURE() << what << " mutant " << i << " (seed " << seed << "): unknown exception";
    }
  }
  std::cout << what << ": " << out.ok << " mutants parsed, " << out.rejected << " rejected\n";
  // Mutations must both pass and fail sometimes, or they are not exercising the parser.
  EXPECT_GT(out.rejected, 0) << what;
  return out;
}

void checkMap(const OccupancyMap& m) {
  ASSERT_EQ(m.cells.size(), static_cast<std::size_t>(m.width()) * m.height());
  for (Cell g : m.goals) ASSERT_TRUE(m.cells.contains(g));
}

/// The top-left w x h corner of a Moving AI map, with its own header.
std::string cropMovingAi(const std::string& text, int w, int h, const char* eol) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && line.rfind("map", 0) != 0) {
  }
  std::string out = std::string("type octile") + eol + "height " + std::to_string(h) + eol +
                    "width " + std::to_string(w) + eol + "map" + eol;
  for (int r = 0; r < h && std::getline(in, line); ++r) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out += line.substr(0, w);
    if (r + 1 < h) out += eol;
  }
  return out;
}

std::string cropPgm(const std::string& p5, int x0, int y0, int w, int h, bool ascii) {
  // The shared PGMs have a simple header: "P5\n[# comment\n]W H\n255\n".
  std::istringstream in(p5);
  std::string magic, tok;
  int width = 0, height = 0, maxval = 0;
  in >> magic;
  while (in >> tok && tok[0] == '#') std::getline(in, tok);
  width = std::stoi(tok);
  in >> height >> maxval;
  in.get();
  const std::size_t data = static_cast<std::size_t>(in.tellg());
  std::string out = std::string(ascii ? "P2" : "P5") + "\n# crop\n" + std::to_string(w) + " " +
                    std::to_string(h) + "\n255\n";
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      const unsigned char v = static_cast<unsigned char>(p5[data + y * width + x]);
      if (ascii)
        out += std::to_string(v) + (x + 1 == x0 + w ? "\n" : " ");
      else
        out += static_cast<char>(v);
    }
  (void)height;
  return out;
}

TEST(Fuzz, MovingAiMaps) {
  const std::string lf = cropMovingAi(slurp(kMaps + "movingai/arena2.map"), 48, 40, "\n");
  const std::string crlf = cropMovingAi(slurp(kMaps + "movingai/Berlin_0_512.map"), 40, 40, "\r\n");
  auto parse = [](const std::string& s) { checkMap(parseMovingAiMap(s, "fuzz.map")); };
  fuzz("arena2 crop", lf, false, 6000, 1, parse);
  fuzz("Berlin crop", crlf, false, 3000, 2, parse);
}

TEST(Fuzz, Scenarios) {
  std::istringstream in(slurp(kMaps + "movingai/arena2.map.scen"));
  std::string text, line;
  for (int i = 0; i < 40 && std::getline(in, line); ++i) text += line + "\n";
  fuzz("arena2 scen", text, false, 6000, 3,
       [](const std::string& s) { (void)parseScenario(s, "fuzz.scen"); });
}

TEST(Fuzz, PgmImages) {
  const std::string tb3 = slurp(kMaps + "ros/turtlebot3_world/map.pgm");
  auto parse = [](const std::string& s) { checkMap(imageToMap(decodePgm(s, "fuzz.pgm"))); };
  fuzz("P5 crop", cropPgm(tb3, 160, 160, 48, 48, false), false, 5000, 4, parse);
  fuzz("P2 crop", cropPgm(tb3, 170, 170, 24, 24, true), false, 3000, 5, parse);
}

TEST(Fuzz, PngImages) {
  MapReadOptions opt;
  opt.goal_value = 255;
  auto parse = [&](const std::string& s) { checkMap(imageToMap(decodePng(s, "fuzz.png"), opt)); };
  fuzz("umass.png", slurp(kMaps + "epic/umass.png"), true, 2500, 6, parse);      // grey
  fuzz("c_space.png", slurp(kMaps + "epic/c_space.png"), true, 1500, 7, parse);  // RGB
  std::vector<std::uint8_t> ga;
  for (int i = 0; i < 32 * 24; ++i) {
    ga.push_back(static_cast<std::uint8_t>(i * 7));
    ga.push_back(static_cast<std::uint8_t>(i % 3 == 0 ? 0 : 255));
  }
  fuzz("grey+alpha png", testing::makePng(32, 24, 4, ga), true, 3000, 8, parse);
  std::vector<std::string> rows(30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) rows[y] += static_cast<char>((x * y) % 7 == 0 ? 0 : 150 + x);
  fuzz("interlaced png", testing::encodeWithLibpng(40, 30, 8, PNG_COLOR_TYPE_GRAY, true, rows),
       true, 1500, 10, parse);
}

TEST(Fuzz, RosYaml) {
  TempDir dir("fuzz");
  const std::string tb3 = slurp(kMaps + "ros/turtlebot3_world/map.pgm");
  spit(dir / "map.pgm", cropPgm(tb3, 160, 160, 32, 32, false));
  const std::string yaml = slurp(kMaps + "ros/turtlebot3_world/map.yaml") + "mode: trinary\n";
  fuzz("turtlebot3 yaml", yaml, false, 5000, 9,
       [&](const std::string& s) { checkMap(parseRosMap(s, "fuzz.yaml", dir.path())); });
}

}  // namespace
}  // namespace hbvp::io
