#include "protocol/bounded_read.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace aerie {

std::string read_file_at_most(const std::filesystem::path& file, std::size_t max_bytes) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw FileReadError(file.string() + ": cannot open file (" + std::strerror(errno) + ")");
  }
  std::string text;
  std::array<char, 64 * 1024> chunk{};
  for (;;) {
    const ::ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw FileReadError(file.string() + ": cannot read (" + std::strerror(err) + ")");
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw FileReadError(file.string() + ": larger than " + std::to_string(max_bytes) +
                          " bytes, the most this reader takes");
    }
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace aerie
