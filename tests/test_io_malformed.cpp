// Malformed inputs: each must give one clear InputError line naming the file, the place
// (line, or byte offset for binary formats) and what was expected. The inputs are written
// to a scratch directory here.
#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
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

class Malformed : public ::testing::Test {
 protected:
  TempDir dir{"malformed"};

  std::string file(const std::string& name, const std::string& bytes) {
    spit(dir / name, bytes);
    return (dir / name).string();
  }

  /// readMap(file) must throw InputError whose one-line message holds every fragment.
  void expectError(const std::string& name, const std::string& bytes,
                   std::initializer_list<std::string> fragments, std::string prefix = "") {
    const std::string path = file(name, bytes);
    if (prefix.empty()) prefix = path;
    try {
      readMap(path);
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "message should start with " << prefix << ": " << msg;
      for (const std::string& f : fragments)
        EXPECT_NE(msg.find(f), std::string::npos) << "missing '" << f << "' in: " << msg;
    }
  }
};

const std::string kHeader = "type octile\nheight 3\nwidth 4\nmap\n";

TEST_F(Malformed, EmptyFiles) {
  expectError("e.map", "", {"e.map:1: expected 'type octile', found an empty file"});
  expectError("e.pgm", "", {"e.pgm: byte 0: expected PGM magic", "found an empty file"});
  expectError("e.png", "", {"e.png: byte 0: expected the PNG signature", "an empty file"});
  expectError("e.yaml", "", {"e.yaml:1: expected a YAML mapping", "an empty document"});
  EXPECT_THROW(parseScenario("", "e.scen"), InputError);
}

TEST_F(Malformed, TruncatedRows) {
  expectError("missing.map", kHeader + "....\n....\n",
              {"missing.map:7: expected map row 3 of 3 with 4 characters, found end of file"});
  expectError("short.map", kHeader + "....\n...\n....\n",
              {"short.map:6: expected map row 2 of 3 with 4 characters, found 3 characters"});
  expectError("long.map", kHeader + "....\n.....\n....\n", {"long.map:6:", "found 5 characters"});
}

