// PNG decoding through libpng's C API, from a memory buffer.
//
// libpng reports errors by longjmp. Jumping over C++ frames that own objects with destructors
// is undefined behaviour, so every function that calls setjmp below keeps only trivially
// destructible locals, the libpng callbacks are plain functions that never throw, and C++
// objects (vectors, strings, exceptions) live only in decodePng, which never calls setjmp.
#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "hbvp/grid.hpp"
#include "hbvp/io/map_reader.hpp"
#include "io/parse_util.hpp"

namespace hbvp::io {
namespace {

/// Widest PNG accepted; bounds libpng's own row buffers (at most 8 bytes per pixel).
constexpr png_uint_32 kMaxPngSide = png_uint_32{1} << 20;

struct PngContext {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;  // bytes consumed so far: the offset reported with an error
  char message[200] = {};
};

void onError(png_structp png, png_const_charp msg) noexcept {
  auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
  std::size_t n = 0;
  for (; msg && msg[n] && n + 1 < sizeof ctx->message; ++n) ctx->message[n] = msg[n];
  ctx->message[n] = '\0';
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) noexcept {}  // warnings are not errors here

void readData(png_structp png, png_bytep out, png_size_t len) noexcept {
  auto* ctx = static_cast<PngContext*>(png_get_io_ptr(png));
  if (len > ctx->size - ctx->pos) png_error(png, "unexpected end of file (truncated PNG)");
  std::memcpy(out, ctx->data + ctx->pos, len);
  ctx->pos += len;
}

struct PngLayout {
  png_uint_32 width = 0, height = 0;
  int interlaced = 0;
  int channels = 0;  // after transforms: 1 (grey) or 2 (grey + alpha)
  std::size_t rowbytes = 0;
};

/// Reads the chunks before the image data. Returns false on a libpng error.
bool readInfo(png_structp png, png_infop info, PngLayout* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  return true;
}

/// Sets up the transforms to 8-bit grey (+ alpha). Returns false on a libpng error.
bool setTransforms(png_structp png, png_infop info, PngLayout* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  const int colour = png_get_color_type(png, info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_scale_16(png);  // 16 -> 8 bits with rounding
  if (colour & PNG_COLOR_MASK_COLOR)
    png_set_rgb_to_gray(png, PNG_ERROR_ACTION_NONE, PNG_RGB_TO_GRAY_DEFAULT,
                        PNG_RGB_TO_GRAY_DEFAULT);
  out->interlaced = png_set_interlace_handling(png) > 1;
  png_read_update_info(png, info);
  out->channels = png_get_channels(png, info);
  out->rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool readRow(png_structp png, png_bytep row) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_row(png, row, nullptr);
  return true;
}

bool readImage(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  return true;
}

struct PngReadStruct {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngReadStruct() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

/// Splits one decoded row (grey or grey+alpha) into the image's planes.
void appendRow(const std::uint8_t* row, const PngLayout& l, GreyImage& img) {
  if (l.channels == 1) {
    img.grey.insert(img.grey.end(), row, row + l.width);
    return;
  }
  for (png_uint_32 x = 0; x < l.width; ++x) {
    img.grey.push_back(row[2 * x]);
    img.alpha.push_back(row[2 * x + 1]);
  }
}

}  // namespace

GreyImage decodePng(std::string_view bytes, const std::string& name) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 || png_sig_cmp(data, 0, 8) != 0)
    detail::failAtByte(
        name, 0,
        "expected the PNG signature (\\x89PNG\\r\\n\\x1a\\n), found " +
            (bytes.empty() ? std::string("an empty file") : detail::quoted(bytes.substr(0, 8))));
  // Check the IHDR dimensions before libpng sees them, for a clear message about absurd sizes.
  if (bytes.size() >= 24 && bytes.substr(12, 4) == "IHDR") {
    auto be32 = [&](std::size_t p) {
      return (std::uint32_t{data[p]} << 24) | (std::uint32_t{data[p + 1]} << 16) |
             (std::uint32_t{data[p + 2]} << 8) | std::uint32_t{data[p + 3]};
    };
    const std::uint32_t w = be32(16), h = be32(20);
    if (w > kMaxPngSide || h > kMaxPngSide || std::int64_t{w} * h > kMaxCells)
      detail::failAtByte(name, 16,
                         "expected width * height at most " + std::to_string(kMaxCells) +
                             " pixels and each side at most " + std::to_string(kMaxPngSide) +
                             ", found " + std::to_string(w) + " x " + std::to_string(h));
  }
  PngContext ctx;
  ctx.data = data;
  ctx.size = bytes.size();
  PngReadStruct s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, onError, onWarning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) throw Error(name + ": cannot initialise libpng");
  png_set_read_fn(s.png, &ctx, readData);
  png_set_user_limits(s.png, kMaxPngSide, kMaxPngSide);

  auto fail = [&]() -> void {
    detail::failAtByte(name, ctx.pos, "invalid PNG: " + detail::printable(ctx.message));
  };
  PngLayout layout;
  if (!readInfo(s.png, s.info, &layout)) fail();
  const std::int64_t cells = std::int64_t{layout.width} * layout.height;
  if (cells > kMaxCells)  // before libpng or we allocate anything image-sized
    detail::failAtByte(name, 16,
                       "expected width * height at most " + std::to_string(kMaxCells) +
                           " pixels, found " + std::to_string(layout.width) + " x " +
                           std::to_string(layout.height));
  if (!setTransforms(s.png, s.info, &layout)) fail();
  if ((layout.channels != 1 && layout.channels != 2) ||
      layout.rowbytes != layout.width * static_cast<std::size_t>(layout.channels))
    detail::failAtByte(name, ctx.pos, "unsupported PNG pixel layout");

  GreyImage img;
  img.width = static_cast<int>(layout.width);
  img.height = static_cast<int>(layout.height);
  if (!layout.interlaced) {
    // Row by row, growing the planes as data arrives, so a truncated file with a huge
    // header fails before much is allocated.
    // Deflate expands at most ~1032:1, which bounds what this input can really decode to.
    const std::size_t plausible =
        std::min<std::size_t>(static_cast<std::size_t>(cells), bytes.size() * std::size_t{1100});
    img.grey.reserve(plausible);
    if (layout.channels == 2) img.alpha.reserve(plausible);
    std::vector<std::uint8_t> row(layout.rowbytes);
    for (png_uint_32 y = 0; y < layout.height; ++y) {
      if (!readRow(s.png, row.data())) fail();
      appendRow(row.data(), layout, img);
    }
  } else {
    std::vector<std::uint8_t> all(layout.rowbytes * layout.height);
    std::vector<png_bytep> rows(layout.height);
    for (png_uint_32 y = 0; y < layout.height; ++y) rows[y] = all.data() + y * layout.rowbytes;
    if (!readImage(s.png, rows.data())) fail();
    img.grey.reserve(static_cast<std::size_t>(cells));
    for (png_uint_32 y = 0; y < layout.height; ++y) appendRow(rows[y], layout, img);
  }
  return img;
}

GreyImage decodeImage(std::string_view bytes, const std::string& name) {
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2'))
    return decodePgm(bytes, name);
  if (bytes.size() >= 8 &&
      png_sig_cmp(reinterpret_cast<const unsigned char*>(bytes.data()), 0, 8) == 0)
    return decodePng(bytes, name);
  detail::failAtByte(
      name, 0,
      "expected a PGM (P5/P2) or PNG image, found " +
          (bytes.empty() ? std::string("an empty file") : detail::quoted(bytes.substr(0, 8))));
}

}  // namespace hbvp::io
