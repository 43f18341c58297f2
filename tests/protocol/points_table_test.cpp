// The points table: the MBZIRC.md defaults, keys by colour name, a `points` map over the
// defaults, and bad values refused with where they are.
#include "protocol/points_table.hpp"

#include <gtest/gtest.h>

#include "aerie_msgs/object_color_t.hpp"

namespace aerie {
namespace {

using C = aerie_msgs::object_color_t;

TEST(PointsTable, DefaultsKeysAndConfig) {
  const PointsTable d;
  EXPECT_EQ(d.points(C::RED) + d.points(C::GREEN), 3);  // the paper's results table
  EXPECT_EQ(d.points(C::GREEN) + d.points(C::YELLOW), 6);
  EXPECT_EQ(d.points(C::GREEN) + d.points(C::BLUE) + d.points(C::YELLOW), 10);
  EXPECT_EQ(d.points(C::ORANGE), 0);
  EXPECT_EQ(d.points(C::UNKNOWN), 0);
  EXPECT_EQ(d.points(42), 0);
  EXPECT_EQ(PointsTable::key(C::YELLOW), "yellow");
  EXPECT_EQ(PointsTable::colour("blue"), C::BLUE);
  EXPECT_FALSE(PointsTable::colour("purple"));
  EXPECT_FALSE(PointsTable::colour("unknown"));
  const Config c = Config::parse("points: {blue: 9}\n", "f.yaml");
  const PointsTable t = PointsTable::from_config(c.child("points"));
  EXPECT_EQ(t.points(C::BLUE), 9);
  EXPECT_EQ(t.points(C::RED), 1);
  try {
    PointsTable::from_config(Config::parse("points: {red: 2000}\n", "f.yaml").child("points"));
    FAIL() << "accepted 2000";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("points.red"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerie
