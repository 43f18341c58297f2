// Scenario files: the shipped ones load; bad keys are refused with file, line and column.
#include "sim/scenario.hpp"
#include "sim/scenario_keys.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <string>

namespace aerie::sim {
namespace {

using hal::CameraParams;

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

// Every key path of a YAML tree, "[]" for the items of a list.
void keys_of(const YAML::Node& n, const std::string& path, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string p = (path.empty() ? "" : path + ".") + kv.first.as<std::string>();
      out.insert(p);
      keys_of(kv.second, p, out);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n)
      if (item.IsMap()) keys_of(item, path + "[]", out);
  }
}

TEST(SimScenario, TheKeyTableDocumentsEveryKeyOfTheShippedScenarios) {
  std::set<std::string> documented;
  for (const params::Spec& k : scenario_keys()) {
    EXPECT_TRUE(documented.insert(k.name).second) << k.name << " documented twice";
    EXPECT_FALSE(k.type.empty() || k.unit.empty() || k.range.empty() || k.description.empty())
        << k.name;
  }
  for (const char* file : {"/deploy/scenarios/ch3.yaml", "/deploy/scenarios/ch1.yaml"}) {
    std::set<std::string> keys;
    keys_of(YAML::LoadFile(std::string(AERIE_SOURCE_DIR) + file), "", keys);
    for (const std::string& k : keys) {
      const bool section = std::any_of(documented.begin(), documented.end(), [&](const auto& d) {
        return d.starts_with(k + ".") || d.starts_with(k + "[].");
      });
      EXPECT_TRUE(documented.contains(k) || section) << file << ": " << k << " is not documented";
    }
  }
}

TEST(SimScenario, AnUnknownKeyListsTheValidKeysOfItsMap) {
  try {
    Scenario::from_config(Config::parse("sensors:\n  lidar: {rate: 5}\n", "x.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.yaml:2:11: key 'sensors.lidar.rate': unknown key (valid here: dropout_prob, "
              "max_range_m, noise_std, outages, rate_hz)");
  }
}

TEST(SimScenario, ShippedCamerasAreTheIssuesDefaults) {
  const Scenario ch3 = Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  const CameraParams& c3 = ch3.camera_for(2);
  EXPECT_TRUE(c3.enabled);
  EXPECT_EQ(c3.intrinsics.model, hal::CameraIntrinsics::Model::kPinholeRadial);
  EXPECT_EQ(c3.intrinsics.width, 2048);
  EXPECT_EQ(c3.intrinsics.height, 1536);
  EXPECT_DOUBLE_EQ(c3.intrinsics.k1, -0.08);
  EXPECT_DOUBLE_EQ(c3.rate_hz, 5);
  EXPECT_DOUBLE_EQ(c3.max_view_angle_rad, CameraParams::ch3().max_view_angle_rad);
  const Scenario ch1 = Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch1.yaml");
  const CameraParams& c1 = ch1.camera_for(1);
  EXPECT_EQ(c1.intrinsics.model, hal::CameraIntrinsics::Model::kEquidistant);
  EXPECT_EQ(c1.intrinsics.width, 752);
  EXPECT_EQ(c1.intrinsics.height, 480);
  EXPECT_DOUBLE_EQ(c1.rate_hz, 50);
  EXPECT_DOUBLE_EQ(c1.intrinsics.fx, 338);
  // Without a camera section: the preset follows the challenge (the platform means Challenge 1).
  EXPECT_EQ(Scenario::from_config(Config::parse("seed: 1\n", "x")).camera.intrinsics.width, 2048);
  EXPECT_EQ(Scenario::from_config(Config::parse("platform: {enabled: true}\n", "x"))
                .camera.intrinsics.width,
            752);
}

TEST(SimScenario, CameraKeysAndPerMavOverrides) {
  const Scenario s = Scenario::from_config(Config::parse(R"(
camera:
  preset: ch1
  model: pinhole_radial
  resolution: [640, 480]
  fov_deg: 90
  distortion: {k1: -0.1}
  rate_hz: 20
  mount: {offset_m: [0.1, 0, -0.05], pitch_deg: 30}
  lighting: {variation: false}
mavs:
  - {id: 1}
  - {id: 2, camera: {enabled: false}}
  - {id: 3, camera: {resolution: [320, 240], rate_hz: 10}}
)",
                                                         "cam.yaml"));
  const CameraParams& a = s.camera_for(1);
  EXPECT_EQ(a.intrinsics.model, hal::CameraIntrinsics::Model::kPinholeRadial);
  EXPECT_DOUBLE_EQ(a.intrinsics.fx, 320);  // 90 deg over 640 px
  EXPECT_DOUBLE_EQ(a.intrinsics.cx, 319.5);
  EXPECT_DOUBLE_EQ(a.intrinsics.k1, -0.1);
  EXPECT_DOUBLE_EQ(a.rate_hz, 20);
  EXPECT_FALSE(a.lighting_variation);
  EXPECT_DOUBLE_EQ(a.mount.pitch_deg, 30);
  EXPECT_DOUBLE_EQ(a.mount.offset_m.x(), 0.1);
  EXPECT_EQ(a.ground_downsample, 2);  // from the ch1 preset
  EXPECT_FALSE(s.camera_for(2).enabled);
  EXPECT_DOUBLE_EQ(s.camera_for(2).rate_hz, 20);  // the rest is the scenario's
  const CameraParams& c = s.camera_for(3);
  EXPECT_EQ(c.intrinsics.width, 320);
  EXPECT_DOUBLE_EQ(c.intrinsics.fx, 160);  // the same field of view at half the size
  EXPECT_DOUBLE_EQ(c.intrinsics.cx, 159.5);
  EXPECT_DOUBLE_EQ(c.rate_hz, 10);
  EXPECT_FALSE(c.lighting_variation);
  EXPECT_EQ(&s.camera_for(99), &s.camera);
}

