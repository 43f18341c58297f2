// The replay's routes on a real socket (127.0.0.1, a free port) over a flight written by the real
// Recorder (tests/groundstation/synthetic_flight.hpp), served from a real-time executor in a
// thread of its own: the state at a time, jumps, play and pause, bad requests 400, every control
// route 403, the page and the WebSocket as live.
#include "web/replay_dashboard.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "groundstation/flight_log.hpp"
#include "tests/groundstation/synthetic_flight.hpp"
#include "tests/web/raw_http.hpp"

namespace aerie::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using nlohmann::json;
using test::http_request;
using test::raw_exchange;

const double kStartS = static_cast<double>(to_utime(aerie::test::kFlightStart)) * 1e-6;

class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ =
        new std::filesystem::path(std::filesystem::temp_directory_path() /
                                  ("aerie_replay_dashboard_" + std::to_string(::getpid()) + ".db"));
    aerie::test::write_synthetic_flight(*file_);
  }
  static void TearDownTestSuite() {
    for (const char* suffix : {"", "-wal", "-shm"})
      std::filesystem::remove(file_->string() + suffix);
    delete file_;
  }
  void SetUp() override {
    ReplayDashboardOptions o;
    o.listen.endpoint = tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
    o.playing = false;
    o.source = "synthetic.db";
    dashboard_ = std::make_unique<ReplayDashboard>(fleet_, io_, o);
    port_ = dashboard_->local_endpoint().port();
    thread_ = std::thread([this] { io_.run(); });
  }
  void TearDown() override {
    io_.stop();
    thread_.join();
    dashboard_.reset();
  }

  json get(const std::string& target, int status = 200) {
    const auto a = raw_exchange(port_, http_request("GET", target));
    EXPECT_EQ(a.status(), status) << target << "\n" << a.bytes;
    return json::parse(a.body(), nullptr, false);
  }
  json post(const std::string& target, const std::string& body, int status = 200) {
    const auto a = raw_exchange(port_, http_request("POST", target, body));
    EXPECT_EQ(a.status(), status) << target << " " << body << "\n" << a.bytes;
    return json::parse(a.body(), nullptr, false);
  }

  static std::filesystem::path* file_;
  TelemetryDb db_ = open_log(*file_);
  LoggedFleet fleet_{db_, LoggedFleetOptions{.flight = 1}};
  RealtimeExecutor io_;
  std::unique_ptr<ReplayDashboard> dashboard_;
  std::uint16_t port_ = 0;
  std::thread thread_;
};
std::filesystem::path* Replay::file_ = nullptr;

TEST_F(Replay, StartsPausedAtTheFlightsStart) {
  const json r = get("/api/replay");
  EXPECT_EQ(r["source"], "synthetic.db");
  EXPECT_EQ(r["flight"], 1);
  EXPECT_EQ(r["flight_name"], "synthetic");
  EXPECT_DOUBLE_EQ(r["start"].get<double>(), kStartS);
  EXPECT_GE(r["end"].get<double>(), kStartS + 20);
  EXPECT_EQ(r["t"], r["start"]);
  EXPECT_EQ(r["playing"], false);
  const json s = get("/api/state");
  EXPECT_EQ(s["replay"]["t"], r["start"]);
  EXPECT_EQ(s["mavs"].size(), 3u);
  ASSERT_TRUE(s["plan"].is_object());
}

TEST_F(Replay, TheStateAtATimeIsTheLogsAndLeavesTheReplayWhereItWas) {
  const json s = get("/api/state?t=" + std::to_string(kStartS + 5.1));
  ASSERT_EQ(s["mavs"].size(), 3u);
  EXPECT_NEAR(s["mavs"][0]["position"][0].get<double>(), 1 + 5.0, 1e-9);  // the row of 5.0 s
  EXPECT_EQ(s["mavs"][0]["mission_state"], "EXPLORE");
  EXPECT_EQ(s["mavs"][2]["link"], "NEVER_HEARD");
  EXPECT_EQ(s["plan"]["missions"].size(), 3u);
  EXPECT_EQ(s["plan"]["missions"][1]["path"][1], json::array({20.0, 20.0}));
  EXPECT_TRUE(s["plan"]["missions"][1]["swath_m"].is_null());
  EXPECT_EQ(s["semaphore_holder"], 1);
  EXPECT_EQ(get("/api/replay")["t"].get<double>(), kStartS);
  for (const std::string& bad : std::vector<std::string>{
           "abc", "", "1e400", std::to_string(kStartS - 1), std::to_string(kStartS + 3600)})
    EXPECT_TRUE(get("/api/state?t=" + bad, 400).contains("error")) << bad;
}

