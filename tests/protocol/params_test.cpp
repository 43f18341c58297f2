// The parameter table: binding to struct fields, defaults kept, unknown keys, wrong types and
// out-of-range values refused with file:line:col, and the documentation it prints.
#include "protocol/params.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace aerie::params {
namespace {

struct Mpc {
  double horizon_s = 2.0;
  int steps = 20;
};

struct Settings {
  Mpc mpc;
  bool enabled = true;
  Duration timeout = std::chrono::milliseconds(1500);
  std::string name = "alpha";
  double gain = 0.1;
};

Table<Settings> table() {
  Table<Settings> t;
  t.add("control.mpc.horizon_s", "s", Range::between(0.1, 10), "Prediction horizon.",
        &Settings::mpc, &Mpc::horizon_s);
  t.add("control.mpc.steps", "-", Range::between(1, 100), "Steps of the horizon.", &Settings::mpc,
        &Mpc::steps);
  t.add("control.gain", "1/s", Range::positive(), "A gain.", &Settings::gain);
  t.add("enabled", "-", Range::any(), "Whether it runs.", &Settings::enabled);
  t.add("link.timeout_s", "s", Range::at_least(0), "Silence before fallback.", &Settings::timeout);
  t.add("name", "-", Range::any(), "What it is called.", &Settings::name);
  return t;
}

Settings parse(const std::string& text, const std::string& source = "p.yaml") {
  Settings s;
  table().apply(Config::parse(text, source), s);
  return s;
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Params, BindsGivenValuesAndKeepsTheDefaultsOfTheOthers) {
  const Settings s = parse("control:\n  mpc:\n    steps: 40\nlink: {timeout_s: 0.25}\n");
  EXPECT_EQ(s.mpc.steps, 40);
  EXPECT_DOUBLE_EQ(s.mpc.horizon_s, 2.0);
  EXPECT_EQ(s.timeout, std::chrono::milliseconds(250));
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.name, "alpha");
  EXPECT_DOUBLE_EQ(s.gain, 0.1);
}

TEST(Params, AnEmptyFileIsTheDefaults) {
  const Settings s = parse("{}\n");
  EXPECT_EQ(s.mpc.steps, 20);
  EXPECT_EQ(s.timeout, std::chrono::milliseconds(1500));
}

TEST(Params, UnknownKeyIsRefusedListingTheValidKeysOfItsMap) {
  EXPECT_EQ(error_of("control:\n  mpc:\n    horizon_s: 3\n    stpes: 4\n"),
            "p.yaml:4:5: key 'control.mpc.stpes': unknown key (valid here: horizon_s, steps)");
  EXPECT_EQ(error_of("contrl: {gain: 1}\n"),
            "p.yaml:1:1: key 'contrl': unknown key (valid here: control, enabled, link, name)");
}

TEST(Params, OutOfRangeValueIsRefusedWithItsPlace) {
  EXPECT_EQ(error_of("control:\n  mpc: {horizon_s: 0.05}\n"),
            "p.yaml:2:20: key 'control.mpc.horizon_s': 0.05 is out of range (0.1 .. 10)");
  EXPECT_EQ(error_of("control:\n  gain: 0\n"),
            "p.yaml:2:9: key 'control.gain': 0 is out of range (> 0)");
  EXPECT_EQ(error_of("link:\n  timeout_s: -1\n"),
            "p.yaml:2:14: key 'link.timeout_s': -1 is out of range (>= 0)");
  EXPECT_EQ(error_of("control:\n  gain: .nan\n"),
            "p.yaml:2:9: key 'control.gain': nan is out of range (> 0)");
}

TEST(Params, WronglyTypedValueIsRefusedWithItsPlace) {
  EXPECT_EQ(error_of("control:\n  mpc: {steps: 2.5}\n"),
            "p.yaml:2:16: key 'control.mpc.steps': expected an integer, got '2.5'");
  EXPECT_EQ(error_of("enabled: maybe\n"),
            "p.yaml:1:10: key 'enabled': expected true or false, got 'maybe'");
  EXPECT_EQ(error_of("control: 3\n"), "p.yaml:1:10: key 'control': expected a map of keys");
}

TEST(Params, PrintsItsDocumentation) {
  const std::vector<Spec> specs = table().specs();
  ASSERT_EQ(specs.size(), 6u);
  EXPECT_EQ(specs[0].name, "control.mpc.horizon_s");
  EXPECT_EQ(specs[0].type, "real");
  EXPECT_EQ(specs[0].unit, "s");
  EXPECT_EQ(specs[0].default_value, "2");
  EXPECT_EQ(specs[0].range, "0.1 .. 10");
  EXPECT_EQ(specs[4].default_value, "1.5");
  std::ostringstream out;
  print_table(out, specs);
  EXPECT_NE(out.str().find("| name | type | unit | default | range | description |"),
            std::string::npos);
  EXPECT_NE(out.str().find("| `control.gain` | real | 1/s | 0.1 | > 0 | A gain. |"),
            std::string::npos);
}

TEST(Params, ItsYamlReadsBackToTheSameValues) {
  Settings changed;
  changed.mpc.horizon_s = 0.3;
  changed.mpc.steps = 7;
  changed.enabled = false;
  changed.timeout = std::chrono::milliseconds(200);
  changed.gain = 1e-7;
  const std::string text = table().yaml(changed);
  EXPECT_NE(text.find("control:\n  mpc:\n"), std::string::npos) << text;
  const Settings s = parse(text);
  EXPECT_EQ(s.mpc.horizon_s, 0.3);
  EXPECT_EQ(s.mpc.steps, 7);
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.timeout, std::chrono::milliseconds(200));
  EXPECT_EQ(s.gain, 1e-7);
  EXPECT_EQ(table().specs(s)[0].default_value, "0.3");
}

TEST(Params, ANameDeclaredTwiceOrAsASectionIsRefused) {
  Table<Settings> t;
  t.add("a.b", "-", Range::any(), "x", &Settings::gain);
  EXPECT_THROW(t.add("a.b", "-", Range::any(), "x", &Settings::gain), std::invalid_argument);
  EXPECT_THROW(t.add("a", "-", Range::any(), "x", &Settings::gain), std::invalid_argument);
  EXPECT_THROW(t.add("a.b.c", "-", Range::any(), "x", &Settings::gain), std::invalid_argument);
  EXPECT_THROW(t.add("a..c", "-", Range::any(), "x", &Settings::gain), std::invalid_argument);
}

TEST(Params, RangeText) {
  EXPECT_EQ(Range::any().text(), "any");
  EXPECT_EQ(Range::between(0, 1).text(), "0 .. 1");
  EXPECT_EQ(Range::positive().text(), "> 0");
  EXPECT_EQ(Range::at_least(1).text(), ">= 1");
  EXPECT_TRUE(Range::between(0, 1).contains(1));
  EXPECT_FALSE(Range::positive().contains(0));
  EXPECT_EQ(format_number(1e-7), "1e-07");
  EXPECT_EQ(format_number(0.0049), "0.0049");
}

}  // namespace
}  // namespace aerie::params
