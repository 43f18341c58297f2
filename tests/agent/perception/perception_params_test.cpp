// The perception parameter table: deploy/agent/perception.yaml is every parameter at its
// default; a file overrides what it gives; bad files are refused with file:line:col.
#include "agent/perception/perception_params.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace aerie::perception {
namespace {

PerceptionConfig parse(const std::string& text) {
  PerceptionConfig c;
  perception_params().apply(Config::parse(text, "test.yaml"), c);
  return c;
}

std::string refusal(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(PerceptionParams, DeployedFileIsTheDefaults) {
  std::ifstream in(std::string(AERIE_SOURCE_DIR) + "/deploy/agent/perception.yaml");
  ASSERT_TRUE(in) << "deploy/agent/perception.yaml missing";
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(file.str(), perception_params().yaml())
      << "regenerate with: aerie detect --print-params-yaml > deploy/agent/perception.yaml";
  const PerceptionConfig d =
      load_perception_params(std::string(AERIE_SOURCE_DIR) + "/deploy/agent/perception.yaml");
  EXPECT_EQ(d.colours.red.a.lo, PerceptionConfig{}.colours.red.a.lo);
}

TEST(PerceptionParams, FileOverridesWhatItGives) {
  const PerceptionConfig c = parse(
      "white_balance: [0.9, 1.0, 1.2]\n"
      "colour:\n  red:\n    a: [40, 90]\n"
      "shape:\n  disc:\n    size_ratio: [0.5, 2]\n");
  EXPECT_EQ(c.white_balance[2], 1.2);
  EXPECT_EQ(c.colours.red.a.lo, 40);
  EXPECT_EQ(c.colours.red.a.hi, 90);
  EXPECT_EQ(c.colours.red.b.lo, PerceptionConfig{}.colours.red.b.lo);
  EXPECT_EQ(c.shape.disc_size_ratio.hi, 2);
}

TEST(PerceptionParams, BadFilesAreRefusedWithTheirPlace) {
  EXPECT_NE(refusal("colour:\n  red:\n    a: [90, 40]\n").find("low end exceeds"),
            std::string::npos);
  EXPECT_NE(refusal("colour:\n  red:\n    a: [40]\n").find("test.yaml:3"), std::string::npos);
  EXPECT_NE(refusal("colour:\n  purple:\n    a: [1, 2]\n").find("purple"), std::string::npos);
  EXPECT_NE(refusal("white_balance: [1, 1]\n").find("3 numbers"), std::string::npos);
  EXPECT_NE(refusal("white_balance: [1, 1, 9]\n").find("out of range"), std::string::npos);
  EXPECT_NE(refusal("search:\n  coarse_step_px: 0\n").find("out of range"), std::string::npos);
}

}  // namespace
}  // namespace aerie::perception
