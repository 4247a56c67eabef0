// Hand-written PGM (Netpbm greymap) decoder: "P5" (binary) and "P2" (ASCII) with '#' comments
// in the header, maxval 1..65535, samples scaled to 8 bits. ROS map_saver writes P5.
#include <cstdint>
#include <string>
#include <string_view>

#include "hbvp/grid.hpp"
#include "hbvp/io/map_reader.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {
namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

class PgmScanner {
 public:
  PgmScanner(std::string_view bytes, const std::string& name) : b_(bytes), name_(name) {}

  /// Skips whitespace and '#' comments (to end of line).
  void skipSpace() {
    while (pos_ < b_.size()) {
      if (isSpace(b_[pos_])) {
        ++pos_;
      } else if (b_[pos_] == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  /// An unsigned decimal number in [lo, hi]; `what` names it in errors.
  std::int64_t number(const char* what, std::int64_t lo, std::int64_t hi) {
    skipSpace();
    const std::size_t start = pos_;
    std::int64_t v = 0;
    while (pos_ < b_.size() && b_[pos_] >= '0' && b_[pos_] <= '9') {
      if (v <= hi) v = v * 10 + (b_[pos_] - '0');  // stop growing once out of range
      ++pos_;
    }
    const std::string expected = std::string("expected ") + what + " in [" + std::to_string(lo) +
                                 ", " + std::to_string(hi) + "], found ";
    if (pos_ == start)
      detail::failAtByte(name_, start,
                         expected + (start >= b_.size() ? std::string("end of file")
                                                        : detail::quoted(b_.substr(start, 1))));
    if (v < lo || v > hi)
      detail::failAtByte(name_, start, expected + detail::quoted(b_.substr(start, pos_ - start)));
    if (pos_ < b_.size() && !isSpace(b_[pos_]) && b_[pos_] != '#')
      detail::failAtByte(name_, pos_,
                         std::string("expected whitespace after ") + what + ", found " +
                             detail::quoted(b_.substr(pos_, 1)));
    return v;
  }

  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }
  std::string_view bytes() const { return b_; }

 private:
  std::string_view b_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

}  // namespace

GreyImage decodePgm(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2'))
    detail::failAtByte(
        name, 0,
        "expected PGM magic 'P5' or 'P2', found " +
            (bytes.empty() ? std::string("an empty file") : detail::quoted(bytes.substr(0, 2))));
  const bool binary = bytes[1] == '5';
  PgmScanner s(bytes, name);
  s.advance(2);
  if (s.pos() < bytes.size() && !isSpace(bytes[2]) && bytes[2] != '#')
    detail::failAtByte(
        name, 2,
        "expected whitespace after the magic number, found " + detail::quoted(bytes.substr(2, 1)));
  const std::int64_t width = s.number("width", 1, kMaxCells);
  const std::int64_t height = s.number("height", 1, kMaxCells);
  if (width * height > kMaxCells)
    detail::failAtByte(name, s.pos(),
                       "expected width * height at most " + std::to_string(kMaxCells) +
                           " pixels, found " + std::to_string(width) + " x " +
                           std::to_string(height));
  const std::int64_t maxval = s.number("maxval", 1, 65535);
  const std::size_t n = static_cast<std::size_t>(width * height);

  GreyImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  auto scale = [maxval](std::int64_t v) {
    return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
  };

  if (binary) {
    // Exactly one whitespace byte separates maxval from the raster.
    const std::size_t data = s.pos() + 1;
    const std::size_t sample = maxval > 255 ? 2 : 1;
    const std::size_t need = n * sample;
    const std::size_t have = data <= bytes.size() ? bytes.size() - data : 0;
    if (have < need)
      detail::failAtByte(name, bytes.size(),
                         "truncated PGM: expected " + std::to_string(need) +
                             " bytes of pixel data for " + std::to_string(width) + " x " +
                             std::to_string(height) + ", found " + std::to_string(have));
    img.grey.resize(n);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + data);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t v = sample == 2 ? (std::int64_t{p[2 * i]} << 8) | p[2 * i + 1] : p[i];
      if (v > maxval)
        detail::failAtByte(
            name, data + i * sample,
            "pixel value " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
      img.grey[i] = maxval == 255 ? static_cast<std::uint8_t>(v) : scale(v);
    }
  } else {
    // ASCII samples are at least 2 bytes each ("0 "); reject a header that promises more
    // samples than the file could hold before allocating for them.
    if (n > bytes.size() / 2 + 1)
      detail::failAtByte(name, bytes.size(),
                         "truncated PGM: expected " + std::to_string(n) +
                             " ASCII samples, the file is only " + std::to_string(bytes.size()) +
                             " bytes long");
    img.grey.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      s.skipSpace();
      if (s.pos() >= bytes.size())
        detail::failAtByte(name, s.pos(),
                           "truncated PGM: expected " + std::to_string(n) + " samples, found " +
                               std::to_string(i));
      img.grey[i] = scale(s.number("pixel value", 0, maxval));
    }
  }
  return img;
}

}  // namespace hbvp::io
