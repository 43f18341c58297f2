// aerie-console's headless snapshot of a known fleet state on a real LCM bus (udpm, in a private
// network namespace): a real aerie-gs plans the MBZIRC arena and sends its signed missions,
// heartbeats and RTK relay health; this process speaks for agents 1 and 2 (signed heartbeats,
// status and odometry: MAV 1 healthy, MAV 2 with a low battery and a degraded estimator; MAV 1
// reports an object); MAV 3 stays silent. aerie-console --snapshot --after writes its PNG and
// layout, and the PNG is checked: not blank; the fleet table's three rows in order, each showing
// its own state in its own colour, found by rendering the expected text and looking for it in the
// row; the MAVs on the map where their odometry puts them. The PNG stays in build/console-test.
//
// The arena set-up: aerie-gs serves its dashboard (in the namespace's loopback), and
// aerie-console --gs-http --setup-arena loads the MBZIRC arena with the dropping zone's corner
// moved and plans it through the ground station's API; the ground station's own set-up then
// holds that arena and the plan, and the snapshot shows them: each MAV's planned regions filled
// in its colour where the ground station's plan has them (sampled inside every region, in enu,
// through the map transform of the layout), the moved corner's handle where the edited arena has
// it and none where the running arena had it, the plan's figures in the set-up window.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <imgui.h>
#include <algorithm>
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
#include "console/setup_client.hpp"
#include "coverage/arena.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/console/farthest_corner.hpp"
#include "web/fleet_json.hpp"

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

// The fleet file of every node's key (the MBZIRC fleet) and the node keys, in `dir`.
void write_fleet(const fs::path& dir) {
  const Roster roster = simulation_roster({1, 2, 3});
  simulation_key(header_t::GROUND_STATION).save(dir / "gs.key");
  simulation_key(header_t::OPERATOR).save(dir / "operator.key");
  std::ifstream base(kSource / "deploy/fleets/mbzirc3.yaml");
  std::ofstream fleet(dir / "fleet.yaml");
  fleet << base.rdbuf() << "\n" << roster.yaml();
}

TEST(ConsoleSnapshot, ShowsTheFleetTableRowsAndTheMavsOnTheMap) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const fs::path dir = kBin.parent_path() / "console-test";
  fs::create_directories(dir);
  const fs::path png = dir / "console_snapshot.png", layout_file = dir / "console_snapshot.json";
  fs::remove(png);
  fs::remove(layout_file);

  write_fleet(dir);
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

// Whether `p` is inside `ring` (even-odd rule).
bool inside(const Ring& ring, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    if ((ring[i].y() > p.y()) != (ring[j].y() > p.y()) &&
        p.x() < (ring[j].x() - ring[i].x()) * (p.y() - ring[i].y()) / (ring[j].y() - ring[i].y()) +
                    ring[i].x())
      in = !in;
  return in;
}

