#include "protocol/config.hpp"

#include <gtest/gtest.h>

namespace aerie {
namespace {

const char* kFleet = R"(name: trial
fov_deg: 90
camera:
  width: 2048
  height: 1536
agents:
  - id: 1
    altitude_m: 5.0
  - id: 2
    altitude_m: 6.0
)";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsValuesMapsAndLists) {
  const Config c = Config::parse(kFleet, "fleet.yaml");
  EXPECT_EQ(c.get<std::string>("name"), "trial");
  EXPECT_DOUBLE_EQ(c.get<double>("fov_deg"), 90);
  EXPECT_EQ(c.child("camera").get<int>("width"), 2048);
  EXPECT_EQ(c.child("camera").get<int>("height"), 1536);
  const auto agents = c.children("agents");
  ASSERT_EQ(agents.size(), 2u);
  EXPECT_EQ(agents[1].get<int>("id"), 2);
  EXPECT_DOUBLE_EQ(agents[1].get<double>("altitude_m"), 6.0);
  EXPECT_DOUBLE_EQ(agents[0].get_or<double>("speed", 2.0), 2.0);
  EXPECT_EQ(agents[1].path(), "agents[1]");
  agents[0].get<double>("altitude_m");
  agents[0].get<int>("id");
  EXPECT_NO_THROW(c.reject_unknown());
}

TEST(Config, UnknownKeyNamesFileLineColumnAndKey) {
  const Config c = Config::parse("a: 1\ncamera:\n  widht: 3\n  height: 4\n", "x.yaml");
  c.get<int>("a");
  c.child("camera").get<int>("height");
  const std::string e = error_of([&] { c.reject_unknown(); });
  EXPECT_EQ(e, "x.yaml:3:3: key 'camera.widht': unknown key (valid here: height)");
}

TEST(Config, UnknownKeyInsideAListItem) {
  const Config c = Config::parse("agents:\n  - id: 1\n  - id: 2\n    altitud: 5\n", "f.yaml");
  for (const auto& a : c.children("agents")) a.get<int>("id");
  EXPECT_EQ(error_of([&] { c.reject_unknown(); }),
            "f.yaml:4:5: key 'agents[1].altitud': unknown key (valid here: id)");
}

TEST(Config, MissingKeyAndWrongTypeAreClear) {
  const Config c = Config::parse("camera:\n  width: wide\nn: ~\n", "c.yaml");
  EXPECT_EQ(error_of([&] { c.get<int>("fov"); }), "c.yaml:1:1: key 'fov': missing");
  EXPECT_EQ(error_of([&] { c.child("camera").get<int>("width"); }),
            "c.yaml:2:10: key 'camera.width': expected an integer, got 'wide'");
  EXPECT_EQ(error_of([&] { c.get<double>("n"); }), "c.yaml:3:4: key 'n': has no value");
  EXPECT_EQ(error_of([&] { c.get<std::vector<double>>("camera"); }),
            "c.yaml:2:3: key 'camera': expected a list of numbers, got 'a map'");
  EXPECT_EQ(error_of([&] { c.children("camera"); }), "c.yaml:2:3: key 'camera': expected a list");
}

// Found by fuzz/arena_yaml: a list or a map written where a key goes (a flow map's stray
// bracket) is a ConfigError at that key, not yaml-cpp's own conversion error.
TEST(Config, AListOrMapAsAKeyIsAnError) {
  const Config c = Config::parse("dropbox: {enu: [1, 2], [3, 4]: x}\n", "t.yaml");
  c.child("dropbox").get<std::vector<double>>("enu");
  EXPECT_EQ(error_of([&] { c.reject_unknown(); }),
            "t.yaml:1:24: key 'dropbox': a key must be a name, not a list");
  const Config top = Config::parse("? {a: 1}\n: 2\n", "m.yaml");
  EXPECT_EQ(error_of([&] { top.reject_unknown(); }), "m.yaml:1:3: a key must be a name, not a map");
}

TEST(Config, SyntaxErrorsAndBadDocuments) {
  EXPECT_EQ(error_of([] { Config::parse("a: [1, 2\n", "s.yaml"); }).substr(0, 7), "s.yaml:");
  EXPECT_EQ(error_of([] { Config::parse("- 1\n- 2\n", "l.yaml"); }),
            "l.yaml:1:1: the document must be a map of keys");
  EXPECT_EQ(error_of([] { Config::load("/nonexistent/aerie.yaml"); }),
            "/nonexistent/aerie.yaml: cannot open file (No such file or directory)");
}

TEST(Config, CallerChecksUseTheSameFormat) {
  const Config c = Config::parse("speed: -3\n", "v.yaml");
  EXPECT_EQ(std::string(c.error("speed", "must be positive").what()),
            "v.yaml:1:8: key 'speed': must be positive");
}

}  // namespace
}  // namespace aerie
