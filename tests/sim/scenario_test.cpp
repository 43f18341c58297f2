// Scenario files: the shipped ones load; bad keys are refused with file, line and column.
#include "sim/scenario.hpp"

#include <gtest/gtest.h>

namespace aerie::sim {
namespace {

TEST(SimScenario, ShippedScenariosLoad) {
  const Scenario ch3 = Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  EXPECT_EQ(ch3.mavs.size(), 3u);
  EXPECT_EQ(ch3.objects.static_count, 10);
  EXPECT_EQ(ch3.objects.moving_count, 6);
  EXPECT_EQ(ch3.objects.large_count, 3);
  EXPECT_DOUBLE_EQ(ch3.mav.roll_tau_s, 0.257);
  EXPECT_EQ(ch3.base.station_id, 17);
  EXPECT_FALSE(ch3.platform.enabled);
  const Scenario ch1 = Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch1.yaml");
  EXPECT_TRUE(ch1.platform.enabled);
  EXPECT_FALSE(ch1.objects.enabled);
  ASSERT_EQ(ch1.platform.schedule.size(), 3u);
  EXPECT_NEAR(ch1.platform.schedule[0].speed_mps, 15 / 3.6, 1e-12);
}

TEST(SimScenario, UnknownAndBadKeysAreRefused) {
  try {
    Scenario::from_config(Config::parse("seed: 1\nmav_model:\n  mas_kg: 3\n", "x.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("mav_model.mas_kg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Scenario::from_config(Config::parse("sensors:\n  imu: {rate_hz: 0}\n", "x.yaml")),
               ConfigError);
  EXPECT_THROW(Scenario::from_config(Config::parse("mavs: [{id: 1}, {id: 1}]\n", "x.yaml")),
               ConfigError);
}

}  // namespace
}  // namespace aerie::sim
