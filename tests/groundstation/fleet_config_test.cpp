// The fleet file's key table: it documents every key the loader reads, and an unknown key's
// error lists the valid keys of its map.
#include "groundstation/fleet_config.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace aerie {
namespace {

std::string fleet_error(const std::string& text) {
  try {
    parse_fleet(text, "fleet.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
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
        "agents[].launch.longitude"})
    EXPECT_TRUE(documented.contains(k)) << k;
  // Every documented key is one the loader takes.
  EXPECT_EQ(fleet_error("camera: {fov_deg: 80, aspect: 0.75, overlap: 0.1}\nspeed_mps: 2\n"
                        "acceleration_mps2: 4\naltitude_m: 5\naltitude_step_m: 1\nagents:\n"
                        "  - {id: 1, altitude_m: 5, launch: {east: 1, north: 2}}\n"
                        "  - {id: 2, launch: {latitude: 24.4, longitude: 54.6}}\n"),
            "(no error)");
}

TEST(FleetConfig, AnUnknownKeyListsTheValidKeysOfItsMap) {
  EXPECT_EQ(fleet_error("agents:\n  - id: 1\n    altitud: 5\n"),
            "fleet.yaml:3:5: key 'agents[0].altitud': unknown key (valid here: altitude_m, id, "
            "launch)");
  EXPECT_EQ(fleet_error("camera: {fov: 80}\nagents:\n  - id: 1\n"),
            "fleet.yaml:1:10: key 'camera.fov': unknown key (valid here: aspect, fov_deg, "
            "overlap)");
}

}  // namespace
}  // namespace aerie
