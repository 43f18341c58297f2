// The fleet table's cells and colours: the web dashboard's rules (stale grey, faults red).
#include "console/table_view.hpp"

#include <gtest/gtest.h>

namespace aerie::console {
namespace {

MavView healthy(int id) {
  MavView m;
  m.id = id;
  m.link = LinkState::kUp;
  m.link_age_s = 0.3;
  m.mission_state = "EXPLORE";
  m.battery_remaining = 0.8;
  m.battery_voltage = 16.1;
  m.rtk_fix = "FIXED";
  m.rtk_satellites = 12;
  m.rtk_correction_age_s = 0.5;
  m.estimator_health = "OK";
  m.waypoint_index = 3;
  m.waypoint_count = 20;
  return m;
}

std::size_t column(const std::string& name) {
  const auto& c = table_columns();
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

TEST(TableView, AHealthyMavHasNoFaultAndIsNotStale) {
  const MavView m = healthy(2);
  const auto cells = row_cells(m);
  ASSERT_EQ(cells.size(), table_columns().size());
  EXPECT_FALSE(row_stale(m));
  for (const auto& c : cells) EXPECT_EQ(c.state, CellState::kNormal) << c.text;
  EXPECT_EQ(cells[column("MAV")].text, "2");
  EXPECT_EQ(cells[column("state")].text, "EXPLORE");
  EXPECT_EQ(cells[column("battery")].text, "80% 16.1V");
  EXPECT_EQ(cells[column("RTK")].text, "FIXED (12)");
  EXPECT_EQ(cells[column("waypoint")].text, "3/20");
  EXPECT_EQ(cell_colour(cells[column("state")], false), kTextColour);
}

TEST(TableView, FaultsAreRedAndStaleRowsGrey) {
  MavView m = healthy(1);
  m.battery_remaining = 0.15;
  m.estimator_health = "DEGRADED";
  m.rtk_correction_age_s = 12;
  m.autonomous_fallback = true;
  auto cells = row_cells(m);
  EXPECT_EQ(cells[column("battery")].state, CellState::kFault);
  EXPECT_EQ(cells[column("estimator")].state, CellState::kFault);
  EXPECT_EQ(cells[column("corr age")].state, CellState::kFault);
  EXPECT_EQ(cells[column("state")].state, CellState::kFault);
  EXPECT_EQ(cells[column("RTK")].state, CellState::kNormal);
  EXPECT_EQ(cell_colour(cells[column("battery")], true), kFaultColour);

  m = healthy(1);
  m.link_age_s = 2.5;
  EXPECT_TRUE(row_stale(m));
  EXPECT_EQ(cell_colour(row_cells(m)[column("state")], true), kStaleColour);
  m.link = LinkState::kLost;
  EXPECT_EQ(row_cells(m)[column("link")].state, CellState::kFault);
}

TEST(TableView, AMavNeverHeardShowsNoValues) {
  MavView m;
  m.id = 3;
  EXPECT_TRUE(row_stale(m));
  const auto cells = row_cells(m);
  EXPECT_EQ(cells[column("link")].text, "NEVER_HEARD");
  EXPECT_EQ(cells[column("state")].text, "-");
  EXPECT_EQ(cells[column("state")].state, CellState::kStale);
  EXPECT_EQ(cells[column("battery")].state, CellState::kStale);
}

}  // namespace
}  // namespace aerie::console
