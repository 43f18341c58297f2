// The dashboard over a recorded flight (`aerie replay FLIGHT.db`): the same page, documents and
// WebSocket as the live dashboard (web/dashboard.hpp), drawn from a LoggedFleet at the replay's
// position instead of the ground station's FleetView, with a replay clock the page (or a script)
// plays, pauses, speeds up and moves anywhere in the flight (web/README.md, "Replay").
//
//   GET  /, /assets/NAME        the page
//   GET  /api/state[?t=S]       plan + fleet state at the replay's position (or at t, in the
//                               flight log's seconds, without moving the replay), plus "replay"
//   GET  /api/events?since=SEQ  events up to the replay's position after SEQ
//   GET  /api/replay            the replay clock: {"t", "start", "end", "playing", "speed", ...}
//   POST /api/replay            {"t"?, "playing"?, "speed"?}: seek, play or pause, speed
//   GET  /ws                    {"type": "plan"} when the missions at the position change, then
//                               {"type": "state"} every push_period
//   POST /api/command, /api/arena, /api/plan, /api/missions, GET /api/setup: 403, read-only
//
// The replay clock is one for the server (every page follows it). Moving it needs no token: a
// replay commands nothing and its log is opened read-only.
//
// Threads: everything runs on the thread of `io`.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "groundstation/logged_fleet.hpp"
#include "protocol/realtime_executor.hpp"
#include "web/dashboard_feed.hpp"
#include "web/http_server.hpp"

namespace aerie::web {

struct ReplayDashboardOptions {
  Listen listen;  // default 127.0.0.1:8080
  HttpLimits limits;
  Duration push_period = std::chrono::milliseconds(100);  // WebSocket state, wall clock
  std::size_t events_in_state = 50;
  double speed = 1.0;  // (0, kMaxSpeed]
  bool playing = true;
  std::string source;  // what is replayed, shown on the page (the file's name)
};

class ReplayDashboard : private FeedSource {
 public:
  static constexpr double kMaxSpeed = 1000;

  // Starts at the flight's start. @throws std::invalid_argument for a speed outside
  // (0, kMaxSpeed]; what HttpServer throws (the address).
  // @pre fleet and io outlive the dashboard.
  ReplayDashboard(const LoggedFleet& fleet, RealtimeExecutor& io, ReplayDashboardOptions options);
  ReplayDashboard(const ReplayDashboard&) = delete;
  ReplayDashboard& operator=(const ReplayDashboard&) = delete;

  boost::asio::ip::tcp::endpoint local_endpoint() const { return feed_.local_endpoint(); }
  const HttpServer& server() const { return feed_.server(); }

  // The replay's position now, in [fleet.start(), fleet.end()].
  Time position() const;
  bool playing() const { return playing_; }
  double speed() const { return speed_; }

 private:
  // FeedSource: the documents at the replay's position, taken by settle().
  void settle() override;
  std::uint64_t plan_signature() const override;
  nlohmann::json plan_document() const override;
  bool state_changed() const override;
  nlohmann::json state_document() override;
  nlohmann::json events_document(std::uint64_t since) const override;
  // /api/replay, GET /api/state?t=S, and 403 for what a replay cannot do.
  bool route(std::string_view path, std::string_view query, const Request& request,
             HttpServer::Reply& reply) override;
  void post_replay(const Request& request, HttpServer::Reply reply);
  nlohmann::json replay_json(Time at) const;
  nlohmann::json state_json(Time at, std::uint64_t version) const;
  double seconds(Time t) const;

  const LoggedFleet& fleet_;
  RealtimeExecutor& io_;
  ReplayDashboardOptions options_;

  // The clock: at steady time `anchor_wall_` it read `anchor_`; it advances at `speed_` while
  // playing, and stops at the flight's end.
  Time anchor_;
  std::chrono::steady_clock::time_point anchor_wall_;
  bool playing_ = false;
  double speed_ = 1.0;
  std::uint64_t seeks_ = 0;  // jumps made (the page starts its trails again at each)

  // The position settle() took, and its plan.
  Time at_;
  std::optional<LoggedPlan> plan_at_;
  // What the last state document showed.
  std::optional<Time> shown_;
  std::uint64_t shown_seeks_ = 0;
  bool shown_playing_ = false;
  double shown_speed_ = 0;
  std::uint64_t state_version_ = 0;

  DashboardFeed feed_;
};

}  // namespace aerie::web
