// The camera settings an agent process reads from a scenario file (read_scenario_cameras) are the
// ones the simulator's loader (sim::Scenario) reads from it: for every shipped scenario and for
// one with a platform, per-MAV cameras and custom sizes; and a bad camera value is refused with
// its key.
#include "agent/hal/sim/camera_params.hpp"

#include <gtest/gtest.h>

#include <string>

#include "protocol/config.hpp"
#include "sim/scenario.hpp"

namespace aerie::hal {
namespace {

void expect_same(const CameraParams& a, const CameraParams& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.enabled, b.enabled);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  const CameraIntrinsics &ka = a.intrinsics, &kb = b.intrinsics;
  EXPECT_EQ(ka.model, kb.model);
  EXPECT_EQ(ka.width, kb.width);
  EXPECT_EQ(ka.height, kb.height);
  EXPECT_EQ(ka.fx, kb.fx);
  EXPECT_EQ(ka.fy, kb.fy);
  EXPECT_EQ(ka.cx, kb.cx);
  EXPECT_EQ(ka.cy, kb.cy);
  EXPECT_EQ(ka.k1, kb.k1);
  EXPECT_EQ(ka.k2, kb.k2);
  EXPECT_EQ(a.max_view_angle_rad, b.max_view_angle_rad);
  EXPECT_EQ(a.ground_downsample, b.ground_downsample);
  EXPECT_EQ(a.lighting_variation, b.lighting_variation);
  EXPECT_EQ(a.brightness_amplitude, b.brightness_amplitude);
  EXPECT_EQ(a.white_balance_amplitude, b.white_balance_amplitude);
  EXPECT_EQ(a.lighting_period_s, b.lighting_period_s);
  EXPECT_EQ(a.texture_m_per_px, b.texture_m_per_px);
  EXPECT_EQ(a.texture_size_px, b.texture_size_px);
  EXPECT_EQ(a.mount.offset_m, b.mount.offset_m);
  EXPECT_EQ(a.mount.roll_deg, b.mount.roll_deg);
  EXPECT_EQ(a.mount.pitch_deg, b.mount.pitch_deg);
  EXPECT_EQ(a.mount.yaw_deg, b.mount.yaw_deg);
}

// What the agent reads of `cfg` equals what the simulator's loader makes of it, for MAVs 1..4.
void expect_agent_reads_what_the_simulator_reads(const Config& cfg) {
  const ScenarioCameras agent = read_scenario_cameras(cfg);
  const sim::Scenario scenario = sim::Scenario::from_config(cfg);
  EXPECT_EQ(agent.sizes, scenario.scene_sizes());
  EXPECT_EQ(agent.mav_cameras.size(), scenario.mav_cameras.size());
  for (int id = 1; id <= 4; ++id)
    expect_same(agent.camera_for(id), scenario.camera_for(id), "MAV " + std::to_string(id));
}

TEST(CameraParams, EveryShippedScenarioReadsAsTheSimulatorReadsIt) {
  for (const char* name : {"ch1.yaml", "ch3.yaml"}) {
    SCOPED_TRACE(name);
    expect_agent_reads_what_the_simulator_reads(
        Config::load(std::string(AERIE_SOURCE_DIR) + "/deploy/scenarios/" + name));
  }
}

TEST(CameraParams, PlatformPerMavCamerasAndSizes) {
  const Config cfg = Config::parse(R"(
platform: {size_m: 1.2}
objects: {small_diameter_m: 0.25, dropbox_size_m: 1.4}
camera: {rate_hz: 20, lighting: {variation: false}}
mavs:
  - {id: 1, position: [0, 0, 0]}
  - {id: 3, position: [4, 0, 0], camera: {preset: ch3, mount: {pitch_deg: -10}}}
)",
                                   "test.yaml");
  const ScenarioCameras c = read_scenario_cameras(cfg);
  // A platform section enables the platform: the ch1 fisheye by default, at the file's rate.
  EXPECT_EQ(c.camera.intrinsics.model, CameraIntrinsics::Model::kEquidistant);
  EXPECT_EQ(c.camera.rate_hz, 20);
  EXPECT_FALSE(c.camera.lighting_variation);
  EXPECT_EQ(c.camera_for(3).intrinsics.width, 2048);
  EXPECT_EQ(c.camera_for(3).mount.pitch_deg, -10);
  EXPECT_EQ(c.camera_for(2).intrinsics.width, 752);  // not in the list: the scenario's camera
  EXPECT_EQ(c.sizes.small_diameter_m, 0.25);
  EXPECT_EQ(c.sizes.dropbox_size_m, 1.4);
  EXPECT_EQ(c.sizes.deck_size_m, 1.2);
  expect_agent_reads_what_the_simulator_reads(cfg);
}

TEST(CameraParams, ABadValueNamesItsKey) {
  const Config cfg = Config::parse("camera: {resolution: [2048]}\n", "bad.yaml");
  try {
    read_scenario_cameras(cfg);
    FAIL() << "a one-number resolution was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
    EXPECT_EQ(e.source(), "bad.yaml");
  }
  EXPECT_THROW(read_scenario_cameras(Config::parse("objects: {small_diameter_m: 0}\n", "z.yaml")),
               ConfigError);
}

}  // namespace
}  // namespace aerie::hal
