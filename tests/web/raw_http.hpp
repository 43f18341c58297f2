// A raw TCP client for the web tests: sends bytes exactly as given (malformed ones too) and reads
// what the server answers until it closes the connection, with a receive time-out so that a
// server that never answers fails the test instead of hanging it.
#pragma once

#include <cstdint>
#include <string>

namespace aerie::web::test {

struct RawAnswer {
  std::string bytes;    // everything received
  bool closed = false;  // the server closed the connection (EOF or reset)
  bool timed_out = false;
  int status() const;        // the status code of the first response line; 0 if none
  std::string body() const;  // after the first blank line
};

// Connects to 127.0.0.1:port, sends `request`, reads until the server closes (or `timeout_s`).
// `half_close`: then shuts down the sending side, so a request left unfinished meets the end of
// the stream at once instead of the server's idle time-out.
RawAnswer raw_exchange(std::uint16_t port, const std::string& request, double timeout_s = 5,
                       bool half_close = false);

// A well-formed request with "Connection: close".
std::string http_request(const std::string& method, const std::string& target,
                         const std::string& body = "", const std::string& extra_headers = "");

}  // namespace aerie::web::test
