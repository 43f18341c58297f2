// aerie-console's headless snapshot of a known fleet state on a real LCM bus (udpm, in a private
// network namespace): a real aerie-gs plans the MBZIRC arena and sends its signed missions,
// heartbeats and RTK relay health; this process speaks for agents 1 and 2 (signed heartbeats,
// status and odometry: MAV 1 healthy, MAV 2 with a low battery and a degraded estimator; MAV 1
// reports an object); MAV 3 stays silent. aerie-console --snapshot --after writes its PNG and
// layout, and the PNG is checked: not blank; the fleet table's three rows in order, each showing
// its own state in its own colour, found by rendering the expected text and looking for it in the
// row; the MAVs on the map where their odometry puts them. The PNG stays in build/console-test.
#include <gtest/gtest.h>

#include <imgui.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "console/frame_image.hpp"
#include "console/offscreen_renderer.hpp"
#include "console/palette.hpp"
#include "coverage/arena.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie::console {
namespace {

namespace fs = std::filesystem;
using aerie_msgs::header_t;

const fs::path kSource = AERIE_SOURCE_DIR;
const fs::path kBin = AERIE_BIN_DIR;

// One agent's side of the bus, signed with its simulation key.
struct FakeAgentLink {
  FakeAgentLink(Bus& bus, Executor& ex, int id)
      : id(id),
        signer(id, simulation_key(id)),
        heartbeat(bus, ex, signer, aerie_msgs::heartbeat_t::ROLE_AGENT,
                  std::chrono::milliseconds(500)),
        status_pub(bus, ex, std::string(channels::kAgentStatus), id, &signer),
        odometry_pub(bus, ex, std::string(channels::kOdometry), id, &signer),
        object_pub(bus, ex, std::string(channels::kObjectReport), id, &signer) {}

  void publish(const Eigen::Vector2d& at, const Eigen::Vector2d& velocity) {
    status.agent_id = id;
    status_pub.publish(status);
    aerie_msgs::odometry_t o{};
    o.agent_id = id;
    o.position = {at.x(), at.y(), 5.0};
    o.orientation[0] = 1;
    o.velocity = {velocity.x(), velocity.y(), 0};
    odometry_pub.publish(o);
  }

  int id;
  Signer signer;
  HeartbeatNode heartbeat;
  aerie_msgs::agent_status_t status{};
  Publisher<aerie_msgs::agent_status_t> status_pub;
  Publisher<aerie_msgs::odometry_t> odometry_pub;
  Publisher<aerie_msgs::object_report_t> object_pub;
};

// Pixels within `tolerance` of `colour` in every channel.
bool near(const std::uint8_t* p, const Rgba& colour, int tolerance = 12) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(p[c]) - int(colour[c])) > tolerance) return false;
  return true;
}

// The mask of `text` drawn in `colour` by the console's font, trimmed to its ink.
struct TextMask {
  int width = 0, height = 0;
  std::vector<bool> ink;
};

