// Every message type round-trips, and no input makes a decoder crash or read out of bounds.
#include <gtest/gtest.h>

#include <cstring>
#include <tuple>

#include "protocol/codec.hpp"
#include "protocol/enum_names.hpp"
#include "tests/protocol/sample_messages.hpp"

namespace aerie {
namespace {

template <class Tuple>
struct ToTypes;
template <class... Ts>
struct ToTypes<std::tuple<Ts...>> {
  using type = ::testing::Types<Ts...>;
};

template <class T>
class MessageTest : public ::testing::Test {};
TYPED_TEST_SUITE(MessageTest, ToTypes<aerie_msgs::AllTypes>::type);

TYPED_TEST(MessageTest, RoundTripsByteForByte) {
  test::Rng rng(7);
  for (int i = 0; i < 50; ++i) {
    const TypeParam msg = test::sample<TypeParam>(rng);
    const std::vector<std::uint8_t> bytes = encode(msg);
    const auto back = decode<TypeParam>(bytes);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(encode(*back), bytes);
  }
}

TYPED_TEST(MessageTest, EveryTruncationIsAnError) {
  test::Rng rng(11);
  const std::vector<std::uint8_t> bytes = encode(test::sample<TypeParam>(rng));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const auto r = decode<TypeParam>(std::span(bytes.data(), n));
    EXPECT_FALSE(r.ok()) << "decoded from " << n << " of " << bytes.size() << " bytes";
  }
}

TYPED_TEST(MessageTest, TrailingBytesAreAnError) {
  test::Rng rng(12);
  std::vector<std::uint8_t> bytes = encode(test::sample<TypeParam>(rng));
  bytes.push_back(0);
  EXPECT_FALSE(decode<TypeParam>(bytes).ok());
}

TYPED_TEST(MessageTest, RandomBytesAreAnError) {
  test::Rng rng(13);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(test::integer(rng, 0, 600)));
    for (auto& b : bytes) b = static_cast<std::uint8_t>(test::integer(rng, 0, 255));
    EXPECT_FALSE(decode<TypeParam>(bytes).ok());
  }
}

// The right fingerprint followed by garbage reaches the field decoders: length fields then hold
// arbitrary values, including negative and huge ones. Decoding must fail or succeed, never crash
// or allocate without bound.
TYPED_TEST(MessageTest, GarbageBodyAfterValidFingerprintNeverCrashes) {
  test::Rng rng(17);
  const std::vector<std::uint8_t> good = encode(test::sample<TypeParam>(rng));
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::uint8_t> bytes = good;
    if (i % 2 == 0) {
      for (std::size_t k = 8; k < bytes.size(); ++k) {
        bytes[k] = static_cast<std::uint8_t>(test::integer(rng, 0, 255));
      }
    } else {
      const int flips = static_cast<int>(test::integer(rng, 1, 4));
      for (int f = 0; f < flips && bytes.size() > 8; ++f) {
        const auto k = static_cast<std::size_t>(test::integer(rng, 8, bytes.size() - 1));
        bytes[k] = static_cast<std::uint8_t>(test::integer(rng, 0, 255));
      }
    }
    const auto r = decode<TypeParam>(bytes);
    if (r.ok()) {
      EXPECT_EQ(encode(*r).size(), bytes.size());
    }
  }
}

TEST(MessageLengths, HugeArrayLengthIsRefusedBeforeAllocating) {
  aerie_msgs::rtcm_t m{};
  m.length = 3;
  m.frame = {0xD3, 0, 0};
  std::vector<std::uint8_t> bytes = encode(m);
  // header (8+20) + relay_seq 8 + link 1 = offset of length after the 8-byte fingerprint.
  const std::size_t at = 8 + 20 + 8 + 1;
  bytes[at] = 0x7F;  // big-endian int32 0x7FFFFFFF
  bytes[at + 1] = bytes[at + 2] = bytes[at + 3] = 0xFF;
  const auto r = decode<aerie_msgs::rtcm_t>(bytes);
  ASSERT_FALSE(r.ok());
}

TEST(MessageLengths, NegativeStringLengthIsRefused) {
  aerie_msgs::agent_status_t m{};  // its last field before the signature is a string
  m.detail = "ok";
  std::vector<std::uint8_t> bytes = encode(m);
  const std::size_t sig = sizeof m.signature.ed25519;
  const std::size_t at = bytes.size() - sig - 3 - 4;  // the string's int32 length, before "ok\0"
  bytes[at] = bytes[at + 1] = bytes[at + 2] = bytes[at + 3] = 0xFF;
  EXPECT_FALSE(decode<aerie_msgs::agent_status_t>(bytes).ok());
  bytes[at] = bytes[at + 1] = bytes[at + 2] = bytes[at + 3] = 0;
  EXPECT_FALSE(decode<aerie_msgs::agent_status_t>(bytes).ok());
}

TEST(MessageEncode, ArrayShorterThanItsLengthFieldThrows) {
  aerie_msgs::polygon_t p{};
  p.num_points = 5;  // arrays left empty
  EXPECT_THROW(encode(p), std::invalid_argument);
  aerie_msgs::region_t r{};
  r.num_holes = 2;
  r.holes.resize(1);
  EXPECT_THROW(encode(r), std::invalid_argument);
  p.num_points = -1;
  EXPECT_THROW(encode(p), std::invalid_argument);
}

TEST(MessageLengths, StringWithoutTerminatorOrWithEmbeddedNulIsRefused) {
  aerie_msgs::agent_status_t m{};  // its last field before the signature is a string
  m.detail = "ok";
  std::vector<std::uint8_t> bytes = encode(m);
  const std::size_t end = bytes.size() - sizeof m.signature.ed25519;  // after "ok\0"
  bytes[end - 1] = 'x';  // terminator overwritten
  EXPECT_FALSE(decode<aerie_msgs::agent_status_t>(bytes).ok());
  bytes[end - 1] = 0;
  bytes[end - 2] = 0;  // "o\0\0"
  EXPECT_FALSE(decode<aerie_msgs::agent_status_t>(bytes).ok());
}

TEST(EnumNames, ComeFromTheLcmFiles) {
  aerie_msgs::mission_state_t s{};
  s.value = aerie_msgs::mission_state_t::EXPLORE;
  EXPECT_EQ(name_of(s), "EXPLORE");
  s.value = aerie_msgs::mission_state_t::PLATFORM_LAND;
  EXPECT_EQ(name_of(s), "PLATFORM_LAND");
  s.value = 99;
  EXPECT_EQ(name_of(s), "UNKNOWN(99)");
  EXPECT_EQ(constant_value<aerie_msgs::rtk_fix_t>("FIXED"), aerie_msgs::rtk_fix_t::FIXED);
  EXPECT_EQ(constant_value<aerie_msgs::rtk_fix_t>("fixed"), std::nullopt);
  EXPECT_EQ(
      constant_name<aerie_msgs::heartbeat_t>(aerie_msgs::heartbeat_t::ROLE_SIMULATOR, "ROLE_"),
      "ROLE_SIMULATOR");
  EXPECT_EQ(constant_name<aerie_msgs::header_t>(aerie_msgs::header_t::GROUND_STATION),
            "GROUND_STATION");
}

TEST(EnumNames, EveryMissionStateHasAUniqueName) {
  std::set<std::string_view> names;
  std::set<std::int64_t> values;
  for (const auto& c : aerie_msgs::Constants<aerie_msgs::mission_state_t>::entries) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_TRUE(values.insert(c.value).second) << c.value;
  }
  EXPECT_EQ(names.size(), 13u);
}

}  // namespace
}  // namespace aerie
