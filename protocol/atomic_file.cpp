#include "protocol/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace aerie {

namespace {

[[noreturn]] void fail(const std::filesystem::path& target, const std::string& what, int err) {
  throw std::runtime_error(target.string() + ": " + what + ": " + std::strerror(err));
}

// fsync of a folder, so that a rename in it is on the disk.
void sync_folder(const std::filesystem::path& folder, const std::filesystem::path& target) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(target, "cannot open its folder", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(target, "cannot sync its folder", err);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target, mode_t mode) : target_(std::move(target)) {
  // Unique among threads and processes: pid and a counter; O_EXCL refuses a leftover.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_ =
        target_.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
    if (fd_ >= 0) return;
    if (errno != EEXIST) fail(target_, "cannot create a temporary file beside it", errno);
  }
  fail(target_, "cannot create a temporary file beside it", EEXIST);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(target_, "write failed", errno);
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void AtomicFile::commit() {
  // The temporary may have been rewritten by name (a C API that opens it itself): sync what is
  // there now, through a fresh descriptor.
  ::close(fd_);
  fd_ = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) fail(target_, "cannot reopen its temporary file", errno);
  if (::fsync(fd_) != 0) fail(target_, "cannot sync", errno);
  ::close(fd_);
  fd_ = -1;
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(target_, "cannot replace", errno);
  committed_ = true;
  sync_folder(target_.parent_path(), target_);
}

void write_file_atomically(const std::filesystem::path& file, std::string_view contents,
                           mode_t mode) {
  AtomicFile f(file, mode);
  f.write(contents);
  f.commit();
}

}  // namespace aerie
