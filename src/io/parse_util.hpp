#pragma once
// Internal helpers shared by the text readers: a line cursor that tolerates CRLF and a
// missing final newline, strict number parsing, and one-line error messages.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "hbvp/error.hpp"

namespace hbvp::io::detail {

/// Printable, single-line, length-limited rendering of text for error messages: bytes
/// outside printable ASCII become \xNN.
inline std::string printable(std::string_view s, std::size_t max_len = 160) {
  std::string out;
  std::size_t n = 0;
  for (char ch : s) {
    if (n++ == max_len) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x20 && u < 0x7f) {
      out += ch;
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

/// A token for error messages: printable() in single quotes.
inline std::string quoted(std::string_view s, std::size_t max_len = 24) {
  std::string out(1, '\'');
  out.append(printable(s, max_len));
  out.push_back('\'');
  return out;
}

/// Describes what was found: a quoted token, or "an empty line" / "end of file".
inline std::string found(std::optional<std::string_view> line) {
  if (!line) return "end of file";
  if (line->empty()) return "an empty line";
  return quoted(*line);
}

[[noreturn]] inline void failAtLine(const std::string& name, std::int64_t line,
                                    const std::string& expected, const std::string& what) {
  throw InputError(name + ":" + std::to_string(line) + ": expected " + expected + ", found " +
                   what);
}

[[noreturn]] inline void failAtByte(const std::string& name, std::uint64_t offset,
                                    const std::string& message) {
  throw InputError(name + ": byte " + std::to_string(offset) + ": " + message);
}

/// Splits text into lines; "\n" and "\r\n" both end a line, a final line without a newline
/// still counts. Line numbers are 1-based.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}

  /// The next line without its terminator, or nullopt at end of input.
  std::optional<std::string_view> next() {
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t end = text_.find('\n', pos_);
    std::string_view line =
        end == std::string_view::npos ? text_.substr(pos_) : text_.substr(pos_, end - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_;
    return line;
  }
  /// Number of the line last returned by next().
  std::int64_t line() const { return line_; }
  /// Bytes not yet consumed.
  std::size_t remaining() const { return text_.size() - pos_; }
  /// Number to report for an error at end of input.
  std::int64_t lineAfterLast() const { return line_ + 1; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
};

inline bool isBlank(std::string_view s) {
  for (char ch : s)
    if (ch != ' ' && ch != '\t' && ch != '\r' && ch != '\f' && ch != '\v') return false;
  return true;
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// Strict decimal integer: optional '-', digits only, no overflow of int64.
inline std::optional<std::int64_t> parseInt(std::string_view s) {
  std::int64_t v = 0;
  if (s.empty() || s.front() == '+') return std::nullopt;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

/// Strict finite decimal floating-point number (no inf, no nan, no trailing characters).
inline std::optional<double> parseDouble(std::string_view s) {
  double v = 0.0;
  if (s.empty() || s.front() == '+') return std::nullopt;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace hbvp::io::detail
