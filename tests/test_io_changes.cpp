// The replan change file: parsing and its errors.
#include <gtest/gtest.h>

#include <random>

#include "hbvp/error.hpp"
#include "hbvp/io/change_file.hpp"

namespace hbvp {
namespace {

std::string errorOf(const std::string& text) {
  try {
    io::parseChanges(text, "c.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ChangeFile, ParsesStepsEditsAndComments) {
  const auto steps = io::parseChanges(
      "# header\r\nobstacle 1,2 3,4\n\n  free 5,6 ; goal 7,8   # move\nunknown 0,0 0,1", "c.txt");
  ASSERT_EQ(steps.size(), 3u);
  ASSERT_EQ(steps[0].size(), 1u);
  EXPECT_EQ(steps[0][0].kind, EditKind::Obstacle);
  EXPECT_EQ(steps[0][0].min, (Cell{1, 2}));
  EXPECT_EQ(steps[0][0].max, (Cell{3, 4}));
  ASSERT_EQ(steps[1].size(), 2u);
  EXPECT_EQ(steps[1][0].kind, EditKind::Free);
  EXPECT_EQ(steps[1][0].max, (Cell{5, 6}));  // one cell
  EXPECT_EQ(steps[1][1].kind, EditKind::Goal);
  EXPECT_EQ(steps[2][0].kind, EditKind::Unknown);
}

TEST(ChangeFile, ErrorsNameLineAndProblem) {
  EXPECT_NE(errorOf("").find("c.txt:1: expected at least one edit step"), std::string::npos);
  EXPECT_NE(errorOf("# only a comment\n").find("at least one edit step"), std::string::npos);
  EXPECT_NE(errorOf("obstacle 1,2\nwall 1,2\n").find("c.txt:2: expected free, obstacle"),
            std::string::npos);
  EXPECT_NE(errorOf("free 1;2\n").find("c.txt:1:"), std::string::npos);
  EXPECT_NE(errorOf("free x,2\n").find("a cell X,Y"), std::string::npos);
  EXPECT_NE(errorOf("free 1,2 3,4 5,6\n").find("KIND X,Y [X2,Y2]"), std::string::npos);
  EXPECT_NE(errorOf("free 1,2;;\n").find("an empty edit"), std::string::npos);
  EXPECT_NE(errorOf("free 99999999999,2\n").find("a cell X,Y"), std::string::npos);
}

TEST(ChangeFile, RandomMutationsOnlyGiveInputErrors) {
  const std::string seed = "obstacle 10,20 30,40; free 1,1\ngoal 5,5\n# c\nunknown 2,3 4,5\n";
  std::mt19937 rng(1);
  for (int i = 0; i < 3000; ++i) {
    std::string s = seed;
    for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k) {
      const std::size_t at = rng() % (s.size() + 1);
      switch (rng() % 3) {
        case 0:
          s.insert(at, 1, static_cast<char>(rng() % 256));
          break;
        case 1:
          if (at < s.size()) s.erase(at, 1);
          break;
        default:
          if (at < s.size()) s[at] = static_cast<char>(rng() % 256);
          break;
      }
    }
    try {
      io::parseChanges(s, "m.txt");
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace hbvp
