#include "groundstation/ntrip_protocol.hpp"

#include <openssl/evp.h>

#include <boost/asio/buffer.hpp>
#include <boost/beast/http/error.hpp>
#include <limits>
#include <stdexcept>
#include <vector>

namespace aerie::ntrip {
namespace http = boost::beast::http;
using boost::system::error_code;

std::string basic_auth(std::string_view user, std::string_view password) {
  std::string plain(user);
  plain += ':';
  plain += password;
  std::vector<unsigned char> out(4 * ((plain.size() + 2) / 3) + 1);
  const int n = EVP_EncodeBlock(out.data(), reinterpret_cast<const unsigned char*>(plain.data()),
                                static_cast<int>(plain.size()));
  return "Basic " +
         std::string(reinterpret_cast<const char*>(out.data()), static_cast<std::size_t>(n));
}

std::string request(std::string_view host, std::uint16_t port, std::string_view mount,
                    std::string_view user, std::string_view password, int version) {
  std::string r = "GET /";
  r += mount;
  r += version == 1 ? " HTTP/1.0\r\n" : " HTTP/1.1\r\n";
  if (version != 1) {
    const bool v6 = host.find(':') != std::string_view::npos;
    r += "Host: ";
    if (v6) r += '[';
    r += host;
    if (v6) r += ']';
    r += ':';
    r += std::to_string(port);
    r += "\r\nNtrip-Version: Ntrip/2.0\r\n";
  }
  r += "User-Agent: ";
  r += kUserAgent;
  r += "\r\n";
  if (!user.empty()) {
    r += "Authorization: ";
    r += basic_auth(user, password);
    r += "\r\n";
  }
  if (version != 1) r += "Connection: close\r\n";
  r += "\r\n";
  return r;
}

bool AnswerHead::is_stream() const {
  if (form == Form::kIcy) return true;
  return form == Form::kHttp && status == 200 && content_type != "gnss/sourcetable";
}

bool AnswerHead::is_sourcetable() const {
  return form == Form::kSourcetable ||
         (form == Form::kHttp && status == 200 && content_type == "gnss/sourcetable");
}

std::string printable(std::string_view bytes, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < bytes.size() && i < max; ++i) {
    const char c = bytes[i];
    out += (c >= 0x20 && c < 0x7f) ? c : '.';
  }
  if (bytes.size() > max) out += "...";
  return out;
}

// Beast's parser with the head recorded and the body passed on as it comes.
class AnswerReader::Parser : public http::basic_parser<false> {
 public:
  explicit Parser(AnswerReader& reader) : reader_(reader), head_(reader.head_scratch_) {
    eager(true);
    // No limit (Beast 1.74 compares a sized body against an unset limit as exceeding it).
    body_limit(std::numeric_limits<std::uint64_t>::max());
  }

 private:
  void on_request_impl(http::verb, boost::beast::string_view, boost::beast::string_view, int,
                       error_code&) override {}
  void on_response_impl(int code, boost::beast::string_view reason, int, error_code&) override {
    head_.status = code;
    head_.reason = std::string(reason);
  }
  void on_field_impl(http::field name, boost::beast::string_view, boost::beast::string_view value,
                     error_code&) override {
    if (name == http::field::content_type) {
      std::string v(value);
      if (const auto semi = v.find(';'); semi != std::string::npos) v.resize(semi);
      while (!v.empty() && v.back() == ' ') v.pop_back();
      head_.content_type = v;
    }
  }
  void on_header_impl(error_code&) override {
    head_.chunked = chunked();
    reader_.head_ = head_;
  }
  void on_body_init_impl(const boost::optional<std::uint64_t>&, error_code&) override {}
  std::size_t on_body_impl(boost::beast::string_view body, error_code&) override {
    pass(body);
    return body.size();
  }
  void on_chunk_header_impl(std::uint64_t, boost::beast::string_view, error_code&) override {}
  std::size_t on_chunk_body_impl(std::uint64_t, boost::beast::string_view body,
                                 error_code&) override {
    pass(body);
    return body.size();
  }
  void on_finish_impl(error_code&) override {}

  void pass(boost::beast::string_view body) {
    if (body.empty()) return;
    reader_.body_(std::span(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()));
  }

  AnswerReader& reader_;
  AnswerHead& head_;
};

AnswerReader::AnswerReader(BodyFn body) : body_(std::move(body)) {}
AnswerReader::~AnswerReader() = default;

void AnswerReader::feed(std::span<const std::uint8_t> bytes) {
  if (done_ || bytes.empty()) return;
  if (raw_) {
    body_(bytes);
    return;
  }
  pending_.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (first_line_) {
    const auto eol = pending_.find("\r\n");
    if (eol == std::string::npos) {
      if (pending_.size() > 1024) {
        throw std::runtime_error("no NTRIP answer (no status line in the first 1 kB: '" +
                                 printable(pending_) + "')");
      }
      return;
    }
    first_line_ = false;
    const std::string line = pending_.substr(0, eol);
    head_scratch_ = {};
    if (line.rfind("ICY 200", 0) == 0) {
      AnswerHead h;
      h.form = AnswerHead::Form::kIcy;
      h.reason = "OK";
      head_ = h;
      raw_ = true;
      std::string rest = pending_.substr(eol + 2);
      pending_.clear();
      if (!rest.empty()) {
        body_(std::span(reinterpret_cast<const std::uint8_t*>(rest.data()), rest.size()));
      }
      return;
    }
    if (line.rfind("SOURCETABLE 200", 0) == 0) {
      head_scratch_.form = AnswerHead::Form::kSourcetable;
      pending_ = "HTTP/1.0 200 OK\r\n" + pending_.substr(eol + 2);
    } else if (line.rfind("HTTP/1.", 0) == 0) {
      head_scratch_.form = AnswerHead::Form::kHttp;
    } else {
      throw std::runtime_error("not an NTRIP answer: '" + printable(line) + "'");
    }
    parser_ = std::make_unique<Parser>(*this);
  }
  feed_parser();
}

void AnswerReader::feed_parser() {
  while (!pending_.empty() && !done_) {
    error_code ec;
    const std::size_t n = parser_->put(boost::asio::buffer(pending_), ec);
    pending_.erase(0, n);
    if (ec == http::error::need_more) break;
    if (ec) {
      throw std::runtime_error("bad answer from the caster: " + ec.message() + " ('" +
                               printable(pending_) + "')");
    }
    if (parser_->is_done()) done_ = true;
    if (n == 0) break;
  }
}

void AnswerReader::finish() {
  if (done_ || raw_) return;
  if (!parser_) throw std::runtime_error("the caster closed the connection before answering");
  error_code ec;
  parser_->put_eof(ec);
  if (ec) {
    throw std::runtime_error(std::string(head_ ? "the caster's answer was cut short: "
                                               : "the caster closed during its answer's head: ") +
                             ec.message());
  }
  done_ = true;
}

}  // namespace aerie::ntrip
