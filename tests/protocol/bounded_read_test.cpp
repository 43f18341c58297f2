// Reading input files with a size limit: small files whole, larger ones and endless ones
// (/dev/zero) refused quickly with the file named, missing files and directories named.
#include "protocol/bounded_read.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace aerie {
namespace {

std::string error_of(const std::filesystem::path& file, std::size_t max) {
  try {
    read_file_at_most(file, max);
  } catch (const FileReadError& e) {
    return e.what();
  }
  return "";
}

TEST(BoundedRead, ReadsAFileUpToTheLimit) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "bounded_read.txt";
  const std::string text(100'000, 'x');
  std::ofstream(file) << text;
  EXPECT_EQ(read_file_at_most(file, 100'000), text);
  EXPECT_EQ(error_of(file, 99'999),
            file.string() + ": larger than 99999 bytes, the most this reader takes");
  std::filesystem::remove(file);
}

TEST(BoundedRead, EndlessAndMissingFilesAreRefused) {
  EXPECT_EQ(error_of("/dev/zero", kMaxKeyFileBytes),
            "/dev/zero: larger than 1048576 bytes, the most this reader takes");
  EXPECT_EQ(error_of("/nonexistent/keys.txt", 10),
            "/nonexistent/keys.txt: cannot open file (No such file or directory)");
  EXPECT_EQ(error_of("/", 10), "/: cannot read (Is a directory)");
  // An InputError: the programs exit with 2 for it.
  EXPECT_THROW(read_file_at_most("/dev/zero", 1), InputError);
}

}  // namespace
}  // namespace aerie
