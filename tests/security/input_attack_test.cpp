// Attack 7, the inputs: files and options an attacker (or a mistake) hands to the programs.
// Each program runs as a real process to its end, with a time limit and a 3 GiB address-space
// cap (daemon.hpp): a refusal must come at once, with exit code 2 (bad usage or input, as
// `aerie plan`, `aerie demo` and `aerie command` document it) and a message naming what is
// wrong, never after reading until memory ran out.
//   - a key file readable by others is refused (the same file with mode 0600 is used);
//   - /dev/zero as a key file, an arena (GeoJSON) file;
//   - a 20 km arena and an arena of 20 000 vertices (the planner is bounded);
//   - --duration nan;
//   - one exit code for every kind of bad usage, in every program.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "protocol/signing.hpp"
#include "tests/security/attacker.hpp"
#include "tests/security/daemon.hpp"

namespace aerie::test::security {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using aerie_msgs::header_t;

const std::string kArena = std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml";

class InputAttack : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("aerie_security_input_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    keys = make_fleet_keys(
        dir, {header_t::GROUND_STATION, header_t::OPERATOR, header_t::SIMULATOR, 1, 2, 3},
        std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
  }
  void TearDown() override { fs::remove_all(dir); }

  ProgramRun run(const std::string& program, const std::vector<std::string>& args,
                 std::chrono::milliseconds limit = 10s) {
    return run_program(program, args, dir, limit);
  }
  // `r` ended by itself with exit code 2, saying `needle`.
  static void expect_refused(const ProgramRun& r, const std::string& needle,
                             const std::string& what) {
    ASSERT_TRUE(r.status.has_value()) << what << ": still running at the time limit (killed)\n"
                                      << r.output.substr(0, 2000);
    EXPECT_EQ(*r.status, 2) << what << ": " << *r.status << "\n" << r.output.substr(0, 2000);
    EXPECT_NE(r.output.find(needle), std::string::npos)
        << what << ": the message does not name " << needle << "\n"
        << r.output.substr(0, 2000);
    EXPECT_EQ(r.output.find("bad_alloc"), std::string::npos) << what << ": ran out of memory";
  }
  // A GeoJSON arena: one polygon of `n` vertices on a circle of `radius_m` around the MBZIRC
  // site.
  fs::path circle_arena(const std::string& name, int n, double radius_m) {
    const double lat0 = 24.4672, lon0 = 54.6031;
    const double m_per_deg_lat = 110574.0, m_per_deg_lon = 111320.0 * std::cos(lat0 * M_PI / 180);
    std::string ring;
    for (int i = 0; i <= n; ++i) {
      const double a = 2 * M_PI * (i % n) / n;
      ring += fmt::format("{}[{:.10f},{:.10f}]", i ? "," : "",
                          lon0 + radius_m * std::cos(a) / m_per_deg_lon,
                          lat0 + radius_m * std::sin(a) / m_per_deg_lat);
    }
    const fs::path f = dir / name;
    std::ofstream(f) << R"({"type":"FeatureCollection","features":[{"type":"Feature",)"
                     << R"("properties":{"role":"arena"},"geometry":{"type":"Polygon",)"
                     << R"("coordinates":[[)" << ring << "]]}}]}";
    return f;
  }

  // The key options of each program, for node `id`'s key file `key` (default: its own).
  std::vector<std::string> gs_keys(std::string key = {}) const {
    return {"--key", key.empty() ? keys.gs_key().string() : key, "--fleet", keys.fleet.string()};
  }
  std::vector<std::string> agent_keys(std::string key = {}) const {
    return {"--key", key.empty() ? keys.key_file(1).string() : key, "--fleet", keys.fleet.string()};
  }
  std::vector<std::string> sim_keys() const {
    return {"--key", keys.key_file(header_t::SIMULATOR).string(), "--fleet", keys.fleet.string()};
  }
  static std::vector<std::string> join(std::vector<std::string> a,
                                       const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }
  fs::path dir;
  FleetKeys keys;
};

TEST_F(InputAttack, KeyFileReadableByOthersIsRefused) {
  const std::string k = keys.gs_key().string();
  // Mode 0600, as written: the ground station runs its second and stops.
  ProgramRun ok = run("aerie-gs", join({"--bus", "memq://", "--duration", "1"}, gs_keys()));
  ASSERT_TRUE(ok.status.has_value());
  ASSERT_EQ(*ok.status, 0) << ok.output;

  const auto readable = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                        fs::perms::others_read;
  fs::permissions(keys.gs_key(), readable);
  expect_refused(run("aerie-gs", join({"--bus", "memq://", "--duration", "1"}, gs_keys())), k,
                 "aerie-gs --key (mode 0644)");
  const std::string a = keys.key_file(1).string();
  fs::permissions(a, readable);
  expect_refused(run("aerie-agent",
                     join({"--id", "1", "--bus", "memq://", "--arena", kArena, "--duration", "1"},
                          agent_keys())),
                 a, "aerie-agent --key (mode 0644)");
  const std::string op = keys.key_file(header_t::OPERATOR).string();
  fs::permissions(op, readable);
  expect_refused(run("aerie", {"command", "--key", op, "--fleet-file", keys.fleet.string(), "--bus",
                               "memq://", "--fleet", "pause", "--timeout", "1"}),
                 op, "aerie command --key (mode 0644)");
  // The private key itself is never printed.
  fs::permissions(keys.gs_key(), fs::perms::owner_read | fs::perms::owner_write);
  std::ifstream in(keys.gs_key());
  std::string line, secret;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '-') secret += line;
  ASSERT_GE(secret.size(), 16u);
  ProgramRun again = run("aerie-gs", join({"--bus", "memq://", "--duration", "1"}, gs_keys()));
  EXPECT_EQ(again.output.find(secret.substr(0, 16)), std::string::npos) << "a key was logged";
}

