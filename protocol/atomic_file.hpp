// Files replaced whole or not at all: the contents go to a temporary file in the target's own
// folder (so the rename stays on one file system), are flushed to the disk (fsync), and the
// temporary is renamed over the target, then the folder is synced so the rename itself survives
// a power loss. A reader sees the old file or the new one, never a half-written one; on any error
// the target is untouched and the temporary removed.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string_view>

namespace aerie {

// A temporary file that becomes `target` on commit(). For writers that take a file name (LCM's
// event log); write_file_atomically() below covers text and bytes in memory.
class AtomicFile {
 public:
  // Creates the temporary beside `target` with permission bits `mode` (less the umask), e.g.
  // 0600 for secrets. @throws std::runtime_error naming `target` when the folder is not writable.
  explicit AtomicFile(std::filesystem::path target, mode_t mode = 0666);
  // Removes the temporary unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write (until commit()). The file exists, empty, when the constructor returns.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }

  // Appends bytes to the temporary. @throws std::runtime_error naming `target` on a write error.
  void write(std::string_view bytes);
  // fsync, rename over the target, fsync of the folder. Whatever wrote to temp_path() by name
  // must have closed it. @throws std::runtime_error naming `target`; the target is then
  // unchanged.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool committed_ = false;
};

// Replaces `file` with `contents` as described above. @throws std::runtime_error naming `file`.
void write_file_atomically(const std::filesystem::path& file, std::string_view contents,
                           mode_t mode = 0666);

}  // namespace aerie
