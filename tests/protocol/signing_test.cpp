#include "protocol/signing.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/mission_t.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

SigningKey key(std::int32_t id, std::uint8_t fill) {
  return SigningKey{id, std::vector<std::uint8_t>(32, fill)};
}

aerie_msgs::command_t command(Time t, std::int64_t seq) {
  aerie_msgs::command_t c{};
  c.header.utime = to_utime(t);
  c.header.sender = aerie_msgs::header_t::GROUND_STATION;
  c.header.seq = seq;
  c.target = aerie_msgs::command_t::FLEET;
  c.command_id = seq;
  c.kind.value = aerie_msgs::command_kind_t::START;
  return c;
}

const Time t0 = Time{} + std::chrono::hours(24 * 365 * 50);

TEST(Signing, SignedCommandIsAccepted) {
  Signer signer(key(1, 0xAB));
  Verifier verifier({key(1, 0xAB)});
  auto c = command(t0, 1);
  signer.sign(c);
  const auto v = verifier.verify(c, "AERIE_COMMAND", t0 + 10ms);
  EXPECT_TRUE(v.ok()) << v.reason;
}

TEST(Signing, VerdictsHaveNames) {
  EXPECT_EQ(name_of(Verdict::kAccepted), "ACCEPTED");
  EXPECT_EQ(name_of(Verdict::kUnknownKey), "UNKNOWN_KEY");
  EXPECT_EQ(name_of(Verdict::kBadMac), "BAD_MAC");
  EXPECT_EQ(enum_from_name<Verdict>("REPLAYED"), Verdict::kReplayed);
}

TEST(Signing, TamperedCommandIsRejected) {
  Signer signer(key(1, 0xAB));
  Verifier verifier({key(1, 0xAB)});
  auto c = command(t0, 1);
  signer.sign(c);
  c.kind.value = aerie_msgs::command_kind_t::ABORT;
  const auto v = verifier.verify(c, "AERIE_COMMAND", t0);
  EXPECT_EQ(v.verdict, Verdict::kBadMac);
  EXPECT_NE(v.reason.find("command_t"), std::string::npos) << v.reason;
  auto d = command(t0, 2);
  signer.sign(d);
  d.signature.hmac[5] ^= 1;
  EXPECT_EQ(verifier.verify(d, "AERIE_COMMAND", t0).verdict, Verdict::kBadMac);
}

TEST(Signing, UnsignedCommandIsRejected) {
  Verifier verifier({key(1, 0xAB)});
  const auto v = verifier.verify(command(t0, 1), "AERIE_COMMAND", t0);
  EXPECT_EQ(v.verdict, Verdict::kUnsigned);
  EXPECT_FALSE(v.reason.empty());
}

TEST(Signing, WrongKeyIsRejected) {
  Signer signer(key(1, 0xAB));
  Verifier same_id_other_secret({key(1, 0xCD)});
  Verifier other_id({key(2, 0xAB)});
  auto c = command(t0, 1);
  signer.sign(c);
  EXPECT_EQ(same_id_other_secret.verify(c, "C", t0).verdict, Verdict::kBadMac);
  EXPECT_EQ(other_id.verify(c, "C", t0).verdict, Verdict::kUnknownKey);
}

TEST(Signing, ReplayedCommandIsRejected) {
  Signer signer(key(1, 0xAB));
  Verifier verifier({key(1, 0xAB)});
  auto c1 = command(t0, 1);
  auto c2 = command(t0 + 100ms, 2);
  signer.sign(c1);
  signer.sign(c2);
  EXPECT_TRUE(verifier.verify(c1, "C", t0).ok());
  EXPECT_EQ(verifier.verify(c1, "C", t0 + 1s).verdict, Verdict::kReplayed);
  EXPECT_TRUE(verifier.verify(c2, "C", t0 + 1s).ok());
  EXPECT_EQ(verifier.verify(c1, "C", t0 + 1s).verdict, Verdict::kReplayed);  // older than last
  EXPECT_EQ(verifier.verify(c2, "C", t0 + 1s).verdict, Verdict::kReplayed);
  // Replay state is per channel: the same message on another channel is its own stream.
  EXPECT_TRUE(verifier.verify(c1, "OTHER", t0 + 1s).ok());
}

