// NTRIP on the wire: requests, Basic authentication and the three forms of a caster's answer,
// fed whole and byte by byte.
#include "groundstation/ntrip_protocol.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace aerie::ntrip {
namespace {

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

struct Read {
  std::string body;
  AnswerReader reader{[this](std::span<const std::uint8_t> b) {
    ASSERT_TRUE(reader.head().has_value()) << "body before the head";
    body.append(reinterpret_cast<const char*>(b.data()), b.size());
  }};
};

// Feeds `answer` in pieces of `step` bytes.
void feed(Read& r, const std::string& answer, std::size_t step) {
  for (std::size_t i = 0; i < answer.size(); i += step) {
    r.reader.feed(bytes_of(answer.substr(i, step)));
  }
}

TEST(NtripProtocol, BasicAuthIsBase64OfUserColonPassword) {
  EXPECT_EQ(basic_auth("Aladdin", "open sesame"), "Basic QWxhZGRpbjpvcGVuIHNlc2FtZQ==");
  EXPECT_EQ(basic_auth("u", ""), "Basic dTo=");
}

TEST(NtripProtocol, RequestsOfBothVersions) {
  EXPECT_EQ(request("10.0.0.1", 2101, "BASE", "", "", 1),
            "GET /BASE HTTP/1.0\r\nUser-Agent: NTRIP Aerie/1.0\r\n\r\n");
  const std::string v2 = request("caster.example", 2101, "BASE", "Aladdin", "open sesame", 2);
  EXPECT_EQ(v2,
            "GET /BASE HTTP/1.1\r\nHost: caster.example:2101\r\nNtrip-Version: Ntrip/2.0\r\n"
            "User-Agent: NTRIP Aerie/1.0\r\nAuthorization: Basic QWxhZGRpbjpvcGVuIHNlc2FtZQ==\r\n"
            "Connection: close\r\n\r\n");
  EXPECT_NE(request("::1", 2101, "", "", "", 2).find("Host: [::1]:2101\r\n"), std::string::npos);
}

TEST(NtripProtocol, IcyAnswerIsTheRawStream) {
  std::string stream("\xD3\x00\x13\x3E\xD0\x00\x03", 7);
  stream += std::string("\r\n\0\xff", 4);
  for (std::size_t step : {1u, 3u, 1000u}) {
    Read r;
    feed(r, "ICY 200 OK\r\n" + stream, step);
    ASSERT_TRUE(r.reader.head());
    EXPECT_EQ(r.reader.head()->form, AnswerHead::Form::kIcy);
    EXPECT_TRUE(r.reader.head()->is_stream());
    EXPECT_EQ(r.body, stream) << "step " << step;
    EXPECT_FALSE(r.reader.done());
  }
}

TEST(NtripProtocol, ChunkedHttpAnswerIsDechunked) {
  const std::string head =
      "HTTP/1.1 200 OK\r\nNtrip-Version: Ntrip/2.0\r\nContent-Type: gnss/data\r\n"
      "Transfer-Encoding: chunked\r\n\r\n";
  const std::string a(300, '\xD3'), b = "second\r\nchunk";
  const std::string chunks = "12C\r\n" + a + "\r\nd\r\n" + b + "\r\n";
  for (std::size_t step : {1u, 7u, 5000u}) {
    Read r;
    feed(r, head + chunks, step);
    ASSERT_TRUE(r.reader.head());
    EXPECT_EQ(r.reader.head()->form, AnswerHead::Form::kHttp);
    EXPECT_TRUE(r.reader.head()->chunked);
    EXPECT_TRUE(r.reader.head()->is_stream());
    EXPECT_EQ(r.body, a + b) << "step " << step;
    feed(r, "0\r\n\r\n", 1);
    EXPECT_TRUE(r.reader.done());
  }
}

TEST(NtripProtocol, SourcetableAnswersOfBothVersions) {
  const std::string table =
      "STR;BASE;x;RTCM 3;;2;GPS;;;1.0;2.0;0;0;x;none;N;N;0;\r\nENDSOURCETABLE\r\n";
  Read v1;
  feed(v1,
       "SOURCETABLE 200 OK\r\nServer: x\r\nContent-Type: text/plain\r\nContent-Length: " +
           std::to_string(table.size()) + "\r\n\r\n" + table,
       5);
  ASSERT_TRUE(v1.reader.head());
  EXPECT_EQ(v1.reader.head()->form, AnswerHead::Form::kSourcetable);
  EXPECT_TRUE(v1.reader.head()->is_sourcetable());
  EXPECT_FALSE(v1.reader.head()->is_stream());
  EXPECT_TRUE(v1.reader.done());
  EXPECT_EQ(v1.body, table);

  Read v2;  // no length: the body runs to the end of the connection
  feed(v2, "HTTP/1.1 200 OK\r\nContent-Type: gnss/sourcetable\r\nConnection: close\r\n\r\n" + table,
       1000);
  EXPECT_FALSE(v2.reader.done());
  v2.reader.finish();
  EXPECT_TRUE(v2.reader.done());
  EXPECT_TRUE(v2.reader.head()->is_sourcetable());
  EXPECT_EQ(v2.body, table);
}

TEST(NtripProtocol, ErrorStatusIsReportedNotStreamed) {
  Read r;
  feed(r, "HTTP/1.1 401 Unauthorized\r\nContent-Length: 4\r\n\r\nnope", 2);
  ASSERT_TRUE(r.reader.head());
  EXPECT_EQ(r.reader.head()->status, 401);
  EXPECT_EQ(r.reader.head()->reason, "Unauthorized");
  EXPECT_FALSE(r.reader.head()->is_stream());
  EXPECT_FALSE(r.reader.head()->is_sourcetable());
}

TEST(NtripProtocol, WhatIsNotAnAnswerIsRefusedQuotingIt) {
  Read r;
  try {
    feed(r, "\xD3\x01\x13garbage\r\n", 100);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an NTRIP answer: '...garbage'"), std::string::npos)
        << e.what();
  }
  Read endless;
  EXPECT_THROW(feed(endless, std::string(2000, 'x'), 100), std::runtime_error);
  Read cut;
  feed(cut, "HTTP/1.1 200 OK\r\nContent-Length: 10\r\n\r\nabc", 100);
  EXPECT_THROW(cut.reader.finish(), std::runtime_error);
  Read silent;
  EXPECT_THROW(silent.reader.finish(), std::runtime_error);
}

}  // namespace
}  // namespace aerie::ntrip
