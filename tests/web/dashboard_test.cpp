// The dashboard on a real ground station (missions planned over the MBZIRC arena, the operator
// gateway answering) on a real-time executor and a real socket: the page and its files come from
// the binary and nothing else can be reached; the state and events documents; commands refused
// without the token (nothing reaches the bus) and answered by the gateway with it; bad requests
// 4xx with a JSON error while the server keeps serving; the WebSocket pushes plan and state.
#include "web/dashboard.hpp"

#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "tests/web/dashboard_station.hpp"
#include "tests/web/raw_http.hpp"

namespace aerie::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using nlohmann::json;
using tcp = asio::ip::tcp;
using test::http_request;
using test::raw_exchange;
using test::Station;

json body_json(const test::RawAnswer& a) { return json::parse(a.body(), nullptr, false); }

void expect_json_error(const test::RawAnswer& a, int status, const std::string& what) {
  EXPECT_EQ(a.status(), status) << what << "\n" << a.bytes;
  const json j = body_json(a);
  ASSERT_TRUE(j.is_object()) << what << "\n" << a.bytes;
  EXPECT_TRUE(j.contains("error")) << what << "\n" << a.bytes;
}

std::string bearer(const std::string& token) { return "Authorization: Bearer " + token + "\r\n"; }

TEST(Dashboard, ServesThePageFromTheBinaryAndNothingElse) {
  Station s;
  const auto page = raw_exchange(s.port(), http_request("GET", "/"));
  EXPECT_EQ(page.status(), 200);
  EXPECT_NE(page.bytes.find("text/html"), std::string::npos);
  EXPECT_NE(page.body().find("/assets/dashboard.js"), std::string::npos);
  for (const char* asset : {"/assets/dashboard.js", "/assets/dashboard.css"}) {
    const auto a = raw_exchange(s.port(), http_request("GET", asset));
    EXPECT_EQ(a.status(), 200) << asset;
    EXPECT_GT(a.body().size(), 100u) << asset;
  }
  for (const char* traversal :
       {"/assets/../CMakeLists.txt", "/assets/..%2fCMakeLists.txt", "/%2e%2e/%2e%2e/etc/passwd",
        "/assets//etc/passwd", "/assets/..\\..\\etc\\passwd", "/../../../../etc/passwd",
        "/assets/%00", "/api/../assets/dashboard.js"}) {
    const auto a = raw_exchange(s.port(), http_request("GET", traversal));
    expect_json_error(a, 400, traversal);
    EXPECT_EQ(a.bytes.find("root:"), std::string::npos);
  }
  for (const char* missing : {"/etc/passwd", "/assets/", "/assets/nope.js", "/CMakeLists.txt"})
    expect_json_error(raw_exchange(s.port(), http_request("GET", missing)), 404, missing);
}

TEST(Dashboard, StateHasThePlanAndOneRowPerMav) {
  Station s;
  const auto a = raw_exchange(s.port(), http_request("GET", "/api/state"));
  ASSERT_EQ(a.status(), 200) << a.bytes;
  EXPECT_NE(a.bytes.find("application/json"), std::string::npos);
  const json j = body_json(a);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["type"], "state");
  ASSERT_TRUE(j["plan"].is_object());
  EXPECT_GE(j["plan"]["arena"]["boundary"].size(), 4u);
  EXPECT_FALSE(j["plan"]["arena"]["dropbox"].is_null());
  ASSERT_EQ(j["plan"]["missions"].size(), 3u);
  for (const json& m : j["plan"]["missions"]) {
    EXPECT_GT(m["path"].size(), 2u);
    EXPECT_GE(m["regions"].size(), 1u);
  }
  ASSERT_EQ(j["mavs"].size(), 3u);
  for (const char* key : {"link", "link_age_s", "mission_state", "battery_remaining", "rtk_fix",
                          "rtk_correction_age_s", "estimator_health", "waypoint_index",
                          "waypoint_count", "objects_carried", "semaphore_holder", "position"})
    EXPECT_TRUE(j["mavs"][0].contains(key)) << key;
  EXPECT_TRUE(j.contains("rtk"));
  EXPECT_TRUE(j.contains("semaphore_holder"));
  EXPECT_TRUE(j["events"].is_array());
}