TEST_F(InputAttack, DevZeroAsKeyFileIsRefused) {
  expect_refused(
      run("aerie-gs", join({"--bus", "memq://", "--duration", "1"}, gs_keys("/dev/zero"))),
      "/dev/zero", "aerie-gs --key /dev/zero");
  expect_refused(run("aerie-agent",
                     join({"--id", "1", "--bus", "memq://", "--arena", kArena, "--duration", "1"},
                          agent_keys("/dev/zero"))),
                 "/dev/zero", "aerie-agent --key /dev/zero");
}

TEST_F(InputAttack, DevZeroAsArenaIsRefused) {
  expect_refused(run("aerie", {"arena", "/dev/zero"}), "/dev/zero", "aerie arena /dev/zero");
  expect_refused(
      run("aerie", {"plan", "/dev/zero", "--agents", "3", "--out", (dir / "plan").string()}),
      "/dev/zero", "aerie plan /dev/zero");
  EXPECT_FALSE(fs::exists(dir / "plan"));
  expect_refused(
      run("aerie-gs",
          join({"--bus", "memq://", "--arena", "/dev/zero", "--duration", "1"}, gs_keys())),
      "/dev/zero", "aerie-gs --arena /dev/zero");
}

TEST_F(InputAttack, OversizedArenasAreRefusedQuickly) {
  const fs::path wide = circle_arena("wide.geojson", 64, 10'000);  // 20 km across
  const fs::path fine = circle_arena("fine.geojson", 20'000, 40);  // 20 000 vertices
  for (const fs::path& f : {wide, fine}) {
    const fs::path out = dir / ("plan_" + f.stem().string());
    expect_refused(run("aerie", {"plan", f.string(), "--agents", "3", "--out", out.string()}),
                   f.filename().string(), "aerie plan " + f.filename().string());
    EXPECT_FALSE(fs::exists(out)) << out;
  }
}

TEST_F(InputAttack, NanDurationIsRefused) {
  expect_refused(run("aerie-gs", join({"--bus", "memq://", "--duration", "nan"}, gs_keys()), 10s),
                 "--duration", "aerie-gs --duration nan");
  expect_refused(run("aerie-agent",
                     join({"--id", "1", "--bus", "memq://", "--arena", kArena, "--duration", "nan"},
                          agent_keys()),
                     10s),
                 "--duration", "aerie-agent --duration nan");
  expect_refused(run("aerie-sim", join({"--bus", "memq://", "--duration", "nan"}, sim_keys()), 10s),
                 "--duration", "aerie-sim --duration nan");
  expect_refused(run("aerie", {"demo", "--duration", "nan", "--out", (dir / "demo").string()}, 10s),
                 "--duration", "aerie demo --duration nan");
}

TEST_F(InputAttack, EveryKindOfBadUsageExitsTwo) {
  // An unknown option, a value of the wrong type, a missing file: the same code everywhere.
  expect_refused(run("aerie-gs", join({"--no-such-option"}, gs_keys())), "--no-such-option",
                 "aerie-gs unknown");
  expect_refused(
      run("aerie-agent", join({"--id", "1", "--arena", kArena, "--no-such-option"}, agent_keys())),
      "--no-such-option", "aerie-agent unknown");
  expect_refused(run("aerie-sim", join({"--no-such-option"}, sim_keys())), "--no-such-option",
                 "aerie-sim unknown");
  expect_refused(run("aerie", {"plan", kArena, "--no-such-option"}), "--no-such-option",
                 "aerie unknown");
  expect_refused(run("aerie-gs", join({"--bus", "memq://", "--duration", "soon"}, gs_keys())),
                 "soon", "aerie-gs --duration soon");
  expect_refused(run("aerie-sim", join({"--bus", "memq://", "--rate", "fast"}, sim_keys())), "fast",
                 "aerie-sim --rate fast");
  const std::string missing = (dir / "missing.key").string();
  expect_refused(run("aerie-gs", join({"--bus", "memq://", "--duration", "1"}, gs_keys(missing))),
                 "missing.key", "aerie-gs --key missing");
  expect_refused(run("aerie-agent", join({"--id", "1", "--bus", "memq://", "--arena", kArena},
                                         agent_keys(missing))),
                 "missing.key", "aerie-agent --key missing");
}

}  // namespace
}  // namespace aerie::test::security