TEST_F(Malformed, WrongHeaders) {
  expectError("h1.map", "type octle\nheight 1\nwidth 1\nmap\n.\n",
              {"h1.map:1: expected 'type octile', found 'type octle'"});
  expectError("h2.map", "type octile\nheight 1\nwidth 1\n.\n",
              {"h2.map:4: expected 'height H', 'width W' or 'map', found '.'"});
  expectError("h3.map", "type octile\nheight 1\nmap\n.\n",
              {"h3.map:3: expected 'height H' and 'width W' before 'map'"});
  expectError("h4.pgm", "P6 1 1 255\n\xff\xff\xff",
              {"h4.pgm: byte 0: expected PGM magic 'P5' or 'P2', found 'P6'"});
  expectError("h5.map", kHeader + "....\n....\n....\nextra\n",
              {"h5.map:8: expected end of file after 3 map rows, found 'extra'"});
  try {
    parseScenario("version 2\n", "v.scen");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("v.scen:1: expected 'version 1', found 'version 2'"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(Malformed, AbsurdDimensions) {
  expectError("tall.map", "type octile\nheight 2000000000\nwidth 4\nmap\n",
              {"tall.map:2: expected a height between 1 and 67108864, found '2000000000'"});
  expectError("big.map", "type octile\nheight 10000\nwidth 10000\nmap\n",
              {"big.map:4: expected width * height at most 67108864 cells", "10000 x 10000"});
  expectError("tall.pgm", "P5 4 2000000000 255\n",
              {"tall.pgm: byte 5: expected height in [1, 67108864], found '2000000000'"});
  expectError("big.pgm", "P5 10000 10000 255\n", {"big.pgm: byte", "at most 67108864"});
  // PNG with a valid CRC but height 2000000000 (set in IHDR, CRC recomputed).
  std::string png = makePng(2, 2, 0, {0, 0, 0, 0});
  const unsigned h = 2000000000u;
  for (int i = 0; i < 4; ++i) png[20 + i] = static_cast<char>((h >> (24 - 8 * i)) & 0xff);
  testing::fixPngCrcs(png);
  expectError("tall.png", png,
              {"tall.png: byte 16: expected width * height at most", "2 x 2000000000"});
  std::string wide = makePng(2, 2, 0, {0, 0, 0, 0});
  const unsigned side = 9000u;  // 9000 x 9000 > kMaxCells, within libpng's own limits
  for (int i = 0; i < 4; ++i) {
    wide[16 + i] = static_cast<char>((side >> (24 - 8 * i)) & 0xff);
    wide[20 + i] = static_cast<char>((side >> (24 - 8 * i)) & 0xff);
  }
  testing::fixPngCrcs(wide);
  expectError("wide.png", wide,
              {"wide.png: byte 16: expected width * height at most 67108864", "9000 x 9000"});
  EXPECT_THROW(parseScenario("version 1\n0\ta.map\t100000\t100000\t0\t0\t1\t1\t2\n", "s"),
               InputError);
}

TEST_F(Malformed, NonNumericFields) {
  expectError("n1.map", "type octile\nheight three\nwidth 4\nmap\n",
              {"n1.map:2: expected a height between 1 and 67108864, found 'three'"});
  expectError("n2.map", "type octile\nheight 3\nwidth -4\nmap\n", {"n2.map:3:", "'-4'"});
  expectError("n3.pgm", "P5 4 x 255\n", {"n3.pgm: byte 5: expected height", "found 'x'"});
  expectError("n4.pgm", "P2 2 1 255\n0 zz\n", {"n4.pgm: byte 13: expected pixel value"});
  try {
    parseScenario("version 1\n0\ta.map\t10\t10\t1\tone\t2\t2\t1.5\n", "n.scen");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("n.scen:2: expected an integer start_y in [0, 9], "
                                         "found 'one'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parseScenario("version 1\n0\ta.map\t10\t10\t1\t1\t2\t2\tnan\n", "s"), InputError);
  EXPECT_THROW(parseScenario("version 1\n0\ta.map\t10\t10\t1\t1\t2\n", "s"), InputError);
  file("m.pgm", "P5 1 1 255\n\xff");
  expectError("n.yaml",
              "image: m.pgm\nresolution: 0.05\norigin: [0, zero, 0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.2\n",
              {"n.yaml:3: expected a number for origin y, found 'zero'"});
}

TEST_F(Malformed, YamlWithoutImage) {
  expectError("noimage.yaml",
              "resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
              "free_thresh: 0.2\n",
              {"noimage.yaml:1: expected the key 'image'"});
  expectError("list.yaml", "- image\n- m.pgm\n",
              {"list.yaml:1: expected a YAML mapping with the key 'image', found a sequence"});
}

TEST_F(Malformed, YamlWhoseImageIsMissing) {
  expectError("gone.yaml",
              "resolution: 0.05\nimage: nowhere.pgm\norigin: [0, 0, 0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.2\n",
              {"gone.yaml:2: expected an existing image file for 'image', found 'nowhere.pgm'"});
}

TEST_F(Malformed, TruncatedPgm) {
  expectError("t.pgm", "P5\n4 4\n255\n0123456789",
              {"t.pgm: byte 21: truncated PGM: expected 16 bytes of pixel data for 4 x 4, "
               "found 10"});
  expectError("t2.pgm", "P2 3 3 255\n0 0 0 0\n", {"t2.pgm: byte", "truncated PGM"});
  expectError("t3.pgm", "P5 4 4", {"t3.pgm: byte 6: expected maxval", "end of file"});
  // Truncated inside a ROS map: the error names the image.
  file("cut.pgm", "P5 4 4 255\n\xff\xff");
  expectError("cut.yaml",
              "image: cut.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.2\n",
              {"cut.pgm: byte 13: truncated PGM"}, (dir / "cut.pgm").string());
}

TEST_F(Malformed, NotAPng) {
  expectError("text.png", "this is not a PNG file at all\n",
              {"text.png: byte 0: expected the PNG signature", "found 'this is '"});
  const std::string real = slurp(std::string(HBVP_SHARED_DIR) + "/maps/epic/umass.png");
  expectError("half.png", real.substr(0, real.size() / 2), {"half.png: byte", "invalid PNG"});
  std::string bad_crc = real;
  bad_crc[28] ^= 1;  // the interlace byte of IHDR: CRC mismatch
  expectError("crc.png", bad_crc, {"crc.png: byte", "invalid PNG", "CRC"});
}

TEST_F(Malformed, UnknownExtensionAndMissingFile) {
  expectError("map.txt", "whatever", {"map.txt: expected a map file ending in .map"});
  try {
    readMap(dir / "absent.map");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.map: cannot open file"), std::string::npos);
  }
}

TEST_F(Malformed, BadCharacterInMap) {
  expectError("c.map", kHeader + "....\n..#.\n....\n",
              {"c.map:6: expected a map character (. G S passable, @ O T W blocked) at column 3, "
               "found '#'"});
  expectError("nul.map", kHeader + "....\n." + std::string(1, '\0') + "..\n....\n",
              {"nul.map:6:", "column 2", "'\\x00'"});
}

}  // namespace
}  // namespace hbvp::io