TEST(Dashboard, EventsSinceASequenceNumber) {
  Station s;
  const json all = body_json(raw_exchange(s.port(), http_request("GET", "/api/events?since=0")));
  ASSERT_TRUE(all.is_object());
  ASSERT_FALSE(all["events"].empty());  // planning and distribution are logged
  const std::uint64_t last = all["events"].back()["seq"];
  const json none = body_json(
      raw_exchange(s.port(), http_request("GET", "/api/events?since=" + std::to_string(last))));
  for (const json& e : none["events"]) EXPECT_GT(e["seq"].get<std::uint64_t>(), last);
  for (const char* bad : {"/api/events?since=abc", "/api/events?since=-1",
                          "/api/events?since=", "/api/events?since=99999999999999999999999"})
    expect_json_error(raw_exchange(s.port(), http_request("GET", bad)), 400, bad);
}

TEST(Dashboard, CommandsWithoutTheTokenAreRefusedAndNothingIsSent) {
  Station s;
  const std::string start = R"({"target": "fleet", "command": "start"})";
  for (const std::string& auth :
       {std::string(), bearer(""), bearer("wrong"), bearer(s.token() + "0"),
        bearer(s.token().substr(1)), "Authorization: Basic " + s.token() + "\r\n",
        "Authorization: bearer " + s.token() + "\r\n"}) {
    const auto a = raw_exchange(s.port(), http_request("POST", "/api/command", start, auth));
    expect_json_error(a, 401, auth);
    EXPECT_NE(a.bytes.find("WWW-Authenticate: Bearer"), std::string::npos);
  }
  EXPECT_EQ(s.unauthorized(), 7u);
  EXPECT_EQ(s.operator_messages(), 0u);
  EXPECT_EQ(s.operator_requests(), 0u);
}

TEST(Dashboard, ACommandWithTheTokenIsAnsweredByTheGateway) {
  Station s;
  const auto a = raw_exchange(
      s.port(), http_request("POST", "/api/command", R"({"target": "fleet", "command": "pause"})",
                             bearer(s.token())));
  // No MAV is up: the gateway may accept (nobody to wait for) or refuse; either way it answered.
  ASSERT_TRUE(a.status() == 200 || a.status() == 409) << a.bytes;
  const json j = body_json(a);
  ASSERT_TRUE(j.is_object());
  EXPECT_TRUE(j["accepted"].is_boolean()) << a.bytes;
  EXPECT_EQ(j["target"], "fleet");
  EXPECT_EQ(j["command"], "pause");
  EXPECT_GE(s.operator_messages(), 1u);
  EXPECT_EQ(s.operator_requests(), 1u);

  const auto one = raw_exchange(
      s.port(), http_request("POST", "/api/command", R"({"target": 2, "command": "land"})",
                             bearer(s.token())));
  ASSERT_TRUE(one.status() == 200 || one.status() == 409) << one.bytes;
  EXPECT_EQ(body_json(one)["target"], 2);
  EXPECT_EQ(s.operator_requests(), 2u);
}

TEST(Dashboard, BadRequestsGet4xxWithAJsonErrorAndTheServerKeepsServing) {
  Station s;
  const std::string auth = bearer(s.token());
  for (const char* body :
       {"", "{", "[]", "null", "\"start\"", R"({"target": "fleet"})", R"({"command": "start"})",
        R"({"target": "fleet", "command": "fly"})", R"({"target": "fleet", "command": 3})",
        R"({"target": 0, "command": "start"})", R"({"target": 1000, "command": "start"})",
        R"({"target": "1", "command": "start"})", R"({"target": 1.5, "command": "start"})",
        R"({"target": "FLEET", "command": "start"})",
        "{\"target\": \"fleet\", \"command\": \"\xff\"}"})
    expect_json_error(raw_exchange(s.port(), http_request("POST", "/api/command", body, auth)), 400,
                      body);
  expect_json_error(raw_exchange(s.port(), http_request("GET", "/api/command")), 405, "GET");
  expect_json_error(raw_exchange(s.port(), http_request("POST", "/api/state", "{}", auth)), 405,
                    "POST state");
  expect_json_error(raw_exchange(s.port(), http_request("DELETE", "/")), 405, "DELETE");
  expect_json_error(raw_exchange(s.port(), http_request("GET", "/api/nope")), 404, "nope");
  expect_json_error(raw_exchange(s.port(), "GET /api/state HTTP/1.1\r\nHost: x\r\n" +
                                               std::string(10000, 'x') + "\r\n\r\n"),
                    431, "huge");
  EXPECT_EQ(s.operator_requests(), 0u);
  EXPECT_EQ(raw_exchange(s.port(), http_request("GET", "/api/state")).status(), 200);
}

