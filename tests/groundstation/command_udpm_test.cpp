// `aerie command` against a real aerie-gs process over real LCM udpm (a private network
// namespace, see udpm_main.cpp): accepted to the fleet and to one MAV, refused for an unknown
// MAV, no answer (exit 3) with keys the ground station does not know, bad input exit 2. The same
// aerie-gs relays a capture file and publishes rtcm_relay_health_t at 1 Hz on the bus.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/rtcm_relay_health_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int rc = -1;
  std::string out, err;
};

class CommandUdpmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
    dir = fs::temp_directory_path() / ("aerie_command_udpm_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // The node keys of the fleet, and a fleet file with their public keys; a stranger's fleet
    // file lists the stranger's key as the operator's (the ground station's file does not).
    using H = aerie_msgs::header_t;
    std::vector<RosterNode> nodes, strangers;
    const auto make = [&](std::int32_t id, Role role, const std::string& name) {
      const PrivateKey k = PrivateKey::generate();
      k.save(dir / (name + ".key"));
      nodes.push_back({id, role, k.public_key()});
    };
    make(H::GROUND_STATION, Role::kGroundStation, "gs");
    make(H::OPERATOR, Role::kOperator, "operator");
    for (int id = 1; id <= 3; ++id) make(id, Role::kAgent, "agent" + std::to_string(id));
    const PrivateKey stranger_key = PrivateKey::generate();
    stranger_key.save(dir / "stranger.key");
    strangers = nodes;
    strangers[1].key = stranger_key.public_key();
    const std::string base = slurp(fs::path(AERIE_SOURCE_DIR) / "deploy/fleets/mbzirc3.yaml");
    fleet = dir / "fleet.yaml";
    std::ofstream(fleet) << base << Roster(nodes).yaml();
    stranger_fleet = dir / "stranger.yaml";
    std::ofstream(stranger_fleet) << base << Roster(strangers).yaml();
    gs_key = dir / "gs.key";
    op_key = dir / "operator.key";
    stranger = dir / "stranger.key";
  }
  void TearDown() override {
    if (!dir.empty()) fs::remove_all(dir);
  }
  // Runs `aerie ARGS...` to the end; stdout and stderr kept.
  CliRun aerie(const std::vector<std::string>& args) {
    std::string cmd = "exec " + std::string(AERIE_BIN_DIR) + "/aerie";
    for (const auto& a : args) cmd += " '" + a + "'";
    const fs::path out = dir / "out.txt", err = dir / "err.txt";
    cmd += " >" + out.string() + " 2>" + err.string();
    ChildProcess c({"/bin/sh", "-c", cmd});
    CliRun r;
    const auto rc = c.wait_for(60000ms);
    r.rc = rc ? rc->shell_code() : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  fs::path dir, fleet, stranger_fleet, gs_key, op_key, stranger;
  const std::string url = test::udpm_url(7660);
};

