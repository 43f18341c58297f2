#include "web/dashboard.hpp"

#include <boost/beast/http/field.hpp>
#include <boost/beast/http/status.hpp>
#include <stdexcept>
#include <string_view>
#include <variant>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "protocol/input_error.hpp"
#include "web/access_token.hpp"
#include "web/arena_setup.hpp"
#include "web/fleet_json.hpp"
#include "web/http_answers.hpp"

namespace aerie::web {

namespace {

namespace http = boost::beast::http;
using nlohmann::json;

}  // namespace

Dashboard::Dashboard(GroundStation& gs, Bus& bus, Executor& executor, RealtimeExecutor& io,
                     const Roster& roster, std::optional<PrivateKey> operator_key,
                     DashboardOptions options)
    : gs_(gs),
      io_(io),
      options_(std::move(options)),
      planner_(io.io_context()),
      feed_(*this, io, FeedOptions{options_.listen, options_.limits, options_.push_period}) {
  if (options_.token.empty()) throw std::invalid_argument("the dashboard needs a token");
  if (operator_key && gs_.missions() != nullptr) {
    signer_.emplace(aerie_msgs::header_t::OPERATOR, std::move(*operator_key));
    verifier_.emplace(roster);
    client_ = std::make_unique<OperatorClient>(bus, executor, *signer_, *verifier_);
  }
  gs_.view().rebuild();  // the first page load sees the fleet, not an empty snapshot
  feed_.start();
}

std::uint64_t Dashboard::plan_signature() const {
  return aerie::web::plan_signature(gs_.missions());
}

json Dashboard::plan_document() const { return plan_json(gs_.missions()); }

bool Dashboard::state_changed() const { return gs_.view().snapshot()->version != state_version_; }

json Dashboard::state_document() {
  const auto snapshot = gs_.view().snapshot();
  state_version_ = snapshot->version;
  return fleet_state_json(*snapshot, options_.events_in_state);
}

json Dashboard::events_document(std::uint64_t since) const {
  return events_since_json(*gs_.view().snapshot(), since);
}

bool Dashboard::route(std::string_view path, std::string_view, const Request& request,
                      HttpServer::Reply& reply) {
  const auto no_missions = [] {
    return error_response(http::status::service_unavailable,
                          "this ground station runs no missions (no --arena): nothing to set up");
  };
  if (path == "/api/command" || path == "/api/arena" || path == "/api/plan" ||
      path == "/api/missions") {
    if (request.method() != http::verb::post) {
      reply(method_not_allowed("POST"));
      return true;
    }
    if (!authorized(request, reply)) return true;
    if (path == "/api/command")
      command(request, std::move(reply));
    else if (gs_.missions() == nullptr)
      reply(no_missions());
    else if (path == "/api/arena")
      post_arena(request, std::move(reply));
    else if (path == "/api/plan")
      post_plan(request, std::move(reply));
    else
      post_missions(std::move(reply));
    return true;
  }
  if (path == "/api/setup") {
    if (request.method() != http::verb::get)
      reply(method_not_allowed("GET"));
    else if (gs_.missions() == nullptr)
      reply(no_missions());
    else
      reply(json_response(http::status::ok, setup_json()));
    return true;
  }
  return false;
}

bool Dashboard::authorized(const Request& request, HttpServer::Reply& reply) {
  const auto auth = request.find(http::field::authorization);
  if (auth != request.end() &&
      bearer_matches(std::string_view(auth->value().data(), auth->value().size()), options_.token))
    return true;
  ++unauthorized_;
  Response res = error_response(http::status::unauthorized, "missing or wrong token");
  res.set(http::field::www_authenticate, "Bearer");
  reply(std::move(res));
  return false;
}

const coverage::Arena& Dashboard::setup_arena() const {
  return setup_arena_ ? *setup_arena_ : gs_.missions()->arena();
}

json Dashboard::setup_json() const {
  const MissionManager& m = *gs_.missions();
  return {{"arena", arena_json(setup_arena())},
          {"arena_version", setup_version_},
          {"plan", setup_plan_ ? setup_plan_->doc : json(nullptr)},
          {"planning", planner_.busy()},
          {"defaults", plan_request_defaults(m.fleet(), setup_arena())}};
}

void Dashboard::post_arena(const Request& request, HttpServer::Reply reply) {
  try {
    setup_arena_ = parse_arena_body(request.body(), "POST /api/arena");
  } catch (const InputError& e) {
    return reply(error_response(http::status::bad_request, e.what()));
  } catch (const std::exception& e) {
    // The readers' own libraries (YAML, JSON) may throw for input they cannot take either.
    return reply(
        error_response(http::status::bad_request,
                       std::string("POST /api/arena: cannot read the arena: ") + e.what()));
  }
  ++setup_version_;
  setup_plan_.reset();
  reply(json_response(http::status::ok, setup_json()));
}

void Dashboard::post_plan(const Request& request, HttpServer::Reply reply) {
  if (planner_.busy())
    return reply(
        error_response(http::status::conflict, "a plan is being made; ask again when it is done"));
  const std::string& text = request.body();
  const json body = text.empty() ? json::object() : json::parse(text, nullptr, false);
  PlanRequest plan_request;
  try {
    plan_request = parse_plan_request(body, setup_arena(), gs_.missions()->fleet());
  } catch (const std::invalid_argument& e) {
    return reply(
        error_response(http::status::bad_request, std::string("POST /api/plan: ") + e.what()));
  }
  json asked = {{"fov_deg", plan_request.params.fov_deg},
                {"overlap", plan_request.params.overlap},
                {"aspect", plan_request.params.aspect},
                {"mavs", plan_request.agents.size()}};
  for (const coverage::AgentSpec& a : plan_request.agents)
    asked["altitudes"].push_back(a.altitude_m);
  coverage::Arena arena = setup_arena();
  const std::uint64_t version = setup_version_;
  const coverage::PlanParams params = plan_request.params;
  planner_.plan(
      arena, std::move(plan_request.agents), params,
      [this, arena, version, params, asked = std::move(asked),
       reply = std::move(reply)](BackgroundPlanner::Outcome outcome) mutable {
        if (auto* refusal = std::get_if<std::string>(&outcome))
          return reply(error_response(http::status::unprocessable_entity,
                                      "the planner refused: " + *refusal));
        auto& plan = std::get<coverage::Plan>(outcome);
        json doc = planned_json(plan);
        doc["arena_version"] = version;
        doc["request"] = std::move(asked);
        // Kept for POST /api/missions unless the arena changed while planning.
        if (version == setup_version_)
          setup_plan_ = SetupPlan{version, std::move(arena), params, std::move(plan), doc};
        reply(json_response(http::status::ok, doc));
      });
}

void Dashboard::post_missions(HttpServer::Reply reply) {
  if (!setup_plan_)
    return reply(error_response(http::status::conflict,
                                "no plan of the arena being set up to send: POST /api/plan first"));
  MissionManager& m = *gs_.missions();
  try {
    m.replace_plan(setup_plan_->arena, setup_plan_->params, setup_plan_->plan);
  } catch (const std::invalid_argument& e) {
    return reply(error_response(http::status::conflict, e.what()));
  }
  json sent = json::array();
  for (const auto& [id, track] : m.missions())
    sent.push_back({{"id", id}, {"mission_id", track.mission_id}});
  // The missions' arena is now the running one: the set-up goes on from it.
  setup_arena_.reset();
  ++setup_version_;
  setup_plan_.reset();
  reply(json_response(http::status::ok, json{{"sent", std::move(sent)}}));
}

void Dashboard::command(const Request& request, HttpServer::Reply reply) {
  const json body = json::parse(request.body(), nullptr, false);
  if (body.is_discarded() || !body.is_object())
    return reply(error_response(http::status::bad_request, "the body must be a JSON object"));
  const auto target_it = body.find("target");
  const auto command_it = body.find("command");
  if (target_it == body.end() || command_it == body.end() || !command_it->is_string())
    return reply(
        error_response(http::status::bad_request,
                       "needs \"target\" (\"fleet\" or a MAV id) and \"command\" (a string)"));
  std::int32_t target = 0;
  if (target_it->is_string() && *target_it == "fleet") {
    target = aerie_msgs::command_t::FLEET;
  } else if (target_it->is_number_integer() && *target_it >= 1 && *target_it <= 999) {
    target = target_it->get<std::int32_t>();
  } else {
    return reply(error_response(http::status::bad_request,
                                "\"target\" must be \"fleet\" or a MAV id 1..999"));
  }
  const std::string word = command_it->get<std::string>();
  std::int8_t kind = 0;
  try {
    kind = operator_command_kind(word);
  } catch (const std::invalid_argument& e) {
    return reply(
        error_response(http::status::bad_request,
                       std::string(e.what()) + " (start, pause, resume, abort, land or return)"));
  }
  if (!client_)
    return reply(error_response(
        http::status::service_unavailable,
        "this ground station runs no missions or has no operator key (--arena, --operator-key)"));

  // Answered once: by the gateway's reply, or by the time-out.
  struct Pending {
    HttpServer::Reply reply;
    TimerHandle timeout;
    bool done = false;
  };
  auto pending = std::make_shared<Pending>();
  pending->reply = std::move(reply);
  const json target_json = target == aerie_msgs::command_t::FLEET ? json("fleet") : json(target);
  const std::int64_t request_id = client_->request(
      target, kind, [pending, target_json, word](const aerie_msgs::operator_reply_t& r) {
        if (pending->done) return;
        pending->done = true;
        pending->timeout.reset();
        const bool accepted = r.accepted != 0;
        pending->reply(json_response(accepted ? http::status::ok : http::status::conflict,
                                     json{{"accepted", accepted},
                                          {"reason", r.reason},
                                          {"request_id", r.request_id},
                                          {"command_id", r.command_id},
                                          {"target", target_json},
                                          {"command", word}}));
      });
  std::weak_ptr<Pending> weak = pending;
  pending->timeout = io_.after(options_.answer_timeout, [weak, request_id] {
    const auto p = weak.lock();
    if (!p || p->done) return;
    p->done = true;
    p->reply(error_response(http::status::gateway_timeout,
                            "no answer from the ground station's operator gateway to request " +
                                std::to_string(request_id)));
  });
}

}  // namespace aerie::web
