// The fleet file: duplicate ids, unknown keys and bad values refused with file:line:col; launch
// points in enu, WGS84 or from the arena; the key table documents every key the loader reads.
#include "groundstation/fleet_config.hpp"

#include "aerie_msgs/object_color_t.hpp"

#include <set>
#include <string>

#include "tests/groundstation/mission_test_rig.hpp"

namespace aerie::mission_test {
namespace {

std::string fleet_error(const std::string& text) {
  try {
    parse_fleet(text, "fleet.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FleetConfig, DuplicateIdsAreRefused) {
  const std::string e = fleet_error(
      "agents:\n"
      "  - id: 1\n"
      "  - id: 2\n"
      "  - id: 2\n");
  EXPECT_NE(e.find("fleet.yaml:4:9"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate agent id 2 (also agents[1])"), std::string::npos) << e;
}

TEST(FleetConfig, UnknownKeysAndBadValuesAreRefused) {
  EXPECT_NE(fleet_error("agents:\n  - id: 1\n    altitud: 5\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(fleet_error("camera: {fov_deg: 190}\nagents:\n  - id: 1\n").find("(0, 180)"),
            std::string::npos);
  EXPECT_NE(fleet_error("agents: []\n").find("at least one agent"), std::string::npos);
  EXPECT_NE(fleet_error("agents:\n  - id: 1\n    launch: {east: 1, latitude: 2}\n")
                .find("either east and north"),
            std::string::npos);
}

TEST(FleetConfig, LaunchPointsInEnuOrWgs84OrFromTheArena) {
  const coverage::Arena arena = coverage::load_arena_geojson(kArena);
  const FleetConfig f = parse_fleet(
      "camera: {fov_deg: 80, aspect: 0.75}\n"
      "speed_mps: 3\n"
      "agents:\n"
      "  - id: 1\n"
      "  - id: 7\n"
      "    altitude_m: 9\n"
      "    launch: {east: 10, north: -5}\n"
      "  - id: 8\n"
      "    launch: {latitude: 24.4672, longitude: 54.6031}\n",
      "fleet.yaml");
  const auto specs = agent_specs(f, arena);
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[0].launch, arena.launches.at(1));
  EXPECT_DOUBLE_EQ(specs[0].altitude_m, 5);
  EXPECT_EQ(specs[1].launch, coverage::Point(10, -5));
  EXPECT_DOUBLE_EQ(specs[1].altitude_m, 9);
  EXPECT_NEAR(specs[2].launch.norm(), 0, 1e-3);  // the arena's origin (bbox centre) to 7 digits
  EXPECT_DOUBLE_EQ(specs[2].altitude_m, 7);
  EXPECT_DOUBLE_EQ(f.params.fov_deg, 80);
  EXPECT_DOUBLE_EQ(f.params.kinematics.speed, 3);
  // The deployed example loads.
  EXPECT_EQ(load_fleet(kFleet).agents.size(), 3u);
}

TEST(FleetConfig, TheKeyTableDocumentsEveryKey) {
  std::set<std::string> documented;
  for (const params::Spec& k : fleet_keys()) {
    EXPECT_TRUE(documented.insert(k.name).second) << k.name;
    EXPECT_FALSE(k.type.empty() || k.unit.empty() || k.range.empty() || k.description.empty())
        << k.name;
  }
  for (const char* k :
       {"camera.fov_deg", "camera.aspect", "camera.overlap", "speed_mps", "acceleration_mps2",
        "altitude_m", "altitude_step_m", "agents", "agents[].id", "agents[].altitude_m",
        "agents[].launch.east", "agents[].launch.north", "agents[].launch.latitude",
        "agents[].launch.longitude", "points.red", "points.green", "points.blue", "points.yellow",
        "points.orange"})
    EXPECT_TRUE(documented.contains(k)) << k;
  // Every documented key is one the loader takes.
  EXPECT_EQ(fleet_error("camera: {fov_deg: 80, aspect: 0.75, overlap: 0.1}\nspeed_mps: 2\n"
                        "acceleration_mps2: 4\naltitude_m: 5\naltitude_step_m: 1\nagents:\n"
                        "  - {id: 1, altitude_m: 5, launch: {east: 1, north: 2}}\n"
                        "  - {id: 2, launch: {latitude: 24.4, longitude: 54.6}}\n"
                        "points: {red: 1, green: 2, blue: 4, yellow: 4, orange: 0}\n"),
            "(no error)");
}

TEST(FleetConfig, PointsTableOverTheDefaults) {
  using C = aerie_msgs::object_color_t;
  const FleetConfig d = parse_fleet("agents:\n  - id: 1\n", "fleet.yaml");
  EXPECT_EQ(d.points.points(C::RED), 1);
  EXPECT_EQ(d.points.points(C::GREEN), 2);
  EXPECT_EQ(d.points.points(C::BLUE), 4);
  EXPECT_EQ(d.points.points(C::YELLOW), 4);
  EXPECT_EQ(d.points.points(C::ORANGE), 0);
  const FleetConfig f =
      parse_fleet("points: {red: 3, orange: 10}\nagents:\n  - id: 1\n", "fleet.yaml");
  EXPECT_EQ(f.points.points(C::RED), 3);
  EXPECT_EQ(f.points.points(C::GREEN), 2);
  EXPECT_EQ(f.points.points(C::ORANGE), 10);
  EXPECT_EQ(fleet_error("points: {purple: 3}\nagents:\n  - id: 1\n"),
            "fleet.yaml:1:10: key 'points.purple': unknown key (valid here: blue, green, orange, "
            "red, yellow)");
  EXPECT_EQ(fleet_error("points: {red: -1}\nagents:\n  - id: 1\n"),
            "fleet.yaml:1:15: key 'points.red': must be in 0..1000");
}

TEST(FleetConfig, AnUnknownKeyListsTheValidKeysOfItsMap) {
  EXPECT_EQ(fleet_error("agents:\n  - id: 1\n    altitud: 5\n"),
            "fleet.yaml:3:5: key 'agents[0].altitud': unknown key (valid here: altitude_m, id, "
            "launch)");
  EXPECT_EQ(fleet_error("camera: {fov: 80}\nagents:\n  - id: 1\n"),
            "fleet.yaml:1:10: key 'camera.fov': unknown key (valid here: aspect, fov_deg, "
            "overlap)");
}

TEST(FleetConfig, APlatformTrackMakesItAChallenge1Fleet) {
  const FleetConfig ch1 = load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc1.yaml");
  ASSERT_TRUE(ch1.platform_track);
  EXPECT_EQ(ch1.platform_track->centre, Eigen::Vector2d(0, 0));
  EXPECT_EQ(ch1.platform_track->heading_deg, 0);
  EXPECT_FALSE(load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml").platform_track);
  const FleetConfig turned = parse_fleet(
      "agents:\n  - id: 1\nplatform_track: {east: 3.5, north: -2, heading_deg: 30}\n", "f.yaml");
  ASSERT_TRUE(turned.platform_track);
  EXPECT_EQ(turned.platform_track->centre, Eigen::Vector2d(3.5, -2));
  EXPECT_EQ(turned.platform_track->heading_deg, 30);
  for (const char* bad :
       {"platform_track: {east: 0, north: 0, heading_deg: 400}\n",
        "platform_track: {east: 0, north: 0}\n", "platform_track: {east: 0, heading_deg: 0}\n"}) {
    const std::string e = fleet_error(std::string("agents:\n  - id: 1\n") + bad);
    EXPECT_NE(e.find("fleet.yaml:3:"), std::string::npos) << bad << ": " << e;
  }
}

}  // namespace
}  // namespace aerie::mission_test