TEST_F(CommandUdpmTest, OperatorCommandsThroughARealGroundStation) {
  const fs::path gs_log = dir / "gs.log";
  const std::string capture = std::string(AERIE_SOURCE_DIR) + "/tests/data/rtcm/bend_orgn.rtcm3";
  ChildProcess gs({"/bin/sh", "-c",
                   "exec " + std::string(AERIE_BIN_DIR) + "/aerie-gs --bus '" + url + "' --key " +
                       gs_key.string() + " --arena " + AERIE_SOURCE_DIR +
                       "/deploy/arenas/mbzirc_ch3.geojson --fleet " + fleet.string() +
                       " --rtcm-source 'file://" + capture +
                       "?rate=1000&loop=1' --rtcm-udp-address 127.0.0.1 --duration 60 >" +
                       gs_log.string() + " 2>&1"});

  // The relay's health on the bus, 1 Hz, from the ground station.
  {
    RealtimeExecutor ex;
    LcmBus bus(url);
    bus.attach(ex);
    std::vector<aerie_msgs::rtcm_relay_health_t> got;
    auto sub = subscribe<aerie_msgs::rtcm_relay_health_t>(
        bus, std::string(channels::kRtcmHealth),
        [&](const aerie_msgs::rtcm_relay_health_t& m, std::string_view) { got.push_back(m); });
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (got.size() < 3 && std::chrono::steady_clock::now() < deadline) ex.run_for(50ms);
    ASSERT_GE(got.size(), 3u) << slurp(gs_log);
    const auto& m = got.back();
    EXPECT_EQ(m.header.sender, aerie_msgs::header_t::GROUND_STATION);
    EXPECT_EQ(m.source_state, aerie_msgs::rtcm_relay_health_t::CONNECTED);
    EXPECT_NE(m.source_url.find("bend_orgn.rtcm3"), std::string::npos) << m.source_url;
    EXPECT_GT(m.frames, 0);
    EXPECT_EQ(m.lcm.frames, m.frames);
    EXPECT_TRUE(m.udp.enabled);
    const double dt = static_cast<double>(got[2].header.utime - got[1].header.utime) * 1e-6;
    EXPECT_NEAR(dt, 1.0, 0.2);
  }

  // Accepted: the fleet, then one MAV. The CLI re-sends until aerie-gs answers.
  CliRun r = aerie({"command", "--key", op_key.string(), "--fleet-file", fleet.string(), "--bus",
                    url, "--fleet", "pause", "--timeout", "20"});
  EXPECT_EQ(r.rc, 0) << r.out << r.err << slurp(gs_log);
  EXPECT_NE(r.out.find("accepted: command "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PAUSE to FLEET"), std::string::npos) << r.out;
  r = aerie({"command", "--key", op_key.string(), "--fleet-file", fleet.string(), "--bus", url,
             "--agent", "2", "return"});
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("RETURN_TO_LAUNCH to agent 2"), std::string::npos) << r.out;

  // Refused: no MAV 9 in the fleet.
  r = aerie({"command", "--key", op_key.string(), "--fleet-file", fleet.string(), "--bus", url,
             "--agent", "9", "land"});
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("refused: request "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such agent"), std::string::npos) << r.err;

  // A key the ground station does not know (the stranger's own fleet file lists it as the
  // operator's): refused there (logged) and answered with the reason, exit 1.
  r = aerie({"command", "--key", stranger.string(), "--fleet-file", stranger_fleet.string(),
             "--bus", url, "--fleet", "abort", "--timeout", "1.5"});
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("signature does not verify"), std::string::npos) << r.err;

  // Bad input: exit 2 with one clear line, nothing sent.
  const std::vector<std::string> keyed = {"command", "--key", op_key.string(), "--fleet-file",
                                          fleet.string()};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = keyed;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  r = aerie(with({"--bus", url, "pause"}));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--agent N or --fleet"), std::string::npos) << r.err;
  r = aerie(with({"--fleet", "fly"}));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("fly"), std::string::npos) << r.err;
  r = aerie(with({"--agent", "2", "--fleet", "land"}));
  EXPECT_EQ(r.rc, 2) << r.err;
  r = aerie({"command", "--key", (dir / "missing.key").string(), "--fleet-file", fleet.string(),
             "--fleet", "land"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("missing.key"), std::string::npos) << r.err;
  // The operator's key file readable by others: refused before anything is sent.
  fs::permissions(op_key, fs::perms::group_read | fs::perms::others_read, fs::perm_options::add);
  r = aerie(with({"--bus", url, "--fleet", "land"}));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("chmod 600"), std::string::npos) << r.err;

  gs.signal(SIGINT);
  EXPECT_TRUE(gs.wait_for(10000ms).has_value());
  const std::string log = slurp(gs_log);
  EXPECT_NE(log.find("operator request"), std::string::npos) << log;
  EXPECT_NE(log.find("PAUSE to FLEET"), std::string::npos);
  EXPECT_NE(log.find("refused operator command"), std::string::npos);
  EXPECT_NE(log.find("signature does not verify"), std::string::npos);
}

}  // namespace
}  // namespace aerie
