#include "hbvp/io/change_file.hpp"

#include <string_view>

#include "hbvp/io/map_reader.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {
namespace {

using detail::failAtLine;
using detail::quoted;

std::vector<std::string_view> splitOn(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(sep, start);
    parts.push_back(s.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

Cell parseCellToken(std::string_view tok, const std::string& name, std::int64_t line) {
  const std::vector<std::string_view> xy = splitOn(tok, ',');
  if (xy.size() == 2) {
    const auto x = detail::parseInt(xy[0]), y = detail::parseInt(xy[1]);
    if (x && y && *x >= -(1LL << 30) && *x < (1LL << 30) && *y >= -(1LL << 30) &&
        *y < (1LL << 30)) {
      return {static_cast<int>(*x), static_cast<int>(*y)};
    }
  }
  failAtLine(name, line, "a cell X,Y (integers)", quoted(tok));
}

}  // namespace

std::vector<EditStep> parseChanges(const std::string& text, const std::string& name) {
  std::vector<EditStep> steps;
  detail::LineCursor cursor(text);
  while (const auto raw = cursor.next()) {
    std::string_view line = *raw;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    if (detail::isBlank(line)) continue;
    EditStep step;
    for (std::string_view part : splitOn(line, ';')) {
      const std::vector<std::string_view> w = words(part);
      if (w.empty()) failAtLine(name, cursor.line(), "an edit KIND X,Y [X2,Y2]", "an empty edit");
      CellEdit e;
      if (w[0] == "free") {
        e.kind = EditKind::Free;
      } else if (w[0] == "obstacle") {
        e.kind = EditKind::Obstacle;
      } else if (w[0] == "unknown") {
        e.kind = EditKind::Unknown;
      } else if (w[0] == "goal") {
        e.kind = EditKind::Goal;
      } else {
        failAtLine(name, cursor.line(), "free, obstacle, unknown or goal", quoted(w[0]));
      }
      if (w.size() < 2 || w.size() > 3) {
        failAtLine(name, cursor.line(), "KIND X,Y [X2,Y2]", quoted(detail::trim(part), 60));
      }
      e.min = parseCellToken(w[1], name, cursor.line());
      e.max = w.size() == 3 ? parseCellToken(w[2], name, cursor.line()) : e.min;
      step.push_back(e);
    }
    steps.push_back(std::move(step));
  }
  if (steps.empty()) failAtLine(name, cursor.lineAfterLast(), "at least one edit step", "none");
  return steps;
}

std::vector<EditStep> readChanges(const std::filesystem::path& file) {
  return parseChanges(readFileBytes(file, std::uintmax_t{64} << 20), file.string());
}

}  // namespace hbvp::io
