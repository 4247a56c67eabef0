// libpng reports errors by longjmp: the function that calls setjmp holds only trivially
// destructible locals, and the write callback never lets a C++ exception into libpng.
#include "io/png_encoder.hpp"

#include <png.h>

#include <csetjmp>
#include <new>

#include "hbvp/error.hpp"

namespace hbvp::io::detail {
namespace {

struct Sink {
  std::string* out = nullptr;
  char message[200] = {};
};

void onError(png_structp png, png_const_charp msg) noexcept {
  auto* sink = static_cast<Sink*>(png_get_error_ptr(png));
  std::size_t n = 0;
  for (; msg && msg[n] && n + 1 < sizeof sink->message; ++n) sink->message[n] = msg[n];
  sink->message[n] = '\0';
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) noexcept {}

void writeData(png_structp png, png_bytep data, png_size_t len) noexcept {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    sink->out->append(reinterpret_cast<const char*>(data), len);
  } catch (...) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory while encoding");  // outside the catch block
}

void flushData(png_structp) noexcept {}

bool encode(png_structp png, png_infop info, const std::uint8_t* rgb, png_uint_32 w,
            png_uint_32 h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (png_uint_32 y = 0; y < h; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb + static_cast<std::size_t>(y) * w * 3));
  png_write_end(png, nullptr);
  return true;
}

struct PngWriteStruct {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriteStruct() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

}  // namespace

std::string encodeRgbPng(const std::vector<std::uint8_t>& rgb, int width, int height) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw Error("encodeRgbPng: buffer does not match " + std::to_string(width) + " x " +
                std::to_string(height));
  std::string out;
  Sink sink;
  sink.out = &out;
  PngWriteStruct s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, onError, onWarning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) throw Error("cannot initialise libpng for writing");
  png_set_write_fn(s.png, &sink, writeData, flushData);
  if (!encode(s.png, s.info, rgb.data(), static_cast<png_uint_32>(width),
              static_cast<png_uint_32>(height)))
    throw Error(std::string("PNG encoding failed: ") + sink.message);
  return out;
}

}  // namespace hbvp::io::detail
