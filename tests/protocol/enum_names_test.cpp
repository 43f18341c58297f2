#include "protocol/enum_names.hpp"

#include <gtest/gtest.h>

#include "aerie_msgs/mission_state_t.hpp"

namespace aerie {
namespace {

AERIE_ENUM(Colour, std::uint8_t, kRed, kDarkGreen, kBlue2Light);

struct Owner {
  AERIE_NESTED_ENUM(Phase, int, kIdle, kWaitingToReconnect);
};

TEST(EnumNames, DerivesUpperSnakeNamesFromEnumerators) {
  EXPECT_EQ(name_of(Colour::kRed), "RED");
  EXPECT_EQ(name_of(Colour::kDarkGreen), "DARK_GREEN");
  EXPECT_EQ(name_of(Colour::kBlue2Light), "BLUE2_LIGHT");
  EXPECT_EQ(name_of(Owner::Phase::kIdle), "IDLE");
  EXPECT_EQ(name_of(Owner::Phase::kWaitingToReconnect), "WAITING_TO_RECONNECT");
  static_assert(detail::enum_name_views<"kA, kBcD">[1] == "BC_D");
}

TEST(EnumNames, ListsEveryNameInOrderAndParsesThemBack) {
  const auto names = enum_names(Colour{});
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[2], "BLUE2_LIGHT");
  EXPECT_EQ(enum_from_name<Colour>("DARK_GREEN"), Colour::kDarkGreen);
  EXPECT_EQ(enum_from_name<Owner::Phase>("WAITING_TO_RECONNECT"),
            Owner::Phase::kWaitingToReconnect);
  EXPECT_FALSE(enum_from_name<Colour>("kRed").has_value());
  EXPECT_FALSE(enum_from_name<Colour>("").has_value());
}

TEST(EnumNames, OutOfRangeValueHasNoName) { EXPECT_EQ(name_of(static_cast<Colour>(7)), "?"); }

TEST(EnumNames, LcmConstantsComeFromTheGeneratedTables) {
  aerie_msgs::mission_state_t s{};
  s.value = aerie_msgs::mission_state_t::EXPLORE;
  EXPECT_EQ(name_of(s), "EXPLORE");
  EXPECT_EQ(constant_name<aerie_msgs::mission_state_t>(-99), "UNKNOWN(-99)");
  EXPECT_EQ(constant_value<aerie_msgs::mission_state_t>("EXPLORE"),
            aerie_msgs::mission_state_t::EXPLORE);
}

}  // namespace
}  // namespace aerie
