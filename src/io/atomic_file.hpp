#pragma once
// Atomic file output: the bytes go to "<file>.tmp-<pid>" first, which is renamed over the
// target only once it is complete; on any failure the temporary is removed.
#include <filesystem>
#include <string_view>

namespace hbvp::io::detail {

/// Writes `bytes` to `file` atomically; throws hbvp::Error naming the file on failure.
void writeFileAtomic(const std::filesystem::path& file, std::string_view bytes);

}  // namespace hbvp::io::detail
