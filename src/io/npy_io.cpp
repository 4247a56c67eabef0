// NumPy .npy files, format version 1.0: magic "\x93NUMPY", version 1 0, a little-endian
// uint16 header length, a Python dict literal padded with spaces to a multiple of 64 bytes
// and ended by '\n', then the raw little-endian float64 data in C (row-major) order.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/io/writers.hpp"
#include "io/atomic_file.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLen = 6;

void putLittleEndian(double v, char* out) {
  std::uint64_t u = std::bit_cast<std::uint64_t>(v);
  for (int b = 0; b < 8; ++b) out[b] = static_cast<char>((u >> (8 * b)) & 0xff);
}

double getLittleEndian(const char* in) {
  std::uint64_t u = 0;
  for (int b = 0; b < 8; ++b) u |= std::uint64_t{static_cast<unsigned char>(in[b])} << (8 * b);
  return std::bit_cast<double>(u);
}

/// Value of `key` in the header dict: the text after "'key':" up to the next ',' at depth 0
/// (or the closing brace).
std::string_view dictValue(std::string_view dict, std::string_view key) {
  std::string quotedKey(1, '\'');
  quotedKey.append(key);
  quotedKey.push_back('\'');
  std::size_t p = dict.find(quotedKey);
  if (p == std::string_view::npos) return {};
  p = dict.find(':', p + quotedKey.size());
  if (p == std::string_view::npos) return {};
  ++p;
  int depth = 0;
  std::size_t e = p;
  for (; e < dict.size(); ++e) {
    const char c = dict[e];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if ((c == ',' && depth == 0) || (c == '}' && depth <= 0)) break;
  }
  return detail::trim(dict.substr(p, e - p));
}

}  // namespace

void writeNpy(const std::filesystem::path& file, const Grid<double>& values) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                     std::to_string(values.height()) + ", " + std::to_string(values.width()) +
                     "), }";
  // magic(6) + version(2) + length(2) + dict + padding + '\n' = multiple of 64.
  const std::size_t unpadded = kMagicLen + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string out(kMagic, kMagicLen);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>(dict.size() >> 8);
  out += dict;
  const std::size_t header = out.size();
  out.resize(header + values.size() * 8);
  for (std::size_t i = 0; i < values.size(); ++i)
    putLittleEndian(values.values()[i], out.data() + header + 8 * i);
  detail::writeFileAtomic(file, out);
}

Grid<double> readNpy(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string b = readFileBytes(file);
  if (b.size() < 10 || std::memcmp(b.data(), kMagic, kMagicLen) != 0)
    detail::failAtByte(name, 0, "expected the .npy magic \\x93NUMPY");
  const unsigned major = static_cast<unsigned char>(b[6]);
  std::size_t len = 0, start = 0;
  if (major == 1) {
    len = static_cast<unsigned char>(b[8]) | (std::size_t{static_cast<unsigned char>(b[9])} << 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (b.size() < 12) detail::failAtByte(name, 8, "truncated .npy header");
    for (int i = 0; i < 4; ++i) len |= std::size_t{static_cast<unsigned char>(b[8 + i])} << (8 * i);
    start = 12;
  } else {
    detail::failAtByte(name, 6,
                       "expected .npy format version 1, 2 or 3, found " + std::to_string(major));
  }
  if (len > b.size() - start) detail::failAtByte(name, start, "truncated .npy header");
  const std::string_view dict(b.data() + start, len);
  if (dictValue(dict, "descr") != "'<f8'")
    detail::failAtByte(name, start, "expected descr '<f8' (little-endian float64)");
  if (dictValue(dict, "fortran_order") != "False")
    detail::failAtByte(name, start, "expected fortran_order False");
  std::string_view shape = dictValue(dict, "shape");
  // "(H, W)" -> two integers.
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')')
    detail::failAtByte(name, start, "expected a 2-D shape (height, width)");
  shape = shape.substr(1, shape.size() - 2);
  const std::size_t comma = shape.find(',');
  const auto h = comma == std::string_view::npos
                     ? std::nullopt
                     : detail::parseInt(detail::trim(shape.substr(0, comma)));
  const auto w = comma == std::string_view::npos
                     ? std::nullopt
                     : detail::parseInt(detail::trim(shape.substr(comma + 1)));
  if (!h || !w || *h < 0 || *w < 0 || *h > kMaxCells || *w > kMaxCells || *h * *w > kMaxCells)
    detail::failAtByte(
        name, start,
        "expected a 2-D shape (height, width) of at most " + std::to_string(kMaxCells) + " cells");
  const std::size_t data = start + len;
  const std::size_t n = static_cast<std::size_t>(*h * *w);
  if (b.size() - data != n * 8)
    detail::failAtByte(name, data,
                       "expected " + std::to_string(n * 8) + " bytes of float64 data, found " +
                           std::to_string(b.size() - data));
  Grid<double> g(static_cast<int>(*w), static_cast<int>(*h));
  for (std::size_t i = 0; i < n; ++i) g.values()[i] = getLittleEndian(b.data() + data + 8 * i);
  return g;
}

}  // namespace hbvp::io
