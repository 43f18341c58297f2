#include "web/http_answers.hpp"

#include <boost/beast/http/field.hpp>

namespace aerie::web {

namespace http = boost::beast::http;
using nlohmann::json;

std::string dump_json(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

Response json_response(http::status status, const json& body) {
  Response res{status, 11};
  res.set(http::field::content_type, "application/json");
  res.set(http::field::cache_control, "no-store");
  res.body() = dump_json(body);
  return res;
}

Response error_response(http::status status, std::string text) {
  return json_response(status, json{{"error", std::move(text)}});
}

Response method_not_allowed(std::string_view method) {
  Response res = error_response(http::status::method_not_allowed, "use " + std::string(method));
  res.set(http::field::allow, std::string(method));
  return res;
}

bool clean_path(std::string_view path) {
  if (path.empty() || path.front() != '/') return false;
  for (const char c : path)
    if (c <= ' ' || c > '~' || c == '\\' || c == '%') return false;
  return path.find("..") == std::string_view::npos && path.find("//") == std::string_view::npos;
}

std::optional<std::string_view> query_value(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == key)
      return eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1);
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

const EmbeddedFile* page_file(std::string_view path) {
  if (path == "/" || path == "/index.html") return find_embedded_file("index.html");
  if (path.starts_with("/assets/")) return find_embedded_file(path.substr(8));
  return nullptr;
}

Response file_response(const EmbeddedFile& file) {
  Response res{http::status::ok, 11};
  res.set(http::field::content_type, std::string(content_type_of(file.name)));
  res.set(http::field::cache_control, "no-cache");
  res.set("X-Content-Type-Options", "nosniff");
  res.body() = std::string(file.bytes);
  return res;
}

}  // namespace aerie::web
