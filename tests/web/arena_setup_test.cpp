// The arena set-up's inputs: an arena body as GeoJSON or arena YAML (errors naming where), and
// planning requests against the MBZIRC fleet file (defaults, overrides, bad values named).
#include "web/arena_setup.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "protocol/input_error.hpp"

namespace aerie::web {
namespace {

using nlohmann::json;

std::string read(const std::string& relative) {
  std::ifstream in(std::string(AERIE_SOURCE_DIR) + "/" + relative);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(const std::string& body) {
  try {
    parse_arena_body(body, "POST /api/arena");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ArenaSetup, ReadsTheMbzircArenaAsGeojsonAndAsYaml) {
  const coverage::Arena g = parse_arena_body(read("deploy/arenas/mbzirc_ch3.geojson"), "g");
  const coverage::Arena y = parse_arena_body(read("deploy/arenas/mbzirc_ch3.yaml"), "y");
  ASSERT_EQ(g.keepouts.size(), 2u);
  ASSERT_EQ(y.keepouts.size(), 2u);
  EXPECT_NEAR(coverage::area(g.boundary), coverage::area(y.boundary), 0.01);
  EXPECT_EQ(y.launches.size(), 3u);
}

TEST(ArenaSetup, BadArenaBodiesNameWhereAndWhat) {
  EXPECT_NE(error_of("arena: [1, 2\n").find("POST /api/arena"), std::string::npos);
  EXPECT_NE(error_of("").find("POST /api/arena"), std::string::npos);
  EXPECT_NE(error_of("{\"type\": \"FeatureCollection\", \"features\": []}").find("POST /api/arena"),
            std::string::npos);
  const std::string ring =
      error_of("origin: {latitude: 24, longitude: 54}\narena:\n  enu: [[0, 0], [1, 0]]\n");
  EXPECT_NE(ring.find("POST /api/arena:3:8"), std::string::npos) << ring;
  EXPECT_NE(ring.find("at least 3 points"), std::string::npos) << ring;
  EXPECT_NE(error_of("geojson: /etc/passwd\n").find("cannot name a file"), std::string::npos);
  // Larger than the planner takes: refused here, before any planning.
  const std::string huge = error_of(
      "origin: {latitude: 24, longitude: 54}\narena:\n"
      "  enu: [[0, 0], [90000, 0], [90000, 60], [0, 60]]\n");
  EXPECT_NE(huge.find("POST /api/arena: the arena is 90000 m east"), std::string::npos) << huge;
}

TEST(ArenaSetup, PlanRequestDefaultsAreTheFleetFiles) {
  const FleetConfig fleet =
      load_fleet(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
  const coverage::Arena arena = parse_arena_body(read("deploy/arenas/mbzirc_ch3.yaml"), "y");
  const PlanRequest r = parse_plan_request(json::object(), arena, fleet);
  ASSERT_EQ(r.agents.size(), 3u);
  EXPECT_DOUBLE_EQ(r.agents[2].altitude_m, 7);
  EXPECT_DOUBLE_EQ(r.params.fov_deg, fleet.params.fov_deg);
  EXPECT_LT((r.agents[1].launch - arena.launches.at(2)).norm(), 1e-9);
  const json d = plan_request_defaults(fleet, arena);
  EXPECT_EQ(d["mavs"], 3);
  EXPECT_EQ(d["fleet_ids"], json::array({1, 2, 3}));
  EXPECT_EQ(d["altitudes"], json::array({5.0, 6.0, 7.0}));
}

TEST(ArenaSetup, PlanRequestOverridesCountAltitudesAndCamera) {
  const FleetConfig fleet =
      load_fleet(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
  const coverage::Arena arena = parse_arena_body(read("deploy/arenas/mbzirc_ch3.yaml"), "y");
  const PlanRequest r = parse_plan_request(json{{"mavs", 2},
                                                {"altitude_m", 10},
                                                {"altitude_step_m", 2},
                                                {"fov_deg", 60},
                                                {"overlap", 0.3}},
                                           arena, fleet);
  ASSERT_EQ(r.agents.size(), 2u);
  EXPECT_EQ(r.agents[1].id, 2);
  EXPECT_DOUBLE_EQ(r.agents[0].altitude_m, 10);
  EXPECT_DOUBLE_EQ(r.agents[1].altitude_m, 12);
  EXPECT_DOUBLE_EQ(r.params.fov_deg, 60);
  EXPECT_DOUBLE_EQ(r.params.overlap, 0.3);
  const PlanRequest one = parse_plan_request(json{{"altitudes", {8}}}, arena, fleet);
  for (const auto& a : one.agents) EXPECT_DOUBLE_EQ(a.altitude_m, 8);
}

TEST(ArenaSetup, BadPlanRequestsNameTheKey) {
  const FleetConfig fleet =
      load_fleet(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
  const coverage::Arena arena = parse_arena_body(read("deploy/arenas/mbzirc_ch3.yaml"), "y");
  auto error = [&](const json& body) {
    try {
      parse_plan_request(body, arena, fleet);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error(json::array()).find("JSON object"), std::string::npos);
  EXPECT_NE(error(json{{"mavs", 4}}).find("\"mavs\""), std::string::npos);
  EXPECT_NE(error(json{{"mavs", 0}}).find("1..3"), std::string::npos);
  EXPECT_NE(error(json{{"mavs", 1.5}}).find("\"mavs\""), std::string::npos);
  EXPECT_NE(error(json{{"fov_deg", "wide"}}).find("\"fov_deg\""), std::string::npos);
  EXPECT_NE(error(json{{"fov_deg", 200}}).find("field of view"), std::string::npos);
  EXPECT_NE(error(json{{"overlap", 1.0}}).find("overlap"), std::string::npos);
  EXPECT_NE(error(json{{"altitudes", {5, 6}}}).find("\"altitudes\""), std::string::npos);
  EXPECT_NE(error(json{{"altitudes", {-1}}}).find("positive"), std::string::npos);
  EXPECT_NE(error(json{{"speed", 3}}).find("unknown key \"speed\""), std::string::npos);
}

}  // namespace
}  // namespace aerie::web
