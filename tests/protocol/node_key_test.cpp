#include "protocol/node_key.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace aerie {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

class NodeKeyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("aerie_node_key_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(NodeKeyTest, SignatureVerifiesOnlyWithItsKeyAndBytes) {
  const PrivateKey a = PrivateKey::generate(), b = PrivateKey::generate();
  const Signature s = a.sign(bytes("mission 7"));
  EXPECT_TRUE(a.public_key().verify(bytes("mission 7"), s));
  EXPECT_FALSE(a.public_key().verify(bytes("mission 8"), s));
  EXPECT_FALSE(b.public_key().verify(bytes("mission 7"), s));
  EXPECT_FALSE(PublicKey().verify(bytes("mission 7"), s));
}

TEST_F(NodeKeyTest, SavedKeyLoadsBackOwnerOnly) {
  const PrivateKey k = PrivateKey::generate();
  const fs::path f = dir / "gs.key";
  k.save(f);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const PrivateKey back = PrivateKey::load(f);
  EXPECT_EQ(back.public_key(), k.public_key());
  EXPECT_TRUE(k.public_key().verify(bytes("x"), back.sign(bytes("x"))));
}

TEST_F(NodeKeyTest, KeyFileReadableByOthersIsRefused) {
  const fs::path f = dir / "agent.key";
  PrivateKey::generate().save(f);
  for (const auto mode : {0644, 0640, 0604, 0660}) {
    fs::permissions(f, static_cast<fs::perms>(mode));
    try {
      PrivateKey::load(f);
      ADD_FAILURE() << "mode " << std::oct << mode << " accepted";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("group or others"), std::string::npos) << what;
      EXPECT_NE(what.find("chmod 600"), std::string::npos) << what;
      EXPECT_EQ(what.find("PRIVATE KEY"), std::string::npos) << "the key is echoed: " << what;
    }
  }
}

TEST_F(NodeKeyTest, BadKeyFilesGiveClearErrors) {
  const auto error_of = [](const fs::path& f) -> std::string {
    try {
      PrivateKey::load(f);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of(dir / "missing.key").find("cannot open"), std::string::npos);
  EXPECT_NE(error_of("/dev/zero").find("not a regular file"), std::string::npos);
  const fs::path junk = dir / "junk.key";
  std::ofstream(junk) << "not a key\n";
  fs::permissions(junk, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NE(error_of(junk).find("not a PEM private key"), std::string::npos);
  const fs::path big = dir / "big.key";
  std::ofstream(big) << std::string(kMaxKeyFileBytes + 1, 'A');
  fs::permissions(big, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NE(error_of(big).find("at most"), std::string::npos);
}

TEST_F(NodeKeyTest, PublicKeyHexRoundTrips) {
  const PublicKey k = PrivateKey::generate().public_key();
  EXPECT_EQ(PublicKey::from_hex(k.hex()), k);
  EXPECT_THROW(PublicKey::from_hex("abcd"), std::invalid_argument);
  EXPECT_THROW(PublicKey::from_hex(std::string(64, 'g')), std::invalid_argument);
}

TEST_F(NodeKeyTest, SeededKeysAreDeterministic) {
  std::array<std::uint8_t, 32> seed{};
  seed[0] = 9;
  EXPECT_EQ(PrivateKey::from_seed(seed).public_key(), PrivateKey::from_seed(seed).public_key());
  seed[0] = 10;
  EXPECT_FALSE(PrivateKey::from_seed(seed).public_key() == PrivateKey::generate().public_key());
}

}  // namespace
}  // namespace aerie
