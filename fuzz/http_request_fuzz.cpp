// What a browser or a script sends the dashboard (web/): the request bytes, in chunks as TCP
// delivers them, through Beast's parser under the server's limits (web/http_server.hpp,
// HttpLimits), then what the routes read from a whole request: the path check, the query, the
// bearer token, an arena body (POST /api/arena), a planning request (POST /api/plan) against
// the MBZIRC fleet and arena. Bad bytes are a parser error or an InputError /
// std::invalid_argument naming what is wrong, never another exception or a crash; chunking does
// not change what is parsed; a path that passes the check has no "..", "//", "\" or "%".
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "coverage/arena.hpp"
#include "fuzz/fuzz_check.hpp"
#include "groundstation/fleet_config.hpp"
#include "web/access_token.hpp"
#include "web/arena_setup.hpp"
#include "web/http_answers.hpp"
#include "web/http_server.hpp"

namespace {

namespace http = boost::beast::http;
using Parsed = std::optional<http::request<http::string_body>>;

Parsed parse(const std::vector<std::span<const std::uint8_t>>& pieces) {
  const aerie::web::HttpLimits limits;
  http::request_parser<http::string_body> parser;
  parser.header_limit(static_cast<std::uint32_t>(limits.header_bytes));
  parser.body_limit(limits.body_bytes);
  std::string pending;  // bytes come, the parser takes what it can, the rest waits
  for (const auto& p : pieces) {
    pending.append(reinterpret_cast<const char*>(p.data()), p.size());
    while (!pending.empty()) {
      boost::beast::error_code ec;
      const std::size_t used = parser.put(boost::asio::buffer(pending), ec);
      pending.erase(0, used);
      if (ec == http::error::need_more) break;
      if (ec) return std::nullopt;
      if (parser.is_done()) return parser.release();
      if (used == 0) break;
    }
  }
  return std::nullopt;  // the connection would wait for more
}

const aerie::FleetConfig& fleet() {
  static const aerie::FleetConfig f =
      aerie::load_fleet(AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml");
  return f;
}

const aerie::coverage::Arena& arena() {
  static const aerie::coverage::Arena a =
      aerie::coverage::load_arena(AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml");
  return a;
}

void route(const http::request<http::string_body>& req) {
  const std::string_view target(req.target().data(), req.target().size());
  const std::string_view path = target.substr(0, target.find('?'));
  const std::string_view query =
      target.find('?') == std::string_view::npos ? "" : target.substr(target.find('?') + 1);
  if (aerie::web::clean_path(path)) {
    AERIE_FUZZ_CHECK(path.find("..") == std::string_view::npos &&
                         path.find("//") == std::string_view::npos &&
                         path.find('\\') == std::string_view::npos &&
                         path.find('%') == std::string_view::npos && path.starts_with('/'),
                     "a clean path");
    (void)aerie::web::page_file(path);
  }
  (void)aerie::web::query_value(query, "since");
  const auto authorization = req[http::field::authorization];
  (void)aerie::web::bearer_matches({authorization.data(), authorization.size()},
                                   "0123456789abcdef");
  if (path == "/api/arena") {
    aerie::fuzz::expect_input_error_only("POST /api/arena", [&] {
      (void)aerie::web::parse_arena_body(req.body(), "POST /api/arena");
    });
  }
  if (path == "/api/plan") {
    const nlohmann::json body = nlohmann::json::parse(req.body(), nullptr, false);
    try {
      (void)aerie::web::parse_plan_request(body, arena(), fleet());
    } catch (const std::invalid_argument& e) {
      AERIE_FUZZ_CHECK(e.what()[0] != '\0', "a bad planning request says why");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  if (input.empty()) return 0;
  const Parsed chunked = parse(aerie::fuzz::chunks(input));
  const Parsed whole = parse({input.subspan(1)});
  AERIE_FUZZ_CHECK(chunked.has_value() == whole.has_value(), "parsing does not depend on chunks");
  if (!whole) return 0;
  AERIE_FUZZ_CHECK(chunked->target() == whole->target() && chunked->body() == whole->body(),
                   "the request parsed does not depend on the chunks");
  route(*whole);
  return 0;
}
