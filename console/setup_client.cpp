#include "console/setup_client.hpp"

#include <fmt/format.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace aerie::console {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using nlohmann::json;

Eigen::Vector2d point_of(const json& p) { return {p.at(0).get<double>(), p.at(1).get<double>()}; }

Ring ring_of(const json& r) {
  Ring out;
  for (const json& p : r) out.push_back(point_of(p));
  return out;
}

std::string fixed(double x, int digits) { return fmt::format("{:.{}f}", x, digits); }

// One HTTP/1.1 exchange with the ground station: resolve, connect, write, read, all within the
// stream's time-out.
class Exchange : public std::enable_shared_from_this<Exchange> {
 public:
  using Done = std::function<void(int status, std::string body, std::string error)>;
  Exchange(asio::io_context& io, http::request<http::string_body> request, Duration timeout,
           Done done)
      : resolver_(io),
        stream_(io),
        request_(std::move(request)),
        timeout_(timeout),
        done_(std::move(done)) {}

  void run(const std::string& host, std::uint16_t port) {
    stream_.expires_after(timeout_);
    resolver_.async_resolve(
        host, std::to_string(port),
        [self = shared_from_this()](beast::error_code ec, tcp::resolver::results_type r) {
          if (ec) return self->fail("cannot resolve the ground station: " + ec.message());
          self->stream_.async_connect(r, [self](beast::error_code ec2, const tcp::endpoint&) {
            if (ec2) return self->fail("cannot connect to the ground station: " + ec2.message());
            http::async_write(self->stream_, self->request_,
                              [self](beast::error_code ec3, std::size_t) {
                                if (ec3) return self->fail("cannot send: " + ec3.message());
                                self->read();
                              });
          });
        });
  }

 private:
  void read() {
    http::async_read(stream_, buffer_, response_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->fail("no answer: " + ec.message());
                       beast::error_code ignored;
                       self->stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
                       self->done_(static_cast<int>(self->response_.result_int()),
                                   std::move(self->response_.body()), "");
                     });
  }
  void fail(const std::string& why) { done_(0, "", why); }

  tcp::resolver resolver_;
  beast::tcp_stream stream_;
  http::request<http::string_body> request_;
  Duration timeout_;
  Done done_;
  beast::flat_buffer buffer_;
  http::response<http::string_body> response_;
};

}  // namespace

GroundStationApi parse_api_url(std::string_view url) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("the ground station's API " + std::string(url) + ": " + why +
                                 " (expected http://HOST:PORT)");
  };
  constexpr std::string_view kScheme = "http://";
  if (url.substr(0, kScheme.size()) != kScheme) throw bad("not an http:// URL");
  std::string_view rest = url.substr(kScheme.size());
  if (const auto slash = rest.find('/'); slash != std::string_view::npos) {
    if (rest.substr(slash) != "/") throw bad("a path other than /");
    rest = rest.substr(0, slash);
  }
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos || colon == 0) throw bad("no HOST:PORT");
  GroundStationApi api;
  api.host = std::string(rest.substr(0, colon));
  if (api.host.front() == '[' && api.host.back() == ']')
    api.host = api.host.substr(1, api.host.size() - 2);
  const std::string_view port = rest.substr(colon + 1);
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || end != port.data() + port.size() || value < 1 || value > 65535)
    throw bad("the port must be a number 1..65535");
  api.port = static_cast<std::uint16_t>(value);
  return api;
}

std::string arena_request_body(const json& a) {
  json doc = {{"origin",
               {{"latitude", a.at("origin").at("latitude_deg")},
                {"longitude", a.at("origin").at("longitude_deg")},
                {"height", a.at("origin").at("height_m")}}},
              {"arena", {{"enu", a.at("boundary")}}}};
  if (!a.at("holes").empty()) {
    json holes = json::array();
    for (const json& h : a.at("holes")) holes.push_back({{"enu", h}});
    doc["arena"]["holes"] = std::move(holes);
  }
  if (!a.at("keepouts").empty()) {
    json keepouts = json::array();
    for (const json& k : a.at("keepouts"))
      keepouts.push_back({{"name", k.at("name")}, {"enu", k.at("ring")}});
    doc["keepouts"] = std::move(keepouts);
  }
  if (!a.at("dropbox").is_null()) doc["dropbox"] = {{"enu", a.at("dropbox")}};
  if (!a.at("launches").empty()) {
    json launches = json::array();
    for (const auto& [id, p] : a.at("launches").items())
      launches.push_back({{"agent", std::stoi(id)}, {"enu", p}});
    doc["launches"] = std::move(launches);
  }
  return doc.dump();
}

