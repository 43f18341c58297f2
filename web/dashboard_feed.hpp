// What the live dashboard (web/dashboard.hpp) and the replay (web/replay_dashboard.hpp) serve
// alike: the HttpServer, the page's files, the plan and state documents cached and serialised
// once per change for every client, the WebSocket push (the plan when it changes, then the state
// every push_period), GET /api/state and GET /api/events. A FeedSource says what the documents
// are now and answers its own routes.
//
//   GET /, /index.html, /assets/NAME   the page (embedded, web/assets/); 404 for another name
//   GET /api/state                     the state document with "plan" added
//   GET /api/events?since=SEQ          the source's events after SEQ; 400 for a bad SEQ
//   GET /ws                            WebSocket: {"type": "plan", "plan_version", "plan"} on
//                                      connection and when the plan changes, then
//                                      {"type": "state", "plan_version", ...} every push_period
//   a path that is not clean           400; a route nobody has: 404
//
// Threads: everything runs on the thread of `io`.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "protocol/realtime_executor.hpp"
#include "web/http_server.hpp"

namespace aerie::web {

class FeedSource {
 public:
  // Brings the source to now before the documents are asked for (the replay's clock stops at
  // the flight's end); the live one has nothing to do.
  virtual void settle() {}
  // The plan's identity now: another value means another plan.
  virtual std::uint64_t plan_signature() const = 0;
  // The plan document now (web/fleet_json.hpp plan_json).
  virtual nlohmann::json plan_document() const = 0;
  // Whether the fleet has changed since the last state_document().
  virtual bool state_changed() const = 0;
  // The state document now (web/fleet_json.hpp fleet_state_json, and what the source adds).
  virtual nlohmann::json state_document() = 0;
  // GET /api/events: the events after `since` (web/fleet_json.hpp events_since_json).
  virtual nlohmann::json events_document(std::uint64_t since) const = 0;
  // The source's own routes, asked first: false when `path` is none of them (`reply` untouched).
  virtual bool route(std::string_view path, std::string_view query, const Request& request,
                     HttpServer::Reply& reply) = 0;

 protected:
  ~FeedSource() = default;
};

struct FeedOptions {
  Listen listen;
  HttpLimits limits;
  Duration push_period = std::chrono::milliseconds(100);  // WebSocket state, wall clock
};

class DashboardFeed {
 public:
  // Listens at once; nothing is pushed before start(). @throws what HttpServer throws (the
  // address). @pre source and io outlive the feed.
  DashboardFeed(FeedSource& source, RealtimeExecutor& io, FeedOptions options);
  DashboardFeed(const DashboardFeed&) = delete;
  DashboardFeed& operator=(const DashboardFeed&) = delete;

  // Builds the documents, hands them to the server for every client that connects, and starts
  // the push timer.
  void start();
  // Brings the documents up to date and sends them to every WebSocket client (the plan only
  // when it changed).
  void push();

  boost::asio::ip::tcp::endpoint local_endpoint() const { return server_.local_endpoint(); }
  const HttpServer& server() const { return server_; }

 private:
  // Brings the cached documents up to date; true when the plan changed.
  bool refresh();
  void handle(const Request& request, HttpServer::Reply reply);

  FeedSource& source_;
  RealtimeExecutor& io_;
  FeedOptions options_;

  std::uint64_t plan_signature_ = 0;
  std::uint64_t plan_version_ = 0;
  nlohmann::json plan_;
  std::shared_ptr<const std::string> plan_message_;
  nlohmann::json state_;
  std::shared_ptr<const std::string> state_message_;

  HttpServer server_;
  TimerHandle push_timer_;
};

}  // namespace aerie::web
