#pragma once
// The viewer's files (server/web/), embedded in the binary at build time (embed_web.cmake
// writes web_assets.cpp): the page needs no file-system access and no network.
#include <string_view>

namespace hbvp::server {

struct Asset {
  std::string_view path;  // "/index.html", "/viewer.js", ...
  std::string_view content_type;
  std::string_view body;
};

/// The asset served at `path`, or null.
const Asset* findAsset(std::string_view path);

}  // namespace hbvp::server
