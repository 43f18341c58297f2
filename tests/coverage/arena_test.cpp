#include "coverage/arena.hpp"
#include "protocol/config.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace aerie::coverage {
namespace {

const std::string kData = std::string(AERIE_SOURCE_DIR) + "/tests/data/polygons/";

TEST(Arena, ReadsTheTaskArena) {
  const Arena a = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  EXPECT_NEAR(a.origin.latitude_deg, 24.4672, 1e-6);
  EXPECT_NEAR(a.origin.longitude_deg, 54.6031, 1e-6);
  ASSERT_EQ(a.boundary.outer.size(), 4u);
  EXPECT_NEAR(area(a.boundary), 90.0 * 60.0, 0.5);
  EXPECT_GT(signed_area(a.boundary.outer), 0);
  ASSERT_EQ(a.keepouts.size(), 2u);
  EXPECT_EQ(a.keepouts[0].name, "DZ");
  EXPECT_EQ(a.keepouts[1].name, "LZ");
  ASSERT_TRUE(a.dropbox.has_value());
  EXPECT_LT(a.dropbox->norm(), 1.0);  // the drop box is in the middle
  ASSERT_EQ(a.launches.size(), 3u);
  for (const auto& [id, p] : a.launches)
    EXPECT_LT(p.x(), -40) << "launch " << id << " on the west edge";
}

TEST(Arena, ReadsHolesWithClockwiseOrientation) {
  const Arena a = load_arena_geojson(kData + "rect_two_holes.geojson");
  ASSERT_EQ(a.boundary.holes.size(), 2u);
  for (const auto& h : a.boundary.holes) EXPECT_LT(signed_area(h), 0);
  EXPECT_LT(area(a.boundary), 160.0 * 100.0);
}

TEST(Arena, ReadsEveryShippedArena) {
  for (const char* f : {"l_field", "cup_octagon", "collinear_2575"}) {
    const Arena a = load_arena_geojson(kData + f + ".geojson");
    EXPECT_GT(area(a.boundary), 100) << f;
  }
}

std::string error_of(const std::string& text) {
  try {
    parse_arena_geojson(text, "in.geojson");
  } catch (const ArenaError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kSquare =
    R"({"type":"Feature","properties":{"role":"arena"},"geometry":{"type":"Polygon",
    "coordinates":[[[54.6,24.4],[54.601,24.4],[54.601,24.401],[54.6,24.401],[54.6,24.4]]]}})";

TEST(Arena, BadInputSaysWhatAndWhere) {
  EXPECT_EQ(error_of("{"), error_of("{").substr(0, 27) + error_of("{").substr(27));
  EXPECT_NE(error_of("{").find("in.geojson: not valid JSON"), std::string::npos);
  EXPECT_EQ(error_of(R"({"type":"FeatureCollection","features":[]})"),
            "in.geojson: no Polygon feature with \"role\": \"arena\"");
  EXPECT_EQ(
      error_of(R"({"type":"FeatureCollection","features":[)" + kSquare + "," + kSquare + "]}"),
      "in.geojson: feature 1 (arena): a second arena polygon (the first is feature 0 (arena))");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"keepout","name":"DZ"},"geometry":{"type":"Polygon","coordinates":[[[54.6,24.4],[54.601,24.4],[54.601,24.401],[54.6,24.402]]]}}]})"),
      "in.geojson: feature 0 (keepout 'DZ'), ring 0: the ring is not closed (RFC 7946: the last "
      "position repeats the first)");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"arena"},"geometry":{"type":"Polygon","coordinates":[[[54.6,24.4],[254.601,24.4],[54.601,24.401],[54.6,24.4]]]}}]})"),
      "in.geojson: feature 0 (arena), ring 0, position 1: longitude 254.601000 is outside "
      "-180..180");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[)" + kSquare +
          R"(,{"type":"Feature","properties":{"role":"launch"},"geometry":{"type":"Point","coordinates":[54.6,24.4]}}]})"),
      "in.geojson: feature 1 (launch): a launch point needs a positive integer properties.agent");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"lake"},"geometry":{"type":"Point","coordinates":[54.6,24.4]}}]})"),
      "in.geojson: feature 0 (lake): unknown role 'lake' (arena, keepout, dropbox or launch)");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"arena"},"geometry":{"type":"Polygon","coordinates":[[[54.6,24.4],[54.601,24.4],[54.602,24.4],[54.6,24.4]]]}}]})"),
      "in.geojson: feature 0 (arena), ring 0: the ring encloses no area");
  EXPECT_NE(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":null,"geometry":{"type":"Point","coordinates":[1,2]}}]})")
          .find("properties.role is missing"),
      std::string::npos);
}

