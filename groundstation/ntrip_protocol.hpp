// NTRIP 1 and 2 on the wire, for the relay's client (rtcm_ntrip_transport.hpp), its caster
// (ntrip_caster.hpp) and the sourcetable listing (ntrip_sourcetable.hpp): the client's request,
// Basic authentication, and the reader of a caster's answer.
//
// A caster answers a client in one of three ways, and AnswerReader takes them all:
//   - NTRIP 1 stream:      "ICY 200 OK\r\n", then the raw stream (not HTTP: no header follows);
//   - NTRIP 1 sourcetable: "SOURCETABLE 200 OK\r\n", header fields, a blank line, the table
//                          (also what an NTRIP 1 caster answers for an unknown mount point);
//   - HTTP/1.x:            NTRIP 2 (or an error such as 401): status line, header, and a body
//                          sized by Content-Length, chunked (Transfer-Encoding: chunked), or
//                          running to the end of the connection.
// The HTTP forms are parsed by Boost.Beast; the ICY stream bypasses it.
#pragma once

#include <boost/beast/http/basic_parser.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace aerie::ntrip {

inline constexpr std::string_view kUserAgent = "NTRIP Aerie/1.0";

// "Basic " + base64("user:password"), the value of an Authorization header.
std::string basic_auth(std::string_view user, std::string_view password);

// The client's GET for `mount` ("" asks for the sourcetable) on a caster at host:port:
// version 1 is an HTTP/1.0 request, version 2 adds Host and "Ntrip-Version: Ntrip/2.0" on
// HTTP/1.1. An Authorization header when user is not empty. @pre version is 1 or 2.
std::string request(std::string_view host, std::uint16_t port, std::string_view mount,
                    std::string_view user, std::string_view password, int version);

// What the first part of an answer said.
struct AnswerHead {
  enum class Form { kIcy, kSourcetable, kHttp };
  Form form = Form::kHttp;
  int status = 200;          // the HTTP status; 200 for ICY and SOURCETABLE
  std::string reason;        // the reason phrase ("OK", "Unauthorized")
  std::string content_type;  // "gnss/data", "gnss/sourcetable", "text/plain"; may be empty
  bool chunked = false;      // Transfer-Encoding: chunked

  // A stream of corrections: ICY, or HTTP 200 whose content type is not a sourcetable.
  bool is_stream() const;
  // A sourcetable: the SOURCETABLE form, or HTTP 200 with Content-Type gnss/sourcetable.
  bool is_sourcetable() const;
};

// Reads one answer of a caster from its bytes, in chunks of any size: first the head, then the
// body (de-chunked) handed to `body` as it comes. Not thread-safe.
class AnswerReader {
 public:
  using BodyFn = std::function<void(std::span<const std::uint8_t>)>;
  explicit AnswerReader(BodyFn body);
  ~AnswerReader();
  AnswerReader(const AnswerReader&) = delete;
  AnswerReader& operator=(const AnswerReader&) = delete;

  // The next bytes of the answer. `body` is called from within, only once head() is set.
  // @throws std::runtime_error when the bytes are not an NTRIP or HTTP answer (the message
  //         quotes the start of what came, printable characters only).
  void feed(std::span<const std::uint8_t> bytes);
  // The connection ended: a body running to the end is complete.
  // @throws std::runtime_error when the head or a sized or chunked body was cut short.
  void finish();

  const std::optional<AnswerHead>& head() const { return head_; }
  // The whole body was read (its length, the last chunk, or finish()); ICY streams never end.
  bool done() const { return done_; }

 private:
  class Parser;
  void feed_parser();

  BodyFn body_;
  std::optional<AnswerHead> head_;
  AnswerHead head_scratch_;  // filled in by the parser until the head is complete
  bool first_line_ = true;
  bool raw_ = false;  // ICY: the bytes are the stream
  bool done_ = false;
  std::string pending_;  // bytes the parser has not taken yet
  std::unique_ptr<Parser> parser_;
};

// Printable ASCII of the first `max` bytes of `bytes` (others as '.'), for error messages.
std::string printable(std::string_view bytes, std::size_t max = 60);

}  // namespace aerie::ntrip
