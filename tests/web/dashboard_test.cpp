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
#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "aerie_msgs/header_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "protocol/channels.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "tests/web/raw_http.hpp"
#include "web/access_token.hpp"

namespace aerie::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using nlohmann::json;
using tcp = asio::ip::tcp;
using test::http_request;
using test::raw_exchange;

// aerie-gs's composition on a real-time executor in a thread of its own; the test is the client.
class Station {
 public:
  Station() : bus_(ex_) {
    GroundStationOptions o;
    o.key = simulation_key(aerie_msgs::header_t::GROUND_STATION);
    o.roster = simulation_roster({1, 2, 3});
    o.arena = coverage::load_arena_geojson(std::string(AERIE_SOURCE_DIR) +
                                           "/deploy/arenas/mbzirc_ch3.geojson");
    o.fleet = load_fleet(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
    o.status_period = Duration::zero();
    gs_ = std::make_unique<GroundStation>(bus_, ex_, &ex_, std::move(o));
    requests_on_bus_ = bus_.subscribe(std::string(channels::kOperatorCommand),
                                      [this](const BusMessage&) { ++operator_messages_; });
    DashboardOptions d;
    d.listen.endpoint = tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
    d.token = token_;
    dashboard_ = std::make_unique<Dashboard>(*gs_, bus_, ex_, ex_, simulation_roster({1, 2, 3}),
                                             simulation_key(aerie_msgs::header_t::OPERATOR), d);
    port_ = dashboard_->local_endpoint().port();
    thread_ = std::thread([this] { ex_.run(); });
  }
  ~Station() {
    ex_.stop();
    thread_.join();
    dashboard_.reset();
    gs_.reset();
  }

  std::uint16_t port() const { return port_; }
  const std::string& token() const { return token_; }

  template <class F>
  auto on_station(F f) {
    std::promise<decltype(f())> done;
    auto result = done.get_future();
    ex_.post([&] { done.set_value(f()); });
    return result.get();
  }
  std::uint64_t operator_messages() {
    return on_station([this] { return operator_messages_; });
  }
  std::uint64_t operator_requests() {
    return on_station([this] { return gs_->missions()->operator_requests(); });
  }
  std::uint64_t unauthorized() {
    return on_station([this] { return dashboard_->unauthorized(); });
  }

 private:
  RealtimeExecutor ex_;
  InProcessBus bus_;
  std::string token_ = make_access_token();
  std::unique_ptr<GroundStation> gs_;
  std::unique_ptr<Dashboard> dashboard_;
  Subscription requests_on_bus_;
  std::uint64_t operator_messages_ = 0;
  std::uint16_t port_ = 0;
  std::thread thread_;
};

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
