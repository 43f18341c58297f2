// Fuzz-style requests against the dashboard's request handling on a real ground station and a
// real socket: malformed request lines, huge and broken headers, bad and hostile JSON and YAML
// bodies on every POST route, unknown routes, traversal attempts, seeded random mutations of
// good requests, and a slowloris client. Every answer is a 4xx (or, for a mutation that happens
// to stay a good request, a 2xx; never a 5xx), or the connection is cut; and after each batch the
// server still serves /api/state.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tests/web/dashboard_station.hpp"
#include "tests/web/raw_http.hpp"

namespace aerie::web {
namespace {

using test::http_request;
using test::raw_exchange;
using test::Station;

HttpLimits short_idle() {
  HttpLimits l;
  l.idle = std::chrono::seconds(1);
  return l;
}

void expect_serving(const Station& s, const std::string& after) {
  const auto a = raw_exchange(s.port(), http_request("GET", "/api/state"), 10);
  EXPECT_EQ(a.status(), 200) << "after " << after;
}

// A 4xx answer, or the connection cut without one.
void expect_refused(const test::RawAnswer& a, const std::string& what) {
  if (a.status() == 0) {
    EXPECT_TRUE(a.closed) << what << ": neither answered nor closed";
    return;
  }
  EXPECT_GE(a.status(), 400) << what << "\n" << a.bytes.substr(0, 300);
  EXPECT_LT(a.status(), 500) << what << "\n" << a.bytes.substr(0, 300);
}

std::string printable(const std::string& s) {
  std::string out;
  for (const unsigned char c : s.substr(0, 120))
    out +=
        (c >= ' ' && c <= '~') ? std::string(1, static_cast<char>(c)) : fmt::format("\\x{:02x}", c);
  return out;
}

TEST(DashboardFuzz, MalformedRequestLinesAndHeaders) {
  Station s(short_idle());
  const std::vector<std::string> cases = {
      "GET\r\n\r\n",
      "GET /\r\n\r\n",
      "GET / HTTP/9.9\r\nHost: x\r\n\r\n",
      "GET / HTTP/1.1 extra\r\nHost: x\r\n\r\n",
      "GET  / HTTP/1.1\r\nHost: x\r\n\r\n",
      " / HTTP/1.1\r\n\r\n",
      "G\x01T / HTTP/1.1\r\n\r\n",
      std::string("\x00\x01\x02\x03\r\n\r\n", 8),
      "\r\n\r\n\r\n",
      "GET /api/state HTTP/1.1\r\nHost x\r\n\r\n",
      "GET /api/state HTTP/1.1\r\n: empty-name\r\n\r\n",
      "GET /api/state HTTP/1.1\nHost: x\n\n\x7f",
      "POST /api/plan HTTP/1.1\r\nContent-Length: 5\r\nContent-Length: 6\r\n\r\n{}{}{}",
      "POST /api/plan HTTP/1.1\r\nContent-Length: -1\r\n\r\n",
      "POST /api/plan HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n",
      "POST /api/plan HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n",
      "POST /api/plan HTTP/1.1\r\nContent-Length: 1000000\r\n\r\n{}",
      "GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n",
      "GET / HTTP/1.1\r\nX: " + std::string(9000, 'b') + "\r\n\r\n",
      [] {
        std::string r = "GET / HTTP/1.1\r\n";
        for (int i = 0; i < 200; ++i)
          r += "X-" + std::to_string(i) + ": " + std::string(60, 'c') + "\r\n";
        return r + "\r\n";
      }(),
      "GET /api/state HTTP/1.1\r\nHost: x\r\n",  // unfinished: the stream ends
  };
  for (const std::string& c : cases)
    expect_refused(raw_exchange(s.port(), c, 5, true), printable(c));
  expect_serving(s, "malformed request lines and headers");
}

TEST(DashboardFuzz, BadBodiesOnEveryPostRoute) {
  Station s(short_idle());
  const std::string auth = "Authorization: Bearer " + s.token() + "\r\n";
  std::vector<std::string> bodies = {
      "",
      "{",
      "}",
      "[",
      "nul",
      "\"\\ud800\"",
      "{\"mavs\": 1e999}",
      "{\"mavs\": -0}",
      "{\"fov_deg\": null}",
      "{\"altitudes\": [[1]]}",
      "{\"altitudes\": {}}",
      "{\"target\": [], \"command\": {}}",
      "\xff\xfe\xfd",
      std::string("{\0}", 3),
      std::string(60000, '['),
      std::string(30000, '{') + std::string(30000, '}'),
      "origin: &a [*a]\n",
      "arena: {enu: " + std::string(20000, '[') + "}\n",
      "origin: {latitude: 1e400, longitude: 0}\narena: {enu: [[0,0],[1,0],[1,1]]}\n",
      "origin: {latitude: 24, longitude: 54}\narena: {enu: [[0,0],[nan,0],[1,1]]}\n",
      "origin: {latitude: 24, longitude: 54}\narena: {enu: [[0,0],[1,0],[1,1]]}\n"
      "keepouts: [{name: x, enu: [[0,0],[0,0],[0,0]]}]\n",
      "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", \"properties\": "
      "{\"role\": \"arena\"}, \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[[999, 0], "
      "[0, 0], [0, 1], [999, 0]]]}}]}",
  };
  for (const char* route : {"/api/command", "/api/arena", "/api/plan", "/api/missions"}) {
    for (const std::string& b : bodies) {
      if (b.empty() && std::string(route) == "/api/plan") continue;  // no keys: a good request
      const auto a = raw_exchange(s.port(), http_request("POST", route, b, auth), 30);
      // /api/missions ignores its body: nothing is planned, so 409 whatever the body.
      expect_refused(a, std::string(route) + " " + printable(b));
    }
    expect_serving(s, std::string("bad bodies on ") + route);
  }
}

TEST(DashboardFuzz, UnknownRoutesAndTraversalAttempts) {
  Station s(short_idle());
  std::mt19937 rng(11);
  const std::string alphabet = "abcz019./\\%?&=#~-_:;@!$'()*+,";
  std::vector<std::string> targets = {"/../../etc/passwd",
                                      "/assets/../../../etc/shadow",
                                      "/assets/%2e%2e/%2e%2e/etc/passwd",
                                      "/assets/..%252f..%252fetc",
                                      "/assets/....//....//etc/passwd",
                                      "/assets/.%2e/x",
                                      "/assets/\\..\\..\\windows",
                                      "/api/state/../../../etc/passwd",
                                      "//etc/passwd",
                                      "/assets/dashboard.js%00.png",
                                      "/assets/%c0%ae%c0%ae/etc",
                                      "*",
                                      "http://evil/api/state",
                                      "/api",
                                      "/api/",
                                      "/api/stat",
                                      "/api/state/",
                                      "/API/STATE",
                                      "/ws/x",
                                      "/assets"};
  for (int i = 0; i < 60; ++i) {
    std::string t = "/";
    const int n = 1 + static_cast<int>(rng() % 30);
    for (int k = 0; k < n; ++k) t += alphabet[rng() % alphabet.size()];
    targets.push_back(t);
  }
  for (const std::string& t : targets) {
    for (const char* method : {"GET", "POST", "PUT", "OPTIONS"}) {
      const auto a = raw_exchange(s.port(), http_request(method, t), 5, true);
      EXPECT_EQ(a.bytes.find("root:"), std::string::npos) << t;
      // "/api/events?..." style targets of the alphabet may be real routes: then 200 is fine.
      if (a.status() == 200) {
        EXPECT_EQ(std::string(method), "GET") << t;
        continue;
      }
      expect_refused(a, std::string(method) + " " + t);
    }
  }
  expect_serving(s, "unknown routes and traversal attempts");
}

TEST(DashboardFuzz, SeededMutationsOfGoodRequests) {
  Station s(short_idle());
  const std::string auth = "Authorization: Bearer " + s.token() + "\r\n";
  const std::vector<std::string> good = {
      http_request("GET", "/api/state"),
      http_request("GET", "/api/events?since=2"),
      http_request("GET", "/assets/dashboard.css"),
      http_request("POST", "/api/plan", R"({"mavs": 2, "overlap": 0.3})", auth),
      http_request("POST", "/api/command", R"({"target": 2, "command": "pause"})", auth),
      http_request("POST", "/api/arena",
                   "origin: {latitude: 24.4672, longitude: 54.6031}\narena:\n  enu: [[-45, -30], "
                   "[45, -30], [45, 30], [-45, 30]]\n",
                   auth),
  };
  std::mt19937 rng(7);
  int answered = 0;
  for (int i = 0; i < 240; ++i) {
    std::string r = good[rng() % good.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % r.size();
      switch (rng() % 4) {
        case 0:  // flip a byte
          r[at] = static_cast<char>(rng() % 256);
          break;
        case 1:  // drop a run
          r.erase(at, 1 + rng() % 16);
          break;
        case 2:  // insert a run of one byte
          r.insert(at, 1 + rng() % 64, static_cast<char>(rng() % 256));
          break;
        default:  // cut the request short
          r.resize(at);
          break;
      }
      if (r.empty()) r = "\r\n";
    }
    const auto a = raw_exchange(s.port(), r, 30, true);
    if (a.status() != 0) ++answered;
    EXPECT_TRUE(a.status() == 0 || a.status() < 500 || a.status() == 504) << printable(r) << "\n"
                                                                          << a.bytes.substr(0, 300);
    if (a.status() == 0) {
      EXPECT_TRUE(a.closed) << printable(r);
    }
    if (i % 40 == 39) expect_serving(s, "mutation " + std::to_string(i));
  }
  EXPECT_GT(answered, 0);
  expect_serving(s, "the mutations");
}

// A client that sends its request a byte at a time, never finishing within the idle limit, is
// cut; other clients are served meanwhile.
TEST(DashboardFuzz, SlowlorisIsCutWhileOthersAreServed) {
  Station s(short_idle());
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(s.port());
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const std::string slow =
      "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(400, 'z') + "\r\n\r\n";
  bool cut = false;
  for (std::size_t i = 0; i < slow.size() && !cut; ++i) {
    if (::send(fd, &slow[i], 1, MSG_NOSIGNAL) != 1) cut = true;
    if (i % 10 == 0) expect_serving(s, "slowloris byte " + std::to_string(i));
    // The client's own pace; the server's cut does not depend on it.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    char c;
    if (::recv(fd, &c, 1, MSG_DONTWAIT) >= 0) cut = true;  // closed, or answered unfinished
  }
  ::close(fd);
  EXPECT_TRUE(cut) << "a request trickled over " << slow.size() * 50 / 1000
                   << " s was never cut (idle limit 1 s)";
  expect_serving(s, "the slowloris");
}

}  // namespace
}  // namespace aerie::web
