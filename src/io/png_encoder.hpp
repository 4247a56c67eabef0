#pragma once
// 8-bit RGB PNG encoding through libpng, into memory.
#include <cstdint>
#include <string>
#include <vector>

namespace hbvp::io::detail {

/// `rgb` holds width * height * 3 bytes, row 0 first. Throws hbvp::Error on failure.
std::string encodeRgbPng(const std::vector<std::uint8_t>& rgb, int width, int height);

}  // namespace hbvp::io::detail