SetupArena setup_arena_of(const json& a) {
  SetupArena out;
  out.view.boundary = ring_of(a.at("boundary"));
  for (const json& h : a.at("holes")) out.view.holes.push_back(ring_of(h));
  for (const json& k : a.at("keepouts")) {
    out.view.keepouts.push_back(ring_of(k.at("ring")));
    out.keepout_names.push_back(k.at("name").get<std::string>());
  }
  if (!a.at("dropbox").is_null()) out.view.dropbox = point_of(a.at("dropbox"));
  for (const auto& [id, p] : a.at("launches").items()) out.launches[std::stoi(id)] = point_of(p);
  return out;
}

SetupPlan setup_plan_of(const json& p) {
  SetupPlan out;
  const json& f = p.at("figures");
  out.area_m2 = f.value("area_m2", 0.0);
  out.makespan_s = f.value("makespan_s", 0.0);
  out.imbalance = f.value("imbalance", 0.0);
  out.total_length_m = f.value("total_length_m", 0.0);
  out.planning_ms = f.value("planning_ms", 0.0);
  out.strategy = f.value("strategy", "");
  out.decomposition = f.value("decomposition", "");
  for (const json& w : f.value("warnings", json::array())) out.warnings.push_back(w);
  for (const json& m : p.at("missions")) {
    PlannedMission pm;
    pm.id = m.at("id").get<int>();
    pm.altitude_m = m.value("altitude_m", 0.0);
    pm.area_m2 = m.value("area_m2", 0.0);
    pm.length_m = m.value("length_m", 0.0);
    pm.time_s = m.value("time_s", 0.0);
    for (const json& r : m.at("regions")) pm.regions.push_back(ring_of(r));
    pm.path = ring_of(m.at("path"));
    pm.launch = point_of(m.at("launch"));
    out.missions.push_back(std::move(pm));
  }
  return out;
}

SetupClient::SetupClient(asio::io_context& io, GroundStationApi api, Duration timeout)
    : io_(io), api_(std::move(api)), timeout_(timeout) {}

SetupClient::~SetupClient() { *alive_ = false; }

bool SetupClient::start(const char* method, std::string target, std::string body,
                        std::string content_type, std::string what, Done done) {
  if (busy_) {
    answer_ = {Answer::State::kRefused, what + ": another request is in flight"};
    return false;
  }
  busy_ = true;
  answer_ = {Answer::State::kWaiting, what + ": asking the ground station…"};
  http::request<http::string_body> req(http::string_to_verb(method), target, 11);
  req.set(http::field::host, fmt::format("{}:{}", api_.host, api_.port));
  req.set(http::field::user_agent, "aerie-console");
  if (std::string_view(method) != "GET") {
    req.set(http::field::authorization, "Bearer " + api_.token);
    req.set(http::field::content_type, content_type);
    req.body() = std::move(body);
  }
  req.prepare_payload();
  auto exchange = std::make_shared<Exchange>(
      io_, std::move(req), timeout_,
      [this, alive = alive_, what, done = std::move(done)](int status, std::string text,
                                                           std::string error) {
        if (!*alive) return;
        busy_ = false;
        ++answers_;
        if (status == 0) return refuse(what, 0, json{{"error", error}});
        const json doc = json::parse(text, nullptr, false);
        if (doc.is_discarded())
          return refuse(what, status, json{{"error", "the answer is not JSON"}});
        if (status / 100 != 2) return refuse(what, status, doc);
        try {
          done(status, doc);
        } catch (const json::exception& e) {
          refuse(what, status, json{{"error", std::string("unexpected answer: ") + e.what()}});
        }
      });
  exchange->run(api_.host, api_.port);
  return true;
}

