#include "web/dashboard.hpp"

#include <boost/beast/http/field.hpp>
#include <boost/beast/http/status.hpp>
#include <charconv>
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

constexpr int kPlanTopic = 0;  // sent before the state when both wait
constexpr int kStateTopic = 1;

}  // namespace

Dashboard::Dashboard(GroundStation& gs, Bus& bus, Executor& executor, RealtimeExecutor& io,
                     const Roster& roster, std::optional<PrivateKey> operator_key,
                     DashboardOptions options)
    : gs_(gs),
      io_(io),
      options_(std::move(options)),
      planner_(io.io_context()),
      server_(
          io.io_context(), options_.listen, "/ws",
          [this](const Request& request, HttpServer::Reply reply) {
            handle(request, std::move(reply));
          },
          options_.limits) {
  if (options_.token.empty()) throw std::invalid_argument("the dashboard needs a token");
  if (operator_key && gs_.missions() != nullptr) {
    signer_.emplace(aerie_msgs::header_t::OPERATOR, std::move(*operator_key));
    verifier_.emplace(roster);
    client_ = std::make_unique<OperatorClient>(bus, executor, *signer_, *verifier_);
  }
  gs_.view().rebuild();  // the first page load sees the fleet, not an empty snapshot
  refresh();
  server_.broadcast(kPlanTopic, plan_message_);
  server_.broadcast(kStateTopic, state_message_);
  push_timer_ = io_.every(options_.push_period, [this] { push(); });
}

bool Dashboard::refresh() {
  bool plan_changed = false;
  const std::uint64_t signature = plan_signature(gs_.missions());
  if (!plan_message_ || signature != plan_signature_) {
    plan_signature_ = signature;
    plan_ = plan_json(gs_.missions());
    ++plan_version_;
    plan_message_ = std::make_shared<const std::string>(
        dump_json(json{{"type", "plan"}, {"plan_version", plan_version_}, {"plan", plan_}}));
    plan_changed = true;
  }
  const auto snapshot = gs_.view().snapshot();
  if (!state_message_ || snapshot->version != state_version_ || plan_changed) {
    state_version_ = snapshot->version;
    state_ = fleet_state_json(*snapshot, options_.events_in_state);
    state_["type"] = "state";
    state_["plan_version"] = plan_version_;
    state_message_ = std::make_shared<const std::string>(dump_json(state_));
  }
  return plan_changed;
}

void Dashboard::push() {
  if (refresh()) server_.broadcast(kPlanTopic, plan_message_);
  server_.broadcast(kStateTopic, state_message_);
}

void Dashboard::handle(const Request& request, HttpServer::Reply reply) {
  const std::string_view target(request.target().data(), request.target().size());
  const auto q = target.find('?');
  const std::string_view path = target.substr(0, q);
  const std::string_view query = q == std::string_view::npos ? "" : target.substr(q + 1);
  if (!clean_path(path)) return reply(error_response(http::status::bad_request, "bad path"));

  if (path == "/api/command" || path == "/api/arena" || path == "/api/plan" ||
      path == "/api/missions") {
    if (request.method() != http::verb::post) return reply(method_not_allowed("POST"));
    if (!authorized(request, reply)) return;
    if (path == "/api/command") return command(request, std::move(reply));
    if (gs_.missions() == nullptr)
      return reply(
          error_response(http::status::service_unavailable,
                         "this ground station runs no missions (no --arena): nothing to set up"));
    if (path == "/api/arena") return post_arena(request, std::move(reply));
    if (path == "/api/plan") return post_plan(request, std::move(reply));
    return post_missions(std::move(reply));
  }

  const bool get = request.method() == http::verb::get;
  const auto not_get = [] { return method_not_allowed("GET"); };
  if (path == "/" || path == "/index.html" || path.starts_with("/assets/")) {
    if (!get) return reply(not_get());
    const EmbeddedFile* file = page_file(path);
    if (file == nullptr) return reply(error_response(http::status::not_found, "no such file"));
    return reply(file_response(*file));
  }
  if (path == "/api/state") {
    if (!get) return reply(not_get());
    refresh();
    json doc = state_;
    doc["plan"] = plan_;
    return reply(json_response(http::status::ok, doc));
  }
  if (path == "/api/setup") {
    if (!get) return reply(not_get());
    if (gs_.missions() == nullptr)
      return reply(
          error_response(http::status::service_unavailable,
                         "this ground station runs no missions (no --arena): nothing to set up"));
    return reply(json_response(http::status::ok, setup_json()));
  }
  if (path == "/api/events") {
    if (!get) return reply(not_get());
    std::uint64_t since = 0;
    if (const auto text = query_value(query, "since")) {
      const auto [end, err] = std::from_chars(text->data(), text->data() + text->size(), since);
      if (text->empty() || err != std::errc{} || end != text->data() + text->size())
        return reply(
            error_response(http::status::bad_request, "since must be a sequence number >= 0"));
    }
    return reply(json_response(http::status::ok, events_since_json(*gs_.view().snapshot(), since)));
  }
  return reply(error_response(http::status::not_found, "no such route"));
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
