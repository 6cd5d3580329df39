#pragma once
// Small POSIX helpers of the output writers, the run directory and the
// campaign's journal: the operating system's reason in every error message.

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace hydroarc::io_detail {

inline std::string osError(int err) {
  return std::strerror(err);
}

[[noreturn]] inline void throwOs(const std::string& what, const std::filesystem::path& p, int err) {
  throw std::runtime_error(what + " '" + p.string() + "': " + osError(err));
}

/// write(2) until all of data is written (EINTR retried).
inline void writeAll(int fd, const char* data, std::size_t n, const std::filesystem::path& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throwOs("cannot write", path, errno);
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace hydroarc::io_detail
