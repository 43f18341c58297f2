// What the live dashboard and the replay answer alike: JSON documents and errors, the page's
// files, the path check and the query string (web/README.md, "API" and "Security and limits").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "web/embedded_assets.hpp"
#include "web/http_server.hpp"

namespace aerie::web {

// Compact JSON; invalid UTF-8 in a string (a name from the bus) replaced, never thrown.
std::string dump_json(const nlohmann::json& j);

// `body` as application/json, Cache-Control: no-store.
Response json_response(boost::beast::http::status status, const nlohmann::json& body);
// {"error": text}.
Response error_response(boost::beast::http::status status, std::string text);
// 405 {"error": "use METHOD"} with Allow: METHOD.
Response method_not_allowed(std::string_view method);

// A path the dashboard may look up: absolute, printable ASCII, no "..", no "//", no backslash
// and no percent-escapes (nothing is decoded, so nothing can be smuggled past this).
bool clean_path(std::string_view path);

// The value of `key` in a query string "a=1&b=2"; nullopt when absent ("" for "key" or "key=").
std::optional<std::string_view> query_value(std::string_view query, std::string_view key);

// The page's file `path` ("/", "/index.html" or "/assets/NAME"); nullptr for any other path or
// an unknown name.
const EmbeddedFile* page_file(std::string_view path);
// An embedded file with its content type, Cache-Control: no-cache and nosniff.
Response file_response(const EmbeddedFile& file);

}  // namespace aerie::web
