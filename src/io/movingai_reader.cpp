// Moving AI Lab grid benchmark formats: .map ("type octile" / "height H" / "width W" / "map"
// then H rows of W characters) and .scen ("version 1" then 9-field rows).
#include <array>
#include <climits>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hbvp/io/map_reader.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {
namespace {

using detail::failAtLine;
using detail::found;
using detail::quoted;

/// Cell symbols: '. G S' passable, '@ O T W' blocked, everything else invalid.
enum class Symbol : std::uint8_t { Free, Blocked, Invalid };

constexpr std::array<Symbol, 256> makeSymbolTable() {
  std::array<Symbol, 256> t{};
  for (auto& s : t) s = Symbol::Invalid;
  for (unsigned char c : {'.', 'G', 'S'}) t[c] = Symbol::Free;
  for (unsigned char c : {'@', 'O', 'T', 'W'}) t[c] = Symbol::Blocked;
  return t;
}
constexpr std::array<Symbol, 256> kSymbols = makeSymbolTable();

/// "key value" with any run of spaces/tabs between; value may be empty.
std::pair<std::string_view, std::string_view> splitKey(std::string_view line) {
  line = detail::trim(line);
  const std::size_t sep = line.find_first_of(" \t");
  if (sep == std::string_view::npos) return {line, {}};
  return {line.substr(0, sep), detail::trim(line.substr(sep + 1))};
}

/// Splits a scenario row on tabs (the Moving AI layout); rows without any tab are split on
/// runs of spaces instead, which some hand-made files use.
std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> out;
  const char sep = line.find('\t') != std::string_view::npos ? '\t' : ' ';
  std::size_t pos = 0;
  while (pos <= line.size()) {
    std::size_t end = line.find(sep, pos);
    if (end == std::string_view::npos) end = line.size();
    std::string_view f = detail::trim(line.substr(pos, end - pos));
    if (!(sep == ' ' && f.empty())) out.push_back(f);
    pos = end + 1;
  }
  return out;
}

}  // namespace

OccupancyMap parseMovingAiMap(const std::string& text, const std::string& name) {
  detail::LineCursor lines(text);
  const auto first = lines.next();
  if (!first) failAtLine(name, 1, "'type octile'", "an empty file");
  {
    const auto [key, value] = splitKey(*first);
    if (key != "type" || value != "octile") failAtLine(name, 1, "'type octile'", found(first));
  }

  // "height H" and "width W" (Moving AI writes height first; either order is accepted).
  std::int64_t dims[2] = {-1, -1};  // height, width
  for (;;) {
    const auto line = lines.next();
    if (!line)
      failAtLine(name, lines.lineAfterLast(), "'height H', 'width W' or 'map'", found(line));
    const auto [key, value] = splitKey(*line);
    if (key == "map" && value.empty()) break;
    const int which = key == "height" ? 0 : key == "width" ? 1 : -1;
    if (which < 0) failAtLine(name, lines.line(), "'height H', 'width W' or 'map'", found(line));
    const char* what = which == 0 ? "height" : "width";
    if (dims[which] >= 0)
      failAtLine(name, lines.line(), std::string("a single '") + what + "' line", "a second one");
    const auto v = detail::parseInt(value);
    if (!v || *v < 1 || *v > kMaxCells)
      failAtLine(name, lines.line(),
                 std::string("a ") + what + " between 1 and " + std::to_string(kMaxCells),
                 quoted(value));
    dims[which] = *v;
  }
  const std::int64_t height = dims[0], width = dims[1];
  if (height < 0 || width < 0)
    failAtLine(name, lines.line(), "'height H' and 'width W' before 'map'", "'map'");
  if (width * height > kMaxCells)  // both <= 2^26, so the product fits
    failAtLine(name, lines.line(), "width * height at most " + std::to_string(kMaxCells) + " cells",
               std::to_string(width) + " x " + std::to_string(height));

  // Reads the rows into `out`, or only checks them when `out` is null.
  auto readRows = [&](detail::LineCursor& cursor, Occupancy* out) {
    for (std::int64_t r = 0; r < height; ++r) {
      const auto line = cursor.next();
      const std::string expected_row = "map row " + std::to_string(r + 1) + " of " +
                                       std::to_string(height) + " with " + std::to_string(width) +
                                       " characters";
      if (!line) failAtLine(name, cursor.lineAfterLast(), expected_row, "end of file");
      if (static_cast<std::int64_t>(line->size()) != width)
        failAtLine(name, cursor.line(), expected_row, std::to_string(line->size()) + " characters");
      for (std::size_t c = 0; c < line->size(); ++c) {
        const Symbol s = kSymbols[static_cast<unsigned char>((*line)[c])];
        if (s == Symbol::Invalid)
          failAtLine(name, cursor.line(),
                     "a map character (. G S passable, @ O T W blocked) at column " +
                         std::to_string(c + 1),
                     quoted(line->substr(c, 1)));
        if (out) *out++ = s == Symbol::Free ? Occupancy::Free : Occupancy::Obstacle;
      }
    }
  };
  // A header promising more cells than there are bytes left cannot be satisfied: find the
  // exact error without allocating the grid.
  if (lines.remaining() < static_cast<std::size_t>(width * height)) {
    detail::LineCursor probe = lines;
    readRows(probe, nullptr);
  }
  OccupancyMap map;
  map.cells = Grid<Occupancy>(static_cast<int>(width), static_cast<int>(height));
  readRows(lines, map.cells.data());
  while (const auto line = lines.next()) {
    if (!detail::isBlank(*line))
      failAtLine(name, lines.line(), "end of file after " + std::to_string(height) + " map rows",
                 found(line));
  }
  return map;
}

