// Reading a whole input file with a size limit, for every reader of operator input (YAML
// configuration and parameters, arenas, key files): a file larger than its reader's limit, or one
// that never ends (/dev/zero, a FIFO fed forever), is refused after at most `max_bytes + 1` bytes
// with an error naming it, instead of being read until memory runs out.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "protocol/input_error.hpp"

namespace aerie {

// Limits of the readers in the tree, [bytes].
inline constexpr std::size_t kMaxConfigFileBytes = 4u << 20;  // YAML config, parameters, scenarios
inline constexpr std::size_t kMaxArenaFileBytes = 16u << 20;  // GeoJSON arenas
inline constexpr std::size_t kMaxKeyFileBytes = 1u << 20;     // key files

// Thrown by read_file_at_most; what() names the file and what went wrong.
class FileReadError : public InputError {
 public:
  using InputError::InputError;
};

// The contents of `file`, at most `max_bytes` of them.
// @throws FileReadError "FILE: cannot open file (REASON)", "FILE: cannot read (REASON)" (a
//         directory, an I/O error) or "FILE: larger than MAX bytes, the most this reader takes".
std::string read_file_at_most(const std::filesystem::path& file, std::size_t max_bytes);

}  // namespace aerie
