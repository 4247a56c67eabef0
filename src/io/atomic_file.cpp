#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include "hbvp/error.hpp"

namespace hbvp::io::detail {

void writeFileAtomic(const std::filesystem::path& file, std::string_view bytes) {
  std::filesystem::path tmp = file;
  tmp += ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  auto fail = [&](const std::string& what, int err) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error("cannot write " + file.string() + ": " + what +
                (err ? std::string(" (") + std::strerror(err) + ")" : std::string()));
  };

  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail("cannot create " + tmp.string(), errno);
  const bool wrote = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;  // a full disk may only show here
  if (!wrote) fail("write failed", write_errno);
  if (!closed) fail("close failed", errno);

  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) fail("cannot rename " + tmp.string() + " into place: " + ec.message(), 0);
}

}  // namespace hbvp::io::detail
