#include "web/replay_dashboard.hpp"

#include <boost/beast/http/status.hpp>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "web/fleet_json.hpp"
#include "web/http_answers.hpp"

namespace aerie::web {

namespace {

namespace http = boost::beast::http;
using nlohmann::json;

bool valid_speed(double s) { return s > 0 && s <= ReplayDashboard::kMaxSpeed; }

// A time in seconds of the flight log's base ("12.5", "1e3"); nullopt when not a finite number.
std::optional<double> parse_seconds(std::string_view text) {
  double v = 0;
  const auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || err != std::errc{} || end != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

}  // namespace

ReplayDashboard::ReplayDashboard(const LoggedFleet& fleet, RealtimeExecutor& io,
                                 ReplayDashboardOptions options)
    : fleet_(fleet),
      io_(io),
      options_(std::move(options)),
      anchor_(fleet.start()),
      anchor_wall_(std::chrono::steady_clock::now()),
      playing_(options_.playing),
      speed_(options_.speed),
      at_(anchor_),
      feed_(*this, io, FeedOptions{options_.listen, options_.limits, options_.push_period}) {
  if (!valid_speed(speed_))
    throw std::invalid_argument("replay speed must be in (0, " + std::to_string(kMaxSpeed) +
                                "], not " + std::to_string(speed_));
  feed_.start();
}

Time ReplayDashboard::position() const {
  if (!playing_) return anchor_;
  const auto wall = std::chrono::steady_clock::now() - anchor_wall_;
  const Time t =
      anchor_ + std::chrono::duration_cast<Duration>(std::chrono::duration<double, std::nano>(
                    static_cast<double>(Duration(wall).count()) * speed_));
  return std::min(t, fleet_.end());
}

double ReplayDashboard::seconds(Time t) const { return static_cast<double>(to_utime(t)) * 1e-6; }

json ReplayDashboard::replay_json(Time at) const {
  return {{"source", options_.source},
          {"flight", fleet_.info().id},
          {"flight_name", fleet_.info().name},
          {"start", seconds(fleet_.start())},
          {"end", seconds(fleet_.end())},
          {"t", seconds(at)},
          {"playing", playing_},
          {"speed", speed_},
          {"seeks", seeks_}};
}

json ReplayDashboard::state_json(Time at, std::uint64_t version) const {
  FleetSnapshot snapshot = fleet_.snapshot_at(at);
  snapshot.version = version;
  json doc = fleet_state_json(snapshot, options_.events_in_state);
  doc["type"] = "state";
  doc["replay"] = replay_json(at);
  return doc;
}

void ReplayDashboard::settle() {
  at_ = position();
  if (playing_ && at_ >= fleet_.end()) {  // played to the end: stop there
    anchor_ = at_ = fleet_.end();
    playing_ = false;
  }
  plan_at_ = fleet_.plan_at(at_);
}

std::uint64_t ReplayDashboard::plan_signature() const { return plan_at_ ? plan_at_->signature : 0; }

json ReplayDashboard::plan_document() const { return plan_json(plan_at_); }

bool ReplayDashboard::state_changed() const {
  return shown_ != at_ || shown_seeks_ != seeks_ || shown_playing_ != playing_ ||
         shown_speed_ != speed_;
}

json ReplayDashboard::state_document() {
  shown_ = at_;
  shown_seeks_ = seeks_;
  shown_playing_ = playing_;
  shown_speed_ = speed_;
  return state_json(at_, ++state_version_);
}

json ReplayDashboard::events_document(std::uint64_t since) const {
  return events_since_json(fleet_.snapshot_at(position()), since);
}

bool ReplayDashboard::route(std::string_view path, std::string_view query, const Request& request,
                            HttpServer::Reply& reply) {
  const bool get = request.method() == http::verb::get;
  if (path == "/api/command" || path == "/api/arena" || path == "/api/plan" ||
      path == "/api/missions" || path == "/api/setup") {
    reply(error_response(http::status::forbidden,
                         "read-only: this dashboard replays " + options_.source + " (flight " +
                             std::to_string(fleet_.info().id) +
                             "); nothing can be commanded or set up from a replay"));
    return true;
  }
  if (path == "/api/state" && get) {
    const auto text = query_value(query, "t");
    if (!text) return false;  // at the replay's position: the feed's
    const std::optional<double> t = parse_seconds(*text);
    const double start = seconds(fleet_.start()), end = seconds(fleet_.end());
    if (!t || *t < start || *t > end) {
      reply(error_response(http::status::bad_request,
                           "t must be a time in seconds within the flight, " +
                               std::to_string(start) + " .. " + std::to_string(end)));
      return true;
    }
    const Time at = from_utime(std::llround(*t * 1e6));
    json doc = state_json(at, 0);
    doc["plan"] = plan_json(fleet_.plan_at(at));
    reply(json_response(http::status::ok, doc));
    return true;
  }
  if (path == "/api/replay") {
    if (request.method() == http::verb::post) {
      post_replay(request, std::move(reply));
    } else if (!get) {
      Response res = error_response(http::status::method_not_allowed, "use GET or POST");
      res.set(boost::beast::http::field::allow, "GET, POST");
      reply(std::move(res));
    } else {
      reply(json_response(http::status::ok, replay_json(position())));
    }
    return true;
  }
  return false;
}

void ReplayDashboard::post_replay(const Request& request, HttpServer::Reply reply) {
  const json body = json::parse(request.body(), nullptr, false);
  if (body.is_discarded() || !body.is_object())
    return reply(error_response(http::status::bad_request,
                                "POST /api/replay: the body must be a JSON object with "
                                "\"t\", \"playing\" and/or \"speed\""));
  for (const auto& [key, value] : body.items())
    if (key != "t" && key != "playing" && key != "speed")
      return reply(error_response(http::status::bad_request, "POST /api/replay: unknown key \"" +
                                                                 key + "\" (t, playing, speed)"));
  std::optional<Time> seek;
  if (const auto it = body.find("t"); it != body.end()) {
    const double start = seconds(fleet_.start()), end = seconds(fleet_.end());
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < start ||
        it->get<double>() > end)
      return reply(error_response(http::status::bad_request,
                                  "POST /api/replay: \"t\" must be a time in seconds within the "
                                  "flight, " +
                                      std::to_string(start) + " .. " + std::to_string(end)));
    seek = from_utime(std::llround(it->get<double>() * 1e6));
  }
  std::optional<bool> play;
  if (const auto it = body.find("playing"); it != body.end()) {
    if (!it->is_boolean())
      return reply(error_response(http::status::bad_request,
                                  "POST /api/replay: \"playing\" must be true or false"));
    play = it->get<bool>();
  }
  std::optional<double> speed;
  if (const auto it = body.find("speed"); it != body.end()) {
    if (!it->is_number() || !valid_speed(it->get<double>()))
      return reply(error_response(http::status::bad_request,
                                  "POST /api/replay: \"speed\" must be a number in (0, " +
                                      std::to_string(kMaxSpeed) + "]"));
    speed = it->get<double>();
  }
  // Re-anchored at the position now, so a change of speed or a pause keeps the place.
  anchor_ = position();
  anchor_wall_ = std::chrono::steady_clock::now();
  if (seek) {
    anchor_ = *seek;
    ++seeks_;
  }
  if (speed) speed_ = *speed;
  if (play) {
    playing_ = *play;
    // Playing from the end starts again from the start.
    if (playing_ && anchor_ >= fleet_.end() && !seek) {
      anchor_ = fleet_.start();
      ++seeks_;
    }
  }
  feed_.push();
  reply(json_response(http::status::ok, replay_json(position())));
}

}  // namespace aerie::web
