#include "protocol/roster.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text) {
  try {
    Roster::from_config(Config::parse(text, "fleet.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kKey = simulation_key(1).public_key().hex();

TEST(Roster, ReadsTheNodesSectionOnly) {
  const std::string text =
      "speed_mps: 2\nagents:\n  - id: 1\nnodes:\n  - {id: 1, role: agent, "
      "public_key: " +
      kKey +
      "}\n  - {id: 1000, role: ground_station, "
      "public_key: " +
      simulation_key(1000).public_key().hex() + "}\n";
  const fs::path f = fs::temp_directory_path() / ("aerie_roster_" + std::to_string(::getpid()));
  std::ofstream(f) << text;
  const Roster r = Roster::load(f);
  fs::remove(f);
  ASSERT_EQ(r.nodes().size(), 2u);
  EXPECT_EQ(r.find(1)->role, Role::kAgent);
  EXPECT_EQ(r.find(1)->key, simulation_key(1).public_key());
  EXPECT_EQ(r.find(1000)->role, Role::kGroundStation);
  EXPECT_EQ(r.find(2), nullptr);
  EXPECT_EQ(r.agent_ids(), std::vector<std::int32_t>{1});
}

TEST(Roster, YamlRoundTrips) {
  const Roster r = simulation_roster({1, 2});
  const Roster back = Roster::from_config(Config::parse(r.yaml(), "nodes.yaml"));
  ASSERT_EQ(back.nodes().size(), r.nodes().size());
  for (std::size_t i = 0; i < r.nodes().size(); ++i) {
    EXPECT_EQ(back.nodes()[i].id, r.nodes()[i].id);
    EXPECT_EQ(back.nodes()[i].role, r.nodes()[i].role);
    EXPECT_EQ(back.nodes()[i].key, r.nodes()[i].key);
  }
}

TEST(Roster, BadEntriesNameFileLineAndKey) {
  const std::string role = error_of("nodes:\n  - {id: 1, role: pilot, public_key: " + kKey + "}\n");
  EXPECT_NE(role.find("fleet.yaml:2"), std::string::npos) << role;
  EXPECT_NE(role.find("unknown role 'pilot'"), std::string::npos) << role;
  const std::string id =
      error_of("nodes:\n  - {id: 1000, role: agent, public_key: " + kKey + "}\n");
  EXPECT_NE(id.find("1..999"), std::string::npos) << id;
  const std::string gs =
      error_of("nodes:\n  - {id: 7, role: ground_station, public_key: " + kKey + "}\n");
  EXPECT_NE(gs.find("1000"), std::string::npos) << gs;
  const std::string dup = error_of("nodes:\n  - {id: 1, role: agent, public_key: " + kKey +
                                   "}\n  - {id: 1, role: agent, public_key: " + kKey + "}\n");
  EXPECT_NE(dup.find("duplicate node id 1"), std::string::npos) << dup;
  const std::string key = error_of("nodes:\n  - {id: 1, role: agent, public_key: 12ab}\n");
  EXPECT_NE(key.find("nodes[0].public_key"), std::string::npos) << key;
  const std::string unknown =
      error_of("nodes:\n  - {id: 1, role: agent, public_key: " + kKey + ", secret: 1}\n");
  EXPECT_NE(unknown.find("secret"), std::string::npos) << unknown;
}

TEST(Roster, OwnKeyMustMatchTheFleetFile) {
  const Roster r = simulation_roster({1});
  EXPECT_NO_THROW(r.check_own_key(1, simulation_key(1).public_key(), "agent-1.key"));
  EXPECT_THROW(r.check_own_key(1, simulation_key(2).public_key(), "agent-1.key"),
               std::runtime_error);
  EXPECT_THROW(r.check_own_key(5, simulation_key(5).public_key(), "agent-5.key"),
               std::runtime_error);
}

TEST(Roster, RolesGoWithTheirIds) {
  EXPECT_TRUE(id_fits_role(1, Role::kAgent));
  EXPECT_FALSE(id_fits_role(0, Role::kAgent));
  EXPECT_FALSE(id_fits_role(-7, Role::kAgent));
  EXPECT_FALSE(id_fits_role(1000, Role::kAgent));
  EXPECT_TRUE(id_fits_role(1000, Role::kGroundStation));
  EXPECT_EQ(role_from_key("ground_station"), Role::kGroundStation);
  EXPECT_EQ(role_key(Role::kOperator), "operator");
}

}  // namespace
}  // namespace aerie