TEST(Signing, StaleOrFutureTimestampIsRejected) {
  Signer signer(key(1, 0xAB));
  Verifier verifier({key(1, 0xAB)}, 5s);
  auto c = command(t0, 1);
  signer.sign(c);
  EXPECT_EQ(verifier.verify(c, "C", t0 + 6s).verdict, Verdict::kStale);
  EXPECT_EQ(verifier.verify(c, "C", t0 - 6s).verdict, Verdict::kStale);
  EXPECT_TRUE(verifier.verify(c, "C", t0 + 4s).ok());
}

TEST(Signing, SenderRestartWithFreshClockIsAccepted) {
  Signer signer(key(1, 0xAB));
  Verifier verifier({key(1, 0xAB)});
  auto before = command(t0, 50);
  auto after_restart = command(t0 + 2s, 1);  // seq starts again, utime moved on
  signer.sign(before);
  signer.sign(after_restart);
  EXPECT_TRUE(verifier.verify(before, "C", t0).ok());
  EXPECT_TRUE(verifier.verify(after_restart, "C", t0 + 2s).ok());
}

TEST(Signing, SignsNestedMessages) {
  Signer signer(key(3, 0x11));
  Verifier verifier({key(3, 0x11)});
  aerie_msgs::mission_t m{};
  m.header.utime = to_utime(t0);
  m.header.seq = 1;
  m.num_waypoints = 1;
  m.waypoints.resize(1);
  signer.sign(m);
  EXPECT_TRUE(verifier.verify(m, "M", t0).ok());
  m.waypoints[0].position.x = 1;
  m.header.seq = 2;
  EXPECT_EQ(verifier.verify(m, "M", t0).verdict, Verdict::kBadMac);
}

TEST(Signing, RejectsBadKeys) {
  EXPECT_THROW(Signer(SigningKey{0, std::vector<std::uint8_t>(32, 1)}), std::invalid_argument);
  EXPECT_THROW(Signer(SigningKey{1, std::vector<std::uint8_t>(16, 1)}), std::invalid_argument);
  EXPECT_THROW(Verifier({key(1, 1), key(1, 2)}), std::invalid_argument);
}

class KeyFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("aerie_keys_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& text) {
    auto p = dir_ / "keys";
    std::ofstream(p) << text;
    return p;
  }
  std::filesystem::path dir_;
};

TEST_F(KeyFileTest, GeneratedKeysRoundTripThroughAFileReadableByOwnerOnly) {
  const auto k = generate_key(7);
  const auto p = dir_ / "k";
  write_keys(p, {k});
  const auto back = load_keys(p);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].id, 7);
  EXPECT_EQ(back[0].secret, k.secret);
  const auto perms = std::filesystem::status(p).permissions();
  EXPECT_EQ(perms & (std::filesystem::perms::group_all | std::filesystem::perms::others_all),
            std::filesystem::perms::none);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "k.tmp"));
}

TEST_F(KeyFileTest, ErrorsNameFileAndLine) {
  const std::string hex64(64, 'a');
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    const auto p = write(text);
    try {
      load_keys(p);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  };
  expect_error("# only a comment\n", "no key");
  expect_error("1 " + hex64 + "\n\n2 abcd\n", ":3: key is 2 bytes");
  expect_error("1 " + hex64 + "\n1 " + hex64 + "\n", ":2: key id 1 appears twice");
  expect_error("x " + hex64 + "\n", ":1: expected 'ID HEX'");
  expect_error("1 " + std::string(63, 'a') + "z\n", ":1: not a hex digit");
  expect_error("1 " + hex64 + " extra\n", ":1: expected 'ID HEX'");
  EXPECT_THROW(load_keys(dir_ / "missing"), std::runtime_error);
}

}  // namespace
}  // namespace aerie