std::string read_source(const std::string& relative) {
  std::ifstream in(std::string(AERIE_SOURCE_DIR) + "/" + relative);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The MBZIRC arena in the arena YAML's keys, written as JSON (what the page sends), with the
// dropping zone's north-east corner at (dz_east, dz_north).
std::string mbzirc_arena_json(double dz_east, double dz_north) {
  return json{{"origin", {{"latitude", 24.4672}, {"longitude", 54.6031}, {"height", 0}}},
              {"arena", {{"enu", {{-45, -30}, {45, -30}, {45, 30}, {-45, 30}}}}},
              {"keepouts",
               {{{"name", "DZ"}, {"enu", {{-5, -5}, {5, -5}, {dz_east, dz_north}, {-5, 5}}}},
                {{"name", "LZ"}, {"enu", {{-45, -5}, {-37, -5}, {-37, 5}, {-45, 5}}}}}},
              {"dropbox", {{"enu", {0, 0}}}},
              {"launches",
               {{{"agent", 1}, {"enu", {-41, -3}}},
                {{"agent", 2}, {"enu", {-41, 0}}},
                {{"agent", 3}, {"enu", {-41, 3}}}}}}
      .dump();
}

TEST(Dashboard, ArenaSetUpLoadsMovesPlansAndSends) {
  Station s;
  const std::string auth = bearer(s.token());
  const json setup0 = body_json(raw_exchange(s.port(), http_request("GET", "/api/setup")));
  ASSERT_TRUE(setup0.is_object());
  EXPECT_TRUE(setup0["plan"].is_null());
  EXPECT_EQ(setup0["defaults"]["mavs"], 3);
  const json state0 = body_json(raw_exchange(s.port(), http_request("GET", "/api/state")));
  const auto mission_ids = [](const json& state) {
    std::vector<std::int64_t> ids;
    for (const json& m : state["plan"]["missions"]) ids.push_back(m["mission_id"]);
    return ids;
  };

  // Every set-up call is state-changing: without the token, 401 and nothing changes.
  const std::string yaml = read_source("deploy/arenas/mbzirc_ch3.yaml");
  for (const char* route : {"/api/arena", "/api/plan", "/api/missions"})
    expect_json_error(raw_exchange(s.port(), http_request("POST", route, yaml, bearer("nope"))),
                      401, route);
  EXPECT_EQ(body_json(raw_exchange(s.port(), http_request("GET", "/api/setup")))["arena_version"],
            setup0["arena_version"]);

  // Load the arena YAML and plan it.
  const auto loaded = raw_exchange(s.port(), http_request("POST", "/api/arena", yaml, auth));
  ASSERT_EQ(loaded.status(), 200) << loaded.bytes;
  EXPECT_EQ(body_json(loaded)["arena"]["keepouts"].size(), 2u);
  expect_json_error(raw_exchange(s.port(), http_request("POST", "/api/missions", "", auth)), 409,
                    "nothing planned");
  const auto planned = raw_exchange(s.port(), http_request("POST", "/api/plan", "{}", auth), 60);
  ASSERT_EQ(planned.status(), 200) << planned.bytes;
  const json plan_a = body_json(planned);
  ASSERT_EQ(plan_a["missions"].size(), 3u);
  EXPECT_GT(plan_a["figures"]["makespan_s"].get<double>(), 0);

  // Move one corner of the dropping zone, plan again: other figures and regions.
  const auto moved =
      raw_exchange(s.port(), http_request("POST", "/api/arena", mbzirc_arena_json(15, 12), auth));
  ASSERT_EQ(moved.status(), 200) << moved.bytes;
  EXPECT_TRUE(body_json(moved)["plan"].is_null());
  const auto replanned = raw_exchange(
      s.port(), http_request("POST", "/api/plan", R"({"overlap": 0.25, "mavs": 3})", auth), 60);
  ASSERT_EQ(replanned.status(), 200) << replanned.bytes;
  const json plan_b = body_json(replanned);
  EXPECT_NE(plan_b["figures"]["area_m2"], plan_a["figures"]["area_m2"]);
  EXPECT_NE(plan_b["figures"]["makespan_s"], plan_a["figures"]["makespan_s"]);
  EXPECT_NE(plan_b["missions"][0]["regions"], plan_a["missions"][0]["regions"]);
  EXPECT_EQ(plan_b["request"]["overlap"], 0.25);
  // The running plan is untouched until sent.
  EXPECT_EQ(mission_ids(body_json(raw_exchange(s.port(), http_request("GET", "/api/state")))),
            mission_ids(state0));

  const auto sent = raw_exchange(s.port(), http_request("POST", "/api/missions", "{}", auth));
  ASSERT_EQ(sent.status(), 200) << sent.bytes;
  EXPECT_EQ(body_json(sent)["sent"].size(), 3u);
  const json state1 = body_json(raw_exchange(s.port(), http_request("GET", "/api/state")));
  EXPECT_EQ(state1["plan"]["figures"]["makespan_s"], plan_b["figures"]["makespan_s"]);
  const auto before = mission_ids(state0), after = mission_ids(state1);
  ASSERT_EQ(after.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_GT(after[i], before[i]);
  EXPECT_EQ(state1["plan"]["arena"]["keepouts"][0]["ring"],
            body_json(moved)["arena"]["keepouts"][0]["ring"]);
  EXPECT_EQ(s.operator_requests(), 0u);  // missions go out signed by the ground station itself
}

TEST(Dashboard, BadArenaAndPlanRequestsAreNamedAndChangeNothing) {
  Station s;
  const std::string auth = bearer(s.token());
  const auto bad_ring = raw_exchange(
      s.port(), http_request("POST", "/api/arena",
                             "origin: {latitude: 24, longitude: 54}\narena:\n  enu: [[0, 0], "
                             "[1, 0]]\n",
                             auth));
  expect_json_error(bad_ring, 400, "two-point ring");
  EXPECT_NE(body_json(bad_ring)["error"].get<std::string>().find("POST /api/arena:3:8"),
            std::string::npos)
      << bad_ring.bytes;
  for (const char* body : {"", "{", "[1, 2]", "geojson: /etc/passwd\n",
                           R"({"type": "FeatureCollection", "features": [{"type": 3}]})"})
    expect_json_error(raw_exchange(s.port(), http_request("POST", "/api/arena", body, auth)), 400,
                      body);
  for (const char* body :
       {"[", "[]", R"({"mavs": 9})", R"({"fov_deg": "x"})", R"({"overlap": 2})", R"({"wind": 1})"})
    expect_json_error(raw_exchange(s.port(), http_request("POST", "/api/plan", body, auth)), 400,
                      body);
  EXPECT_EQ(body_json(raw_exchange(s.port(), http_request("GET", "/api/setup")))["arena_version"],
            0);
  // An arena the readers take but the planner refuses (a self-crossing keep-out): 422, named.
  json bowtie = json::parse(mbzirc_arena_json(5, 5));
  bowtie["keepouts"][0]["enu"] = {{-5, -5}, {5, 5}, {5, -5}, {-5, 5}};
  ASSERT_EQ(
      raw_exchange(s.port(), http_request("POST", "/api/arena", bowtie.dump(), auth)).status(),
      200);
  const auto refused = raw_exchange(s.port(), http_request("POST", "/api/plan", "", auth), 60);
  expect_json_error(refused, 422, "bow-tie");
  EXPECT_NE(refused.body().find("the planner refused"), std::string::npos) << refused.bytes;
  for (const char* route : {"/api/arena", "/api/plan", "/api/missions"})
    expect_json_error(raw_exchange(s.port(), http_request("GET", route)), 405, route);
  expect_json_error(raw_exchange(s.port(), http_request("POST", "/api/setup", "", auth)), 405,
                    "POST setup");
}

TEST(Dashboard, TheWebSocketSendsThePlanThenTheState) {
  Station s;
  asio::io_context io;
  beast::websocket::stream<tcp::socket> ws(io);
  ws.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), s.port()));
  ws.handshake("127.0.0.1", "/ws");
  const auto next = [&] {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  };
  const json plan = next();
  EXPECT_EQ(plan["type"], "plan");
  EXPECT_EQ(plan["plan"]["missions"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const json state = next();
    EXPECT_EQ(state["type"], "state");
    EXPECT_EQ(state["plan_version"], plan["plan_version"]);
    EXPECT_EQ(state["mavs"].size(), 3u);
  }
}

}  // namespace
}  // namespace aerie::web
