// The ground station's web dashboard: the page, the JSON API and the live WebSocket, served by
// an HttpServer on the ground station's real-time io_context (web/README.md documents routes,
// documents and limits).
//
//   GET  /                      the page (embedded, web/assets/)
//   GET  /assets/NAME           its other files
//   GET  /api/state             plan + fleet state (FleetView snapshot)
//   GET  /api/events?since=SEQ  events after SEQ
//   POST /api/command           {"target": "fleet" | id, "command": "start" | ... | "return"}
//   GET  /api/setup             the arena being set up, its last plan, the planning defaults
//   POST /api/arena             an arena (GeoJSON or arena YAML) to set up
//   POST /api/plan              plan it (web/arena_setup.hpp), off the ground station's thread
//   POST /api/missions          send the last plan's missions (signed by the ground station)
//   GET  /ws                    WebSocket: {"type": "plan"} when the plan changes, then
//                               {"type": "state"} every push_period
//
// The set-up is one for the whole dashboard (every client sees and edits the same); it starts as
// the running arena, and nothing reaches the fleet before POST /api/missions.
//
// Reading is open; POST needs `Authorization: Bearer <token>` (401 otherwise, and nothing is
// sent). A command goes through an OperatorClient, signed like `aerie command`, to the ground
// station's operator gateway on the bus; the HTTP answer is the gateway's reply.
//
// Threads: the server, its timer and the operator client run on the thread of `io` and
// `executor` (one thread in aerie-gs, where the ground station's executor is `io` itself or a
// SimClockExecutor driven by it). The state is read from FleetView snapshots and, for the plan,
// from the mission manager on that same thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundstation/ground_station.hpp"
#include "groundstation/operator_client.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/node_key.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"
#include "web/background_planner.hpp"
#include "web/dashboard_feed.hpp"
#include "web/http_server.hpp"

namespace aerie::web {

struct DashboardOptions {
  Listen listen;      // default 127.0.0.1:8080
  std::string token;  // the control token (make_access_token()); must not be empty
  HttpLimits limits;
  Duration push_period = std::chrono::milliseconds(100);  // WebSocket state, wall clock
  Duration answer_timeout = std::chrono::seconds(10);     // command without a reply: 504
  std::size_t events_in_state = 50;                       // newest events in each state
};

class Dashboard : private FeedSource {
 public:
  // `operator_key`: the operator's private key (node header_t::OPERATOR of `roster`, the
  // ground station's roster); commands are signed with it and the replies verified against the
  // roster. No operator key or no mission manager: POST /api/command is 503.
  // @throws std::invalid_argument for an empty token; what HttpServer throws (the address).
  // @pre gs, bus, executor and io outlive the dashboard; executor is the ground station's.
  Dashboard(GroundStation& gs, Bus& bus, Executor& executor, RealtimeExecutor& io,
            const Roster& roster, std::optional<PrivateKey> operator_key, DashboardOptions options);
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // Where it listens.
  boost::asio::ip::tcp::endpoint local_endpoint() const { return feed_.local_endpoint(); }
  const HttpServer& server() const { return feed_.server(); }
  // POST requests refused for a missing or wrong token.
  std::uint64_t unauthorized() const { return unauthorized_; }

 private:
  // FeedSource: the plan of the mission manager, the state of the fleet view's snapshot.
  std::uint64_t plan_signature() const override;
  nlohmann::json plan_document() const override;
  bool state_changed() const override;
  nlohmann::json state_document() override;
  nlohmann::json events_document(std::uint64_t since) const override;
  // POST /api/command, /api/arena, /api/plan, /api/missions and GET /api/setup.
  bool route(std::string_view path, std::string_view query, const Request& request,
             HttpServer::Reply& reply) override;
  void command(const Request& request, HttpServer::Reply reply);
  void post_arena(const Request& request, HttpServer::Reply reply);
  void post_plan(const Request& request, HttpServer::Reply reply);
  void post_missions(HttpServer::Reply reply);
  // False (and 401 answered) unless the request carries the control token.
  bool authorized(const Request& request, HttpServer::Reply& reply);
  nlohmann::json setup_json() const;
  const coverage::Arena& setup_arena() const;

  GroundStation& gs_;
  RealtimeExecutor& io_;
  DashboardOptions options_;
  std::optional<Signer> signer_;
  std::optional<Verifier> verifier_;
  std::unique_ptr<OperatorClient> client_;
  std::uint64_t unauthorized_ = 0;

  std::uint64_t state_version_ = 0;  // of the snapshot the last state document was made of

  // The arena set-up: the arena being edited (unset: the running one), and its last plan.
  struct SetupPlan {
    std::uint64_t arena_version = 0;  // of the arena it was planned over
    coverage::Arena arena;
    coverage::PlanParams params;
    coverage::Plan plan;
    nlohmann::json doc;  // planned_json + the request's parameters
  };
  std::optional<coverage::Arena> setup_arena_;
  std::uint64_t setup_version_ = 0;
  std::optional<SetupPlan> setup_plan_;
  BackgroundPlanner planner_;

  DashboardFeed feed_;
};

}  // namespace aerie::web