// Found by fuzz/arena_geojson: JSON that parses but is not of the expected types, or a number
// beyond a double, is an ArenaError naming the input like any other bad input (before, nlohmann's
// own exception escaped, and `aerie plan` or aerie-gs exited without naming the file).
TEST(Arena, JsonOfTheWrongTypesOrOutOfRangeIsAnArenaError) {
  EXPECT_EQ(error_of(R"({"type":["FeatureCollection"],"features":[]})"),
            "in.geojson: expected a GeoJSON FeatureCollection with a \"features\" array");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":7,"properties":{"role":"arena"}}]})"),
      "in.geojson: feature 0 (arena): expected a Feature with a geometry");
  EXPECT_EQ(
      error_of(
          R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"dropbox"},"geometry":{"type":{},"coordinates":[1,2]}}]})"),
      "in.geojson: feature 0 (dropbox): a dropbox must be a Point, not ''");
  EXPECT_NE(error_of(R"({"type":"FeatureCollection","features":[1e400]})")
                .find("in.geojson: not valid JSON"),
            std::string::npos);
}

class ArenaYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("aerie_arena_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::filesystem::path dir_;
};

TEST_F(ArenaYaml, TheShippedYamlMatchesTheGeojson) {
  const Arena y = load_arena(std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml");
  const Arena g = load_arena(kData + "mbzirc_ch3.geojson");
  EXPECT_NEAR(area(y.boundary), area(g.boundary), 0.01);
  ASSERT_EQ(y.keepouts.size(), g.keepouts.size());
  for (std::size_t i = 0; i < y.keepouts.size(); ++i) {
    EXPECT_EQ(y.keepouts[i].name, g.keepouts[i].name);
    EXPECT_NEAR(std::abs(signed_area(y.keepouts[i].ring)),
                std::abs(signed_area(g.keepouts[i].ring)), 0.01);
  }
  ASSERT_EQ(y.launches.size(), 3u);
  EXPECT_LT((y.launches.at(2) - g.launches.at(2)).norm(), 0.01);
}

TEST_F(ArenaYaml, PointsAtAGeojsonOrListsWgs84Corners) {
  const auto p = write("a.yaml", "geojson: " + kData + "l_field.geojson\n");
  EXPECT_NEAR(area(load_arena(p).boundary), area(load_arena(kData + "l_field.geojson").boundary),
              1e-9);
  const auto w = write("w.yaml",
                       "arena:\n  wgs84: [[54.600, 24.400], [54.601, 24.400], [54.601, 24.401], "
                       "[54.600, 24.401]]\n");
  const Arena a = load_arena(w);
  EXPECT_NEAR(a.origin.latitude_deg, 24.4005, 1e-9);
  EXPECT_GT(area(a.boundary), 100 * 100);
  EXPECT_GT(signed_area(a.boundary.outer), 0);
}

TEST_F(ArenaYaml, BadYamlNamesFileLineAndKey) {
  auto error_of = [&](const std::string& text) {
    try {
      load_arena(write("bad.yaml", text));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("arena:\n  enu: [[0, 0], [1, 0], [1, 1]]\n").find("needs an 'origin'"),
            std::string::npos);
  EXPECT_NE(error_of("origin: {latitude: 1, longitude: 2}\narena:\n  enu: [[0, 0], [1, 0]]\n")
                .find("bad.yaml:3:8: key 'arena.enu': a ring needs at least 3 points"),
            std::string::npos);
  EXPECT_NE(
      error_of("origin: {latitude: 1, longitude: 2}\narena:\n  enu: [[0, 0], [9, 0], [9, 9]]\n"
               "keepout: []\n")
          .find("bad.yaml:4:1: key 'keepout': unknown key"),
      std::string::npos);
  EXPECT_NE(
      error_of("origin: {latitude: 1, longitude: 2}\narena:\n  enu: [[0, 0], [9, 0], [9, 9]]\n"
               "launches: [{agent: 1, enu: [1, 1]}, {agent: 1, enu: [2, 2]}]\n")
          .find("a second launch point for agent 1"),
      std::string::npos);
}

TEST(ArenaYamlText, ReadsTheShippedYamlFromTextAndRefusesAFileReference) {
  std::ifstream in(std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Arena t = parse_arena_yaml(text, "body");
  const Arena f = load_arena(std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml");
  EXPECT_NEAR(area(t.boundary), area(f.boundary), 1e-9);
  ASSERT_EQ(t.keepouts.size(), 2u);
  EXPECT_EQ(t.keepouts[1].name, "LZ");
  // JSON in the YAML's keys is YAML.
  const Arena j = parse_arena_yaml(
      R"({"origin": {"latitude": 24.4672, "longitude": 54.6031},
          "arena": {"enu": [[-45, -30], [45, -30], [45, 30], [-45, 30]]},
          "keepouts": [{"name": "DZ", "enu": [[-5, -5], [9, -5], [9, 5], [-5, 5]]}]})",
      "body");
  EXPECT_NEAR(std::abs(signed_area(j.keepouts[0].ring)), 14.0 * 10.0, 1e-9);
  try {
    parse_arena_yaml("geojson: /etc/passwd\n", "body");
    ADD_FAILURE() << "a file reference in text was read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("body:1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot name a file"), std::string::npos) << e.what();
  }
  try {
    parse_arena_yaml("origin: {latitude: 1, longitude: 2}\narena:\n  enu: [[0, 0], [1, 0]]\n",
                     "body");
    ADD_FAILURE() << "a two-point ring was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("body:3:8: key 'arena.enu'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aerie::coverage