OccupancyMap readMovingAiMap(const std::filesystem::path& file) {
  return parseMovingAiMap(readFileBytes(file), file.string());
}

std::vector<ScenarioRow> parseScenario(const std::string& text, const std::string& name) {
  detail::LineCursor lines(text);
  const auto first = lines.next();
  if (!first) failAtLine(name, 1, "'version 1'", "an empty file");
  {
    const auto [key, value] = splitKey(*first);
    if (key != "version" || (value != "1" && value != "1.0"))
      failAtLine(name, 1, "'version 1'", found(first));
  }

  std::vector<ScenarioRow> rows;
  while (const auto line = lines.next()) {
    if (detail::isBlank(*line)) continue;
    const std::int64_t ln = lines.line();
    const auto fields = splitFields(*line);
    if (fields.size() != 9)
      failAtLine(name, ln,
                 "9 tab-separated fields (bucket map width height start_x start_y goal_x "
                 "goal_y optimal_length)",
                 std::to_string(fields.size()) + " fields");
    // Integer field in [lo, hi], named in the error.
    auto integer = [&](std::size_t i, const char* what, std::int64_t lo, std::int64_t hi) {
      const auto v = detail::parseInt(fields[i]);
      if (!v || *v < lo || *v > hi)
        failAtLine(name, ln,
                   std::string("an integer ") + what + " in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]",
                   quoted(fields[i]));
      return static_cast<int>(*v);
    };
    ScenarioRow row;
    row.bucket = integer(0, "bucket", 0, INT_MAX);
    if (fields[1].empty()) failAtLine(name, ln, "a map name in field 2", "an empty field");
    row.map = std::string(fields[1]);
    row.map_width = integer(2, "map width", 1, kMaxCells);
    row.map_height = integer(3, "map height", 1, kMaxCells);
    if (static_cast<std::int64_t>(row.map_width) * row.map_height > kMaxCells)
      failAtLine(name, ln, "map width * height at most " + std::to_string(kMaxCells),
                 std::to_string(row.map_width) + " x " + std::to_string(row.map_height));
    row.start.x = integer(4, "start_x", 0, row.map_width - 1);
    row.start.y = integer(5, "start_y", 0, row.map_height - 1);
    row.goal.x = integer(6, "goal_x", 0, row.map_width - 1);
    row.goal.y = integer(7, "goal_y", 0, row.map_height - 1);
    const auto len = detail::parseDouble(fields[8]);
    if (!len || *len < 0.0) failAtLine(name, ln, "a finite optimal_length >= 0", quoted(fields[8]));
    row.optimal_length = *len;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ScenarioRow> readScenario(const std::filesystem::path& file) {
  return parseScenario(readFileBytes(file), file.string());
}

}  // namespace hbvp::io