TEST_F(Replay, AJumpMovesEveryDocument) {
  const json r = post("/api/replay", json{{"t", kStartS + 13}}.dump());
  EXPECT_DOUBLE_EQ(r["t"].get<double>(), kStartS + 13);
  EXPECT_EQ(r["seeks"], 1);
  const json s = get("/api/state");
  EXPECT_DOUBLE_EQ(s["t"].get<double>(), kStartS + 13);
  EXPECT_EQ(s["mavs"][1]["link"], "LOST");
  EXPECT_EQ(s["totals"]["lost"], 1);
  const json e = get("/api/events?since=10");
  ASSERT_EQ(e["events"].size(), 4u);  // ticks 10..13 (seq 11..14)
  EXPECT_EQ(e["events"][0]["text"], "tick 10");
  EXPECT_EQ(e["total"], 14);
  // Back to the start.
  post("/api/replay", json{{"t", kStartS}}.dump());
  EXPECT_EQ(get("/api/state")["mavs"][1]["link"], "UP");
}

TEST_F(Replay, PlaysAtItsSpeedAndStopsAtTheEnd) {
  const json r0 = post("/api/replay", json{{"playing", true}, {"speed", 2.5}}.dump());
  EXPECT_EQ(r0["playing"], true);
  EXPECT_EQ(r0["speed"], 2.5);
  const json r1 = get("/api/replay");
  EXPECT_GT(r1["t"].get<double>(), r0["t"].get<double>());  // the clock runs
  post("/api/replay", json{{"playing", false}}.dump());
  const double paused = get("/api/replay")["t"];
  EXPECT_EQ(get("/api/replay")["t"].get<double>(), paused);
  // Fast to the end: it stops there by itself.
  post("/api/replay", json{{"playing", true}, {"speed", 1000}}.dump());
  json r;
  for (int i = 0; i < 200; ++i) {
    r = get("/api/replay");
    if (r["playing"] == false) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(r["playing"], false);
  EXPECT_EQ(r["t"], r["end"]);
  // Play at the end starts again from the start.
  const json again = post("/api/replay", json{{"playing", true}, {"speed", 1}}.dump());
  EXPECT_LT(again["t"].get<double>(), kStartS + 1);
}

TEST_F(Replay, BadControlRequestsAre400AndChangeNothing) {
  for (const std::string body :
       {"", "not json", "[1]", R"({"x": 1})", R"({"t": "soon"})", R"({"t": 1e400})", R"({"t": 0})",
        R"({"speed": 0})", R"({"speed": -1})", R"({"speed": 1001})", R"({"playing": 1})"}) {
    const json j = post("/api/replay", body, 400);
    EXPECT_TRUE(j.contains("error")) << body;
  }
  const json r = get("/api/replay");
  EXPECT_EQ(r["seeks"], 0);
  EXPECT_EQ(r["speed"], 1.0);
  EXPECT_EQ(r["playing"], false);
  EXPECT_EQ(raw_exchange(port_, http_request("PUT", "/api/replay")).status(), 405);
}

TEST_F(Replay, EveryControlRouteIsRefusedReadOnly) {
  for (const char* route : {"/api/command", "/api/arena", "/api/plan", "/api/missions"}) {
    const json j = post(route, R"({"target": "fleet", "command": "start"})", 403);
    EXPECT_NE(j["error"].get<std::string>().find("read-only"), std::string::npos) << route;
  }
  EXPECT_TRUE(get("/api/setup", 403).contains("error"));
  EXPECT_EQ(get("/api/replay")["seeks"], 0);
}

TEST_F(Replay, ServesThePageAndRefusesTraversal) {
  const auto page = raw_exchange(port_, http_request("GET", "/"));
  EXPECT_EQ(page.status(), 200);
  EXPECT_NE(page.body().find("replay-slider"), std::string::npos);
  EXPECT_EQ(raw_exchange(port_, http_request("GET", "/assets/dashboard.js")).status(), 200);
  EXPECT_EQ(raw_exchange(port_, http_request("GET", "/assets/../../etc/passwd")).status(), 400);
  EXPECT_EQ(raw_exchange(port_, http_request("GET", "/nothing")).status(), 404);
}

TEST_F(Replay, TheWebSocketSendsThePlanThenStatesWithTheReplayClock) {
  asio::io_context io;
  beast::websocket::stream<tcp::socket> ws(io);
  ws.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port_));
  ws.handshake("127.0.0.1", "/ws");
  const auto next = [&] {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  };
  const json plan = next();
  EXPECT_EQ(plan["type"], "plan");
  EXPECT_TRUE(plan["plan"]["missions"].empty());  // none sent at the start
  const json state = next();
  EXPECT_EQ(state["type"], "state");
  EXPECT_EQ(state["replay"]["t"].get<double>(), kStartS);
  post("/api/replay", json{{"t", kStartS + 5}}.dump());
  json s;
  bool replanned = false;
  for (int i = 0; i < 50; ++i) {
    s = next();
    if (s["type"] == "plan") {
      replanned = s["plan"]["missions"].size() == 3;
      continue;
    }
    if (s["replay"]["seeks"] == 1) break;
  }
  EXPECT_TRUE(replanned);  // the missions sent by then
  EXPECT_DOUBLE_EQ(s["t"].get<double>(), kStartS + 5);
}

}  // namespace
}  // namespace aerie::web
