#pragma once
// Helpers shared by the I/O tests: file access, a scratch directory, and a minimal PNG
// builder (stored, uncompressed deflate) so tests can make PNGs the readers have never seen.
#include <png.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hbvp::io::testing {

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A fresh scratch directory, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ =
        std::filesystem::temp_directory_path() / ("hbvp-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::uint32_t crc32(const std::string& bytes, std::size_t begin, std::size_t end) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = begin; i < end; ++i) {
    c ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

inline void putBe32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((v >> s) & 0xff);
}

inline void appendChunk(std::string& png, const char* type, const std::string& data) {
  putBe32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png.size();
  png += type;
  png += data;
  putBe32(png, crc32(png, start, png.size()));
}

/// Recomputes the CRC of every chunk (after a deliberate edit of a chunk's data).
inline void fixPngCrcs(std::string& png) {
  std::size_t p = 8;
  while (p + 12 <= png.size()) {
    const std::uint32_t len = (std::uint32_t{static_cast<unsigned char>(png[p])} << 24) |
                              (std::uint32_t{static_cast<unsigned char>(png[p + 1])} << 16) |
                              (std::uint32_t{static_cast<unsigned char>(png[p + 2])} << 8) |
                              static_cast<unsigned char>(png[p + 3]);
    if (len > png.size() - p - 12) return;
    const std::uint32_t crc = crc32(png, p + 4, p + 8 + len);
    for (int i = 0; i < 4; ++i)
      png[p + 8 + len + i] = static_cast<char>((crc >> (24 - 8 * i)) & 0xff);
    p += 12 + len;
  }
}

/// PNG with 8-bit samples: colour_type 0 (grey, 1 channel), 4 (grey+alpha), 2 (RGB),
/// 6 (RGBA). `samples` holds width * height * channels bytes, row 0 first.
inline std::string makePng(int width, int height, int colour_type,
                           const std::vector<std::uint8_t>& samples) {
  const int channels = colour_type == 0 ? 1 : colour_type == 4 ? 2 : colour_type == 2 ? 3 : 4;
  std::string raw;  // filter byte 0 + row
  for (int y = 0; y < height; ++y) {
    raw += '\0';
    for (int i = 0; i < width * channels; ++i)
      raw += static_cast<char>(samples[static_cast<std::size_t>(y) * width * channels + i]);
  }
  // zlib stream of stored blocks (at most 65535 bytes each) and an Adler-32 trailer.
  std::string z = "\x78\x01";
  for (std::size_t p = 0; p < raw.size() || p == 0; p += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - p);
    z += static_cast<char>(p + n >= raw.size() ? 1 : 0);
    z += static_cast<char>(n & 0xff);
    z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xff);
    z += static_cast<char>((~n >> 8) & 0xff);
    z += raw.substr(p, n);
    if (raw.empty()) break;
  }
  std::uint32_t a = 1, b = 0;
  for (char ch : raw) {
    a = (a + static_cast<unsigned char>(ch)) % 65521;
    b = (b + a) % 65521;
  }
  putBe32(z, (b << 16) | a);

  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  putBe32(ihdr, static_cast<std::uint32_t>(width));
  putBe32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += static_cast<char>(8);
  ihdr += static_cast<char>(colour_type);
  ihdr += std::string(3, '\0');  // compression, filter, interlace
  appendChunk(png, "IHDR", ihdr);
  appendChunk(png, "IDAT", z);
  appendChunk(png, "IEND", "");
  return png;
}

/// Encodes with libpng itself (test-side), to cover layouts the stored-deflate builder cannot
/// make: palette, 1-bit and 16-bit grey, Adam7 interlacing. `rows` hold packed samples.
inline std::string encodeWithLibpng(int w, int h, int bit_depth, int colour_type, bool interlace,
                                    const std::vector<std::string>& rows,
                                    const std::vector<png_color>& palette = {}) {
  std::string out;
  std::vector<png_bytep> ptrs;
  for (const std::string& r : rows)
    ptrs.push_back(reinterpret_cast<png_bytep>(const_cast<char*>(r.data())));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {  // C++ objects all exist before this point
    png_destroy_write_struct(&png, &info);
    return {};
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, w, h, bit_depth, colour_type,
               interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  png_set_rows(png, info, ptrs.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace hbvp::io::testing