TEST(SimScenario, BadCameraKeysAreRefusedWithTheirPlace) {
  auto error = [](const std::string& text) -> ConfigError {
    try {
      Scenario::from_config(Config::parse(text, "cam.yaml"));
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted: " << text;
    return ConfigError("", 0, 0, "", "");
  };
  const ConfigError unknown = error("camera:\n  enabled: true\n  fov: 90\n");
  EXPECT_EQ(unknown.line(), 3);
  EXPECT_GT(unknown.column(), 0);
  EXPECT_NE(std::string(unknown.what()).find("camera.fov"), std::string::npos) << unknown.what();
  EXPECT_NE(std::string(unknown.what()).find("cam.yaml"), std::string::npos) << unknown.what();
  EXPECT_EQ(error("mavs:\n  - id: 1\n    camera: {rate: 5}\n").line(), 3);
  EXPECT_EQ(error("camera: {model: pinhole}\n").key(), "camera.model");
  EXPECT_EQ(error("camera: {preset: ch2}\n").key(), "camera.preset");
  EXPECT_EQ(error("camera: {rate_hz: 0}\n").key(), "camera.rate_hz");
  EXPECT_EQ(error("camera: {resolution: [640]}\n").key(), "camera.resolution");
  EXPECT_EQ(error("camera: {fov_deg: 90, intrinsics: {fx: 1}}\n").key(), "camera.fov_deg");
  EXPECT_EQ(error("camera: {fov_deg: 200}\n").key(), "camera.fov_deg");
  EXPECT_EQ(error("camera: {intrinsics: {fx: -1}}\n").key(), "camera.intrinsics.fx");
  EXPECT_EQ(error("camera: {model: equidistant, distortion: {k1: 0.1}}\n").line(), 1);
  EXPECT_EQ(error("camera: {mount: {offset_m: [1, 2]}}\n").key(), "camera.mount.offset_m");
  EXPECT_EQ(error("camera: {ground_downsample: 0}\n").key(), "camera.ground_downsample");
}

}  // namespace
}  // namespace aerie::sim