void SetupClient::refuse(const std::string& what, int status, const json& body) {
  const std::string error = body.is_object() && body.contains("error") && body["error"].is_string()
                                ? body["error"].get<std::string>()
                                : body.dump();
  answer_ = {Answer::State::kRefused, status == 0 ? fmt::format("{}: {}", what, error)
                                                  : fmt::format("{}: {} {}", what, status, error)};
}

void SetupClient::take_setup(const json& doc) {
  arena_doc_ = doc.at("arena");
  arena_ = setup_arena_of(arena_doc_);
  plan_.reset();
  if (!doc.at("plan").is_null()) plan_ = setup_plan_of(doc.at("plan"));
  const json& d = doc.at("defaults");
  PlanInputs in;
  in.mavs = d.at("mavs").get<int>();
  const json& altitudes = d.at("altitudes");
  in.altitude_m = altitudes.empty() ? 0.0 : altitudes.at(0).get<double>();
  in.altitude_step_m =
      altitudes.size() > 1 ? altitudes.at(1).get<double>() - altitudes.at(0).get<double>() : 1.0;
  in.fov_deg = d.at("fov_deg").get<double>();
  in.overlap = d.at("overlap").get<double>();
  defaults_ = in;
  fleet_ids_ = d.at("fleet_ids").get<std::vector<int>>();
}

void SetupClient::refresh(Then then) {
  start("GET", "/api/setup", "", "", "set-up", [this, then](int, const json& doc) {
    take_setup(doc);
    answer_ = {Answer::State::kAccepted, "set-up: read from the ground station"};
    if (then) then();
  });
}

void SetupClient::load_arena(std::string text, std::string what, Then then) {
  start("POST", "/api/arena", std::move(text), "application/yaml", what,
        [this, what, then](int, const json& doc) {
          take_setup(doc);
          answer_ = {Answer::State::kAccepted, what + ": arena set"};
          if (then) then();
        });
}

void SetupClient::load_arena_file(const std::filesystem::path& file, Then then) {
  const std::string what = file.filename().string();
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) {
    answer_ = {Answer::State::kRefused, fmt::format("{}: cannot read {}", what, file.string())};
    return;
  }
  load_arena(text.str(), what, std::move(then));
}

void SetupClient::move_corner(const Corner& c, const Eigen::Vector2d& enu) {
  if (!arena_) return;
  json* ring = nullptr;
  if (!c.keepout) {
    ring = &arena_doc_["boundary"];
  } else if (c.keepout_index < arena_doc_["keepouts"].size()) {
    ring = &arena_doc_["keepouts"][c.keepout_index]["ring"];
  }
  if (ring == nullptr || c.index >= ring->size()) return;
  // Centimetres, as the page sends them.
  (*ring)[c.index] = {std::round(enu.x() * 100) / 100, std::round(enu.y() * 100) / 100};
  arena_ = setup_arena_of(arena_doc_);
  plan_.reset();  // it was of the arena before the move
  start("POST", "/api/arena", arena_request_body(arena_doc_), "application/yaml", "corner moved",
        [this](int, const json& doc) {
          take_setup(doc);
          answer_ = {Answer::State::kAccepted, "corner moved: arena set"};
        });
}

void SetupClient::plan(const PlanInputs& in, Then then) {
  const json body = {{"mavs", in.mavs},
                     {"altitude_m", in.altitude_m},
                     {"altitude_step_m", in.altitude_step_m},
                     {"fov_deg", in.fov_deg},
                     {"overlap", in.overlap}};
  start("POST", "/api/plan", body.dump(), "application/json", "plan",
        [this, then](int, const json& doc) {
          plan_ = setup_plan_of(doc);
          answer_ = {Answer::State::kAccepted,
                     fmt::format("plan: makespan {} s among {} MAVs", fixed(plan_->makespan_s, 0),
                                 plan_->missions.size())};
          if (then) then();
        });
}

void SetupClient::send(Then then) {
  start("POST", "/api/missions", "{}", "application/json", "send",
        [this, then](int, const json& doc) {
          std::string sent;
          for (const json& m : doc.at("sent"))
            sent += fmt::format("{}{} to MAV {}", sent.empty() ? "" : ", ",
                                m.at("mission_id").get<std::int64_t>(), m.at("id").get<int>());
          plan_.reset();
          answer_ = {Answer::State::kAccepted, "send: missions " + sent};
          if (then) then();
        });
}

}  // namespace aerie::console
