#include "protocol/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace aerie {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atomic_file_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::size_t files() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAndReplacesWholeFiles) {
  const fs::path f = dir_ / "plan.json";
  write_file_atomically(f, "first\n");
  EXPECT_EQ(read(f), "first\n");
  write_file_atomically(f, std::string("second\0bytes", 12));
  EXPECT_EQ(read(f), std::string("second\0bytes", 12));
  EXPECT_EQ(files(), 1u) << "no temporary left behind";
}

TEST_F(AtomicFileTest, ModeIsApplied) {
  const fs::path f = dir_ / "keys.txt";
  write_file_atomically(f, "secret", 0600);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST_F(AtomicFileTest, WithoutCommitTheTargetIsUntouched) {
  const fs::path f = dir_ / "events.log";
  write_file_atomically(f, "old");
  {
    AtomicFile a(f);
    a.write("half of the new cont");
    EXPECT_TRUE(fs::exists(a.temp_path()));
    EXPECT_EQ(a.temp_path().parent_path(), dir_);
  }
  EXPECT_EQ(read(f), "old");
  EXPECT_EQ(files(), 1u);
}

TEST_F(AtomicFileTest, WritersByNameAreCommitted) {
  const fs::path f = dir_ / "flight.lcmlog";
  AtomicFile a(f);
  std::ofstream(a.temp_path(), std::ios::binary) << "written by name";
  a.commit();
  EXPECT_EQ(read(f), "written by name");
  EXPECT_EQ(files(), 1u);
}

TEST_F(AtomicFileTest, AMissingFolderThrowsNamingTheFile) {
  const fs::path f = dir_ / "no" / "such" / "summary.json";
  try {
    write_file_atomically(f, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(files(), 0u);
}

}  // namespace
}  // namespace aerie