TextMask text_mask(OffscreenRenderer& r, const std::string& text, const Rgba& colour) {
  const Image img = r.render([&] {
    ImGui::GetForegroundDrawList()->AddText({10, 10}, packed(colour), text.c_str());
  });
  int x0 = img.width, y0 = img.height, x1 = -1, y1 = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (near(img.at(x, y), colour)) {
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
  TextMask m;
  if (x1 < 0) return m;
  m.width = x1 - x0 + 1;
  m.height = y1 - y0 + 1;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m.ink.push_back(near(img.at(x, y), colour));
  return m;
}

// Whether `mask` appears (pixel for pixel, in its colour) inside the rectangle of the image.
bool contains_text(const Image& img, const TextMask& mask, const Rgba& colour, int rx0, int ry0,
                   int rx1, int ry1) {
  if (mask.width == 0) return false;
  rx0 = std::max(rx0, 0);
  ry0 = std::max(ry0, 0);
  rx1 = std::min(rx1, img.width - 1);
  ry1 = std::min(ry1, img.height - 1);
  for (int oy = ry0; oy + mask.height - 1 <= ry1; ++oy)
    for (int ox = rx0; ox + mask.width - 1 <= rx1; ++ox) {
      bool match = true;
      for (int y = 0; y < mask.height && match; ++y)
        for (int x = 0; x < mask.width && match; ++x)
          match = mask.ink[static_cast<std::size_t>(y * mask.width + x)] ==
                  near(img.at(ox + x, oy + y), colour);
      if (match) return true;
    }
  return false;
}

TEST(ConsoleSnapshot, ShowsTheFleetTableRowsAndTheMavsOnTheMap) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const fs::path dir = kBin.parent_path() / "console-test";
  fs::create_directories(dir);
  const fs::path png = dir / "console_snapshot.png", layout_file = dir / "console_snapshot.json";
  fs::remove(png);
  fs::remove(layout_file);

  // The fleet: keys, the fleet file (the MBZIRC fleet and every node's key).
  const Roster roster = simulation_roster({1, 2, 3});
  simulation_key(header_t::GROUND_STATION).save(dir / "gs.key");
  simulation_key(header_t::OPERATOR).save(dir / "operator.key");
  {
    std::ifstream base(kSource / "deploy/fleets/mbzirc3.yaml");
    std::ofstream fleet(dir / "fleet.yaml");
    fleet << base.rdbuf() << "\n" << roster.yaml();
  }
  const fs::path arena_file = kSource / "deploy/arenas/mbzirc_ch3.geojson";
  const coverage::Arena arena = coverage::load_arena(arena_file);
  const std::string url = test::udpm_url(7711);

  ChildProcess gs({.argv = {(kBin / "aerie-gs").string(), "--bus", url, "--arena",
                            arena_file.string(), "--fleet", (dir / "fleet.yaml").string(), "--key",
                            (dir / "gs.key").string(), "--http", "off", "--rtcm-source",
                            "file://" + (kSource / "tests/data/rtcm/bend_orgn.rtcm3").string() +
                                "?rate=2000&loop=1",
                            "--rtcm-no-udp", "--duration", "60"},
                   .env = {},
                   .log = dir / "aerie-gs.log"});

  RealtimeExecutor ex;
  LcmBus bus(url);
  bus.attach(ex);
  FakeAgentLink a1(bus, ex, 1), a2(bus, ex, 2);
  using aerie_msgs::estimator_health_t;
  using aerie_msgs::mission_state_t;
  using aerie_msgs::rtk_fix_t;
  for (FakeAgentLink* a : {&a1, &a2}) {
    a->status.mission_state.value = mission_state_t::EXPLORE;
    a->status.rtk_fix.value = rtk_fix_t::FIXED;
    a->status.rtk_satellites = 14;
    a->status.rtk_correction_age = 0.4;
    a->status.waypoint_count = 40;
    a->status.waypoint_index = 6;
  }
  a1.status.battery_remaining = 0.82;
  a1.status.battery_voltage = 15.9;
  a1.status.estimator_health.value = estimator_health_t::OK;
  a2.status.battery_remaining = 0.10;
  a2.status.battery_voltage = 14.2;
  a2.status.estimator_health.value = estimator_health_t::DEGRADED;
  // Each MAV a few metres from its launch point, flying east (1) and north (2).
  const Eigen::Vector2d p1 = arena.launches.at(1) + Eigen::Vector2d(6, 4);
  const Eigen::Vector2d p2 = arena.launches.at(2) + Eigen::Vector2d(-3, 8);
  int ticks = 0;
  TimerHandle flying = ex.every(std::chrono::milliseconds(200), [&] {
    const double s = 0.1 * ticks++;
    a1.publish(p1 + Eigen::Vector2d(s, 0), {0.5, 0});
    a2.publish(p2 + Eigen::Vector2d(0, s), {0, 0.5});
    if (ticks % 5 == 0) {
      aerie_msgs::object_report_t r{};
      r.agent_id = 1;
      r.event = aerie_msgs::object_report_t::DETECTED;
      r.track_id = 7;
      r.color.value = aerie_msgs::object_color_t::RED;
      r.position = {p1.x() + 3, p1.y() - 3, 0};
      r.confidence = 0.9;
      a1.object_pub.publish(r);
    }
  });

  ChildProcess console(
      {.argv = {(kBin / "aerie-console").string(), "--bus", url, "--fleet",
                (dir / "fleet.yaml").string(), "--key", (dir / "operator.key").string(),
                "--snapshot", png.string(), "--after", "5", "--layout", layout_file.string(),
                "--size", "1600x900"},
       .env = {},
       .log = dir / "aerie-console.log"});
  // Until the console has written its snapshot and exited (or a guard far beyond --after).
  TimerHandle watch = ex.every(std::chrono::milliseconds(100), [&] {
    if (!console.running()) ex.stop();
  });
  TimerHandle guard = ex.after(std::chrono::seconds(60), [&] { ex.stop(); });
  ex.run();
  const ExitStatus status = console.running() ? console.terminate() : console.wait();
  gs.terminate();
  ASSERT_EQ(status, 0) << "aerie-console: see " << (dir / "aerie-console.log");

  const Image img = read_png(png);
  const nlohmann::json layout = nlohmann::json::parse(std::ifstream(layout_file));
  ASSERT_EQ(img.width, 1600);
  ASSERT_EQ(img.height, 900);

  // Not blank: much of the frame is drawn, in many colours.
  const std::uint8_t* clear = img.at(img.width - 1, img.height - 1);
  std::set<std::uint32_t> colours;
  std::size_t drawn = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      colours.insert(std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]);
      if (!near(p, {clear[0], clear[1], clear[2], 255}, 4)) ++drawn;
    }
  EXPECT_GT(colours.size(), 50u);
  EXPECT_GT(drawn, static_cast<std::size_t>(img.width) * img.height / 20);

  // The table: one row per MAV of the fleet, by id, top to bottom.
  const auto& rows = layout.at("table_rows");
  ASSERT_EQ(rows.size(), 3u) << layout.dump();
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(rows[i].at("id"), int(i) + 1);
  EXPECT_LT(rows[0].at("y1").get<double>(), rows[1].at("y0").get<double>());
  EXPECT_LT(rows[1].at("y1").get<double>(), rows[2].at("y0").get<double>());
  OffscreenRenderer text(400, 60);
  auto row_has = [&](int row, const std::string& words, const Rgba& colour) {
    const auto& r = rows[static_cast<std::size_t>(row)];
    return contains_text(img, text_mask(text, words, colour), colour,
                         int(r.at("x0").get<double>()) - 2, int(r.at("y0").get<double>()) - 2,
                         int(r.at("x1").get<double>()) + 2, int(r.at("y1").get<double>()) + 2);
  };
  EXPECT_TRUE(row_has(0, "EXPLORE", kTextColour));
  EXPECT_TRUE(row_has(0, "FIXED (14)", kTextColour));
  EXPECT_TRUE(row_has(0, "82% 15.9V", kTextColour));
  EXPECT_FALSE(row_has(0, "DEGRADED", kFaultColour));
  EXPECT_TRUE(row_has(1, "EXPLORE", kTextColour));
  EXPECT_TRUE(row_has(1, "DEGRADED", kFaultColour));
  EXPECT_TRUE(row_has(1, "10% 14.2V", kFaultColour));
  EXPECT_FALSE(row_has(1, "82% 15.9V", kTextColour));
  EXPECT_TRUE(row_has(2, "NEVER_HEARD", kStaleColour));
  EXPECT_FALSE(row_has(2, "EXPLORE", kTextColour));

  // The map: MAVs 1 and 2 where their odometry is, in their colours; MAV 3 never flew.
  std::map<int, Eigen::Vector2d> marks;
  for (const auto& m : layout.at("map_mavs"))
    marks[m.at("id").get<int>()] = {m.at("x").get<double>(), m.at("y").get<double>()};
  ASSERT_EQ(marks.size(), 2u) << layout.dump();
  for (const auto& [id, at] : marks) {
    EXPECT_TRUE(near(img.at(int(at.x()), int(at.y())), mav_colour(id), 2)) << "MAV " << id;
  }
  // Screen y grows southwards; the scale is uniform.
  const Eigen::Vector2d d_enu = p2 - p1, d_px = marks[2] - marks[1];
  EXPECT_EQ(d_px.x() > 0, d_enu.x() > 0);
  EXPECT_EQ(d_px.y() > 0, d_enu.y() < 0);
  std::cout << "snapshot: " << png.string() << "\n";
}

}  // namespace
}  // namespace aerie::console
