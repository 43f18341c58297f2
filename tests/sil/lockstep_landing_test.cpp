// Challenge 1 in lockstep: the ground station sends the landing mission of the ch1 arena (the
// track's pose), the agent takes off, finds the platform driving the figure eight at 15 km/h in
// the scenario's wind and sensor noise, follows it and lands on it; the world's physics and the
// landing scorer (sil/landing_score.hpp) judge the touchdown.
#include <gtest/gtest.h>

#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "sil/lockstep_mission.hpp"

namespace aerie::sil {
namespace {

using namespace std::chrono_literals;

TEST(LockstepLanding, OneSeededFlightLandsOnTheMovingPlatform) {
  sim::Scenario scenario = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch1.yaml");
  scenario.seed = 3;
  LockstepMission mission(std::move(scenario));
  mission.start_ground_station(
      coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch1.yaml"),
      load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc1.yaml"));
  const bool landed = mission.run_until_landed(150s);
  const AgentNode& agent = mission.agent(1);
  ASSERT_TRUE(agent.mission());
  EXPECT_EQ(agent.mission()->task, aerie_msgs::mission_t::TASK_LAND_ON_PLATFORM);
  ASSERT_TRUE(landed) << "state " << mission::state_name(agent.state()) << ", landing task "
                      << name_of(agent.platform_landing().state());
  const LandingScore s = mission.landing_score();
  EXPECT_TRUE(s.landed);
  EXPECT_EQ(s.crashes, 0);
  EXPECT_EQ(s.unsafe_descents, 0);
  ASSERT_TRUE(s.touchdown_offset_m);
  ASSERT_TRUE(s.touchdown_rel_speed_mps);
  ASSERT_TRUE(s.platform_speed_kmh);
  ASSERT_TRUE(s.landing_time_s);
  EXPECT_LT(*s.touchdown_offset_m, 0.75) << "on the deck";
  EXPECT_LT(*s.touchdown_rel_speed_mps, 2.0) << "below the crash speed";
  EXPECT_NEAR(*s.platform_speed_kmh, 15, 0.1);
  EXPECT_GT(*s.landing_time_s, 5);
  // Riding the deck afterwards, motors off.
  const sim::MavState& m = mission.world().mavs().front();
  EXPECT_FALSE(m.armed);
  EXPECT_TRUE(m.on_deck.has_value());
}

}  // namespace
}  // namespace aerie::sil
