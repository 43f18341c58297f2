#include "web/dashboard_feed.hpp"

#include <boost/beast/http/status.hpp>
#include <charconv>

#include "web/fleet_json.hpp"
#include "web/http_answers.hpp"

namespace aerie::web {

namespace {

namespace http = boost::beast::http;
using nlohmann::json;

constexpr int kPlanTopic = 0;  // sent before the state when both wait
constexpr int kStateTopic = 1;

}  // namespace

DashboardFeed::DashboardFeed(FeedSource& source, RealtimeExecutor& io, FeedOptions options)
    : source_(source),
      io_(io),
      options_(std::move(options)),
      server_(
          io.io_context(), options_.listen, "/ws",
          [this](const Request& request, HttpServer::Reply reply) {
            handle(request, std::move(reply));
          },
          options_.limits) {}

void DashboardFeed::start() {
  refresh();
  server_.broadcast(kPlanTopic, plan_message_);
  server_.broadcast(kStateTopic, state_message_);
  push_timer_ = io_.every(options_.push_period, [this] { push(); });
}

bool DashboardFeed::refresh() {
  source_.settle();
  bool plan_changed = false;
  const std::uint64_t signature = source_.plan_signature();
  if (!plan_message_ || signature != plan_signature_) {
    plan_signature_ = signature;
    plan_ = source_.plan_document();
    ++plan_version_;
    plan_message_ = std::make_shared<const std::string>(
        dump_json(json{{"type", "plan"}, {"plan_version", plan_version_}, {"plan", plan_}}));
    plan_changed = true;
  }
  if (!state_message_ || plan_changed || source_.state_changed()) {
    state_ = source_.state_document();
    state_["type"] = "state";
    state_["plan_version"] = plan_version_;
    state_message_ = std::make_shared<const std::string>(dump_json(state_));
  }
  return plan_changed;
}

void DashboardFeed::push() {
  if (refresh()) server_.broadcast(kPlanTopic, plan_message_);
  server_.broadcast(kStateTopic, state_message_);
}

void DashboardFeed::handle(const Request& request, HttpServer::Reply reply) {
  const std::string_view target(request.target().data(), request.target().size());
  const auto q = target.find('?');
  const std::string_view path = target.substr(0, q);
  const std::string_view query = q == std::string_view::npos ? "" : target.substr(q + 1);
  if (!clean_path(path)) return reply(error_response(http::status::bad_request, "bad path"));
  if (source_.route(path, query, request, reply)) return;

  if (path != "/" && path != "/index.html" && !path.starts_with("/assets/") &&
      path != "/api/state" && path != "/api/events")
    return reply(error_response(http::status::not_found, "no such route"));
  if (request.method() != http::verb::get) return reply(method_not_allowed("GET"));
  if (path == "/api/state") {
    refresh();
    json doc = state_;
    doc["plan"] = plan_;
    return reply(json_response(http::status::ok, doc));
  }
  if (path == "/api/events") {
    std::uint64_t since = 0;
    if (const auto text = query_value(query, "since")) {
      const auto [end, err] = std::from_chars(text->data(), text->data() + text->size(), since);
      if (text->empty() || err != std::errc{} || end != text->data() + text->size())
        return reply(
            error_response(http::status::bad_request, "since must be a sequence number >= 0"));
    }
    return reply(json_response(http::status::ok, source_.events_document(since)));
  }
  const EmbeddedFile* file = page_file(path);
  if (file == nullptr) return reply(error_response(http::status::not_found, "no such file"));
  reply(file_response(*file));
}

}  // namespace aerie::web
