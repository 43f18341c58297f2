// The fleet file: duplicate ids, unknown keys and bad values refused with file:line:col; launch
// points in enu, WGS84 or from the arena.
#include "groundstation/fleet_config.hpp"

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

}  // namespace
}  // namespace aerie::mission_test