// Distance from `p` to the polyline `pts` (closed: its last point joined to its first).
double distance(const Ring& pts, const Eigen::Vector2d& p, bool closed) {
  double best = INFINITY;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const Eigen::Vector2d a = pts[i], b = pts[(i + 1) % n];
    const Eigen::Vector2d ab = b - a;
    const double t =
        ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

// `c` at `alpha` over `under`, as the renderer blends.
Rgba over(const Rgba& c, std::uint8_t alpha, const Rgba& under) {
  Rgba out{0, 0, 0, 255};
  for (int i = 0; i < 3; ++i)
    out[i] =
        static_cast<std::uint8_t>(std::lround((c[i] * alpha + under[i] * (255 - alpha)) / 255.0));
  return out;
}

TEST(ConsoleSnapshot, ShowsTheArenaSetUpWithItsPlanPreview) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const fs::path dir = kBin.parent_path() / "console-test";
  fs::create_directories(dir);
  const fs::path png = dir / "console_setup.png", layout_file = dir / "console_setup.json";
  const fs::path token_file = dir / "setup-http-token", moved_file = dir / "mbzirc_moved.json";
  fs::remove(png);
  fs::remove(layout_file);
  fs::remove(token_file);
  write_fleet(dir);

  // The running arena, and the same with the dropping zone's corner farthest from its centre
  // moved 6 m outwards (the arena YAML's keys; JSON is YAML).
  const fs::path arena_file = kSource / "deploy/arenas/mbzirc_ch3.geojson";
  const coverage::Arena arena = coverage::load_arena(arena_file);
  nlohmann::json doc = web::arena_json(arena);
  std::size_t dz = 0;
  while (dz < arena.keepouts.size() && arena.keepouts[dz].name != "DZ") ++dz;
  ASSERT_LT(dz, arena.keepouts.size());
  const auto& ring = arena.keepouts[dz].ring;
  const FarCorner corner = farthest_corner(ring, 6);
  const std::size_t far = corner.index;
  const Eigen::Vector2d old_corner = ring[far];
  const Eigen::Vector2d new_corner = corner.pushed;
  doc["keepouts"][dz]["ring"][far] = {new_corner.x(), new_corner.y()};
  std::ofstream(moved_file) << arena_request_body(doc);

  const std::string url = test::udpm_url(7712);
  const std::string http = "127.0.0.1:18080";
  ChildProcess gs(
      {.argv = {(kBin / "aerie-gs").string(), "--bus", url, "--arena", arena_file.string(),
                "--fleet", (dir / "fleet.yaml").string(), "--key", (dir / "gs.key").string(),
                "--http", http, "--http-token-file", token_file.string(), "--duration", "60"},
       .env = {},
       .log = dir / "aerie-gs-setup.log"});
  RealtimeExecutor ex;
  // Until the dashboard has written its token (it listens from then on).
  TimerHandle ready = ex.every(std::chrono::milliseconds(50), [&] {
    if (fs::exists(token_file) || !gs.running()) ex.stop();
  });
  TimerHandle guard = ex.after(std::chrono::seconds(30), [&] { ex.stop(); });
  ex.run();
  ASSERT_TRUE(fs::exists(token_file)) << "aerie-gs: see " << (dir / "aerie-gs-setup.log");
  ready.reset();

  ChildProcess console({.argv = {(kBin / "aerie-console").string(), "--bus", url, "--fleet",
                                 (dir / "fleet.yaml").string(), "--gs-http", "http://" + http,
                                 "--gs-token-file", token_file.string(), "--setup-arena",
                                 moved_file.string(), "--snapshot", png.string(), "--after", "3",
                                 "--layout", layout_file.string(), "--size", "1600x900"},
                        .env = {},
                        .log = dir / "aerie-console-setup.log"});
  TimerHandle watch = ex.every(std::chrono::milliseconds(100), [&] {
    if (!console.running()) ex.stop();
  });
  guard = ex.after(std::chrono::seconds(60), [&] { ex.stop(); });
  ex.run();
  const ExitStatus status = console.running() ? console.terminate() : console.wait();
  ASSERT_EQ(status, 0) << "aerie-console: see " << (dir / "aerie-console-setup.log");
  watch.reset();

  // What the ground station holds now: the console's arena and plan.
  std::ifstream token_in(token_file);
  std::string token;
  token_in >> token;
  GroundStationApi api = parse_api_url("http://" + http);
  api.token = token;
  SetupClient gs_setup(ex.io_context(), api);
  gs_setup.refresh([&] { ex.stop(); });
  guard = ex.after(std::chrono::seconds(10), [&] { ex.stop(); });
  ex.run();
  gs.terminate();
  ASSERT_TRUE(gs_setup.arena() && gs_setup.preview()) << gs_setup.answer().text;
  EXPECT_LT((gs_setup.arena()->view.keepouts[dz][far] - new_corner).norm(), 0.01);
  const SetupPlan& plan = *gs_setup.preview();
  ASSERT_EQ(plan.missions.size(), 3u);

  const Image img = read_png(png);
  const nlohmann::json layout = nlohmann::json::parse(std::ifstream(layout_file));
  ASSERT_TRUE(layout.at("setup_on_map").get<bool>()) << layout.dump();
  const auto& map = layout.at("map");
  ASSERT_TRUE(map.contains("pixels_per_metre")) << layout.dump();
  const double scale = map.at("pixels_per_metre");
  const Eigen::Vector2d wc(map.at("world_centre")[0], map.at("world_centre")[1]);
  const Eigen::Vector2d pc(map.at("pixel_centre")[0], map.at("pixel_centre")[1]);
  const auto pixel = [&](const Eigen::Vector2d& enu) {
    const Eigen::Vector2d d = (enu - wc) * scale;
    return Eigen::Vector2i(static_cast<int>(std::lround(pc.x() + d.x())),
                           static_cast<int>(std::lround(pc.y() - d.y())));
  };

  // Each MAV's regions: points inside them, clear of every region's edge, path, launch, corner
  // handle, drop box and keep-out by 6 px, show the MAV's fill over the map's ground.
  const double clear_m = 6 / scale;
  for (const PlannedMission& m : plan.missions) {
    const Rgba fill = over(mav_colour(m.id), kPreviewFillAlpha, kMapBackground);
    int sampled = 0, matched = 0;
    for (const Ring& r : m.regions) {
      Eigen::Vector2d lo = r.front(), hi = r.front();
      for (const auto& p : r) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      for (double e = lo.x(); e <= hi.x(); e += 1.0)
        for (double n = lo.y(); n <= hi.y(); n += 1.0) {
          const Eigen::Vector2d p(e, n);
          if (!inside(r, p)) continue;
          bool clear = true;
          for (const PlannedMission& o : plan.missions) {
            clear = clear && distance(o.path, p, false) > clear_m &&
                    (o.launch - p).norm() > 3 * clear_m;
            for (const Ring& q : o.regions) clear = clear && distance(q, p, true) > clear_m;
          }
          for (const auto& k : gs_setup.arena()->view.keepouts)
            clear = clear && !inside(k, p) && distance(k, p, true) > clear_m;
          clear = clear && (gs_setup.arena()->view.dropbox - p).norm() > 2 * clear_m;
          if (!clear) continue;
          const Eigen::Vector2i px = pixel(p);
          ++sampled;
          if (near(img.at(px.x(), px.y()), fill, 6)) ++matched;
        }
    }
    EXPECT_GE(sampled, 20) << "MAV " << m.id;
    EXPECT_GE(matched, sampled * 9 / 10)
        << "MAV " << m.id << ": " << matched << " of " << sampled << " points in its colour";
  }

  // The moved corner's handle (white) where the edited arena has it; none where it was.
  const Eigen::Vector2i at_new = pixel(new_corner), at_old = pixel(old_corner);
  EXPECT_TRUE(near(img.at(at_new.x(), at_new.y()), {255, 255, 255, 255}, 4));
  EXPECT_FALSE(near(img.at(at_old.x(), at_old.y()), {255, 255, 255, 255}, 40));

  // The ground station's figures in the set-up window.
  const auto& w = layout.at("setup_window");
  ASSERT_FALSE(w.is_null());
  OffscreenRenderer text(600, 60);
  const std::string figures = fmt::format("area {:.0f} m2  makespan {:.0f} s  imbalance {:.3f}",
                                          plan.area_m2, plan.makespan_s, plan.imbalance);
  EXPECT_TRUE(contains_text(img, text_mask(text, figures, kTextColour), kTextColour,
                            int(w.at("x0").get<double>()), int(w.at("y0").get<double>()),
                            int(w.at("x1").get<double>()), int(w.at("y1").get<double>())))
      << figures;
  std::cout << "snapshot: " << png.string() << "\n";
}

}  // namespace
}  // namespace aerie::console
