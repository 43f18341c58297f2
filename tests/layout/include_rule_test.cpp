#include "tests/layout/include_rule.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace aerie::layout {
namespace {

namespace fs = std::filesystem;

class IncludeRule : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(0x1ac1);
    root_ = fs::temp_directory_path() /
            ("aerie_include_rule_" + std::to_string(rng()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    write("README.md",
          "# tree\n\n| folder | owns | may use |\n| --- | --- | --- |\n"
          "| `protocol/` | bottom | — |\n"
          "| `agent/hal/` | hal | `protocol/` |\n"
          "| `agent/` | agent | `protocol/` |\n"
          "| `sim/` | world | `protocol/`, `agent/hal/` |\n"
          "| `cli/` | command line | anything but `tests/` |\n"
          "| `tests/` | tests | anything |\n\nAfter the table.\n| not | a | row |\n");
  }
  void TearDown() override { fs::remove_all(root_); }

  void write(const std::string& rel, const std::string& text) {
    fs::create_directories((root_ / rel).parent_path());
    std::ofstream(root_ / rel) << text;
  }
  std::vector<Violation> check() { return check_tree(root_, read_rules(root_ / "README.md")); }

  fs::path root_;
};

TEST_F(IncludeRule, ReadsEveryRowOfTheTableAndNothingAfterIt) {
  const std::vector<FolderRule> rules = read_rules(root_ / "README.md");
  ASSERT_EQ(rules.size(), 6u);
  EXPECT_EQ(rules[0].folder, "protocol");
  EXPECT_TRUE(rules[0].uses.empty());
  EXPECT_EQ(rules[3].uses, (std::vector<std::string>{"protocol", "agent/hal"}));
  EXPECT_TRUE(rules[4].anything);
  EXPECT_EQ(rules[4].except, std::vector<std::string>{"tests"});
  EXPECT_EQ(rules[1].line, 6);
}

TEST_F(IncludeRule, AllowedIncludesPass) {
  write("protocol/bus.hpp",
        "#include <vector>\n#include \"protocol/time.hpp\"\n#include \"local.hpp\"\n");
  write("agent/node.cpp",
        "#include \"agent/hal/hal.hpp\"\n#include \"aerie_msgs/odometry_t.hpp\"\n");
  write("sim/world.cpp", "#include \"agent/hal/hal.hpp\"\n#include \"protocol/bus.hpp\"\n");
  write("cli/main.cpp", "#include \"sim/world.hpp\"\n#include \"agent/node.hpp\"\n");
  write("tests/t.cpp", "#include \"cli/x.hpp\"\n#include \"tests/h.hpp\"\n");
  EXPECT_TRUE(check().empty());
}

TEST_F(IncludeRule, WrongWayIncludeIsNamedWithFileAndLine) {
  write("agent/main.cpp",
        "// the agent\n#include \"protocol/bus.hpp\"\n#include \"sim/remote_hal.hpp\"\n");
  const std::vector<Violation> v = check();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].file, "agent/main.cpp");
  EXPECT_EQ(v[0].line, 3);
  EXPECT_EQ(v[0].included, "sim/remote_hal.hpp");
  EXPECT_NE(v[0].message.find("agent/main.cpp:3: includes \"sim/remote_hal.hpp\" (sim/), but "
                              "agent/ may use protocol/"),
            std::string::npos)
      << v[0].message;
}

TEST_F(IncludeRule, SubFolderMayNotIncludeItsParent) {
  write("agent/hal/hal.hpp", "#include \"agent/node.hpp\"\n");
  const std::vector<Violation> v = check();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].file, "agent/hal/hal.hpp");
}

TEST_F(IncludeRule, AFolderUsedByPathMeansOnlyThatSubFolder) {
  write("sim/world.cpp", "#include \"agent/hal/hal.hpp\"\n#include \"agent/node.hpp\"\n");
  const std::vector<Violation> v = check();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].included, "agent/node.hpp");
}

TEST_F(IncludeRule, GeneratedMessagesBelongToProtocol) {
  write("protocol/codec.hpp", "#include \"aerie_msgs/header_t.hpp\"\n");
  write("agent/hal/hal.hpp", "#include \"aerie_msgs/rtk_fix_t.hpp\"\n");
  EXPECT_TRUE(check().empty());
  write("protocol/bad.hpp", "#include \"agent/hal/hal.hpp\"\n");
  EXPECT_EQ(check().size(), 1u);
}

TEST_F(IncludeRule, AnythingButExcludesTheNamedFolders) {
  write("cli/main.cpp", "  #  include \"tests/helper.hpp\"\n");
  const std::vector<Violation> v = check();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].message.find("anything but tests/"), std::string::npos) << v[0].message;
}

TEST_F(IncludeRule, FolderWithoutRowIsAViolation) {
  write("extra/thing.cpp", "int x;\n");
  const std::vector<Violation> v = check();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].message.find("no row in the layout table"), std::string::npos);
}

TEST_F(IncludeRule, BuildAndHiddenFoldersAreSkipped) {
  write("build/generated/x.hpp", "#include \"anything/at/all.hpp\"\n");
  write(".git/x.hpp", "#include \"anything/at/all.hpp\"\n");
  EXPECT_TRUE(check().empty());
}

TEST_F(IncludeRule, ReadmeWithoutTableIsRefused) {
  write("README.md", "# no table\n| a | b |\n| - | - |\n");
  EXPECT_THROW(read_rules(root_ / "README.md"), std::runtime_error);
  write("README.md", "| folder | may use |\n| --- | --- |\n| two `a/` `b/` | — |\n");
  EXPECT_THROW(read_rules(root_ / "README.md"), std::runtime_error);
}

}  // namespace
}  // namespace aerie::layout
