// The recorder end to end on real LCM over UDP multicast (in a private network namespace, see
// udpm_main.cpp): it records Aerie traffic of every message type; the exported flight is an LCM
// log that the stock lcm-logplayer replays into an Aerie subscriber byte for byte; `aerie log
// replay` puts the same bytes back on the bus with the original timing scaled.
#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "groundstation/flight_log.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/protocol/sample_messages.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;
using Sent = std::vector<std::pair<std::string, Bytes>>;
namespace fs = std::filesystem;

template <class... Ts>
Sent every_type(std::tuple<Ts...>*, test::Rng& rng) {
  Sent out;
  for (int i = 0; i < 4; ++i) {
    ((out.emplace_back(std::string("AERIE_TEST_") + Ts::getTypeName(),
                       encode(test::sample<Ts>(rng)))),
     ...);
  }
  return out;
}

// Runs `ex` until `done()` or `timeout` of wall time.
bool run_until(RealtimeExecutor& ex, const std::function<bool()>& done, Duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done() && std::chrono::steady_clock::now() < deadline) ex.run_for(10ms);
  return done();
}

// Subscribes to AERIE_TEST_.* and keeps what arrives, in order.
struct Sink {
  Sink(LcmBus& bus)
      : sub(bus.subscribe("AERIE_TEST_.*", [this](const BusMessage& m) {
          got.emplace_back(std::string(m.channel), Bytes(m.data.begin(), m.data.end()));
        })) {}
  Sent got;
  Subscription sub;
};

class RecorderUdpmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
    dir = fs::temp_directory_path() / ("aerie_recorder_udpm_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    db = dir / "telemetry.db";
  }
  void TearDown() override {
    if (!dir.empty()) fs::remove_all(dir);
  }
  fs::path dir;
  fs::path db;
  const std::string url = test::udpm_url(7640);
};

TEST_F(RecorderUdpmTest, RecordsExportsAndReplaysEveryMessageByteForByte) {
  test::Rng rng(5);
  const Sent sent = every_type(static_cast<aerie_msgs::AllTypes*>(nullptr), rng);

  // 1. Record from a publisher on another LCM instance, paced one message per millisecond.
  {
    RealtimeExecutor ex;
    LcmBus rx(url);
    rx.attach(ex);
    LcmBus tx(url);
    RecorderOptions o;
    o.database = db;
    o.pattern = "AERIE_TEST_.*";
    o.flight_name = "udpm";
    Recorder rec(rx, ex, o);
    std::size_t next = 0;
    TimerHandle pace = ex.every(1ms, [&] {
      if (next < sent.size()) tx.publish(sent[next].first, sent[next].second), ++next;
    });
    ASSERT_TRUE(run_until(
        ex, [&] { return rec.stats().messages >= sent.size(); }, 20s))
        << rec.stats().messages << " of " << sent.size();
    ex.run_for(100ms);
    EXPECT_EQ(rec.stats().messages, sent.size());
  }
  const TelemetryDb log = open_log(db);
  ASSERT_EQ(list_flights(log).at(0).messages, sent.size());

  // 2. Export, and let the stock lcm-logplayer replay the file into an Aerie subscriber.
  const fs::path lcmlog = dir / "flight1.lcmlog";
  ASSERT_EQ(export_lcm_log(log, 1, lcmlog), sent.size());
  ASSERT_TRUE(fs::exists(LCM_LOGPLAYER)) << "lcm-logplayer not found: " << LCM_LOGPLAYER;
  {
    LcmBus bus(url);
    Sink sink(bus);
    ChildProcess player({LCM_LOGPLAYER, "--lcm-url=" + url, lcmlog.string()});
    std::optional<ExitStatus> rc;
    while (!(rc = player.wait_for(1ms))) bus.handle(20ms);
    bus.handle(300ms);
    EXPECT_EQ(rc, 0);
    EXPECT_EQ(sink.got, sent) << "lcm-logplayer delivered " << sink.got.size() << " of "
                              << sent.size();
  }

  // 3. `aerie log replay` at 4x: every message, byte for byte, spaced by a quarter of the time.
  {
    std::int64_t first = 0, last = 0;
    {
      const FlightSummary s = summarize(log, 1);
      first = s.first_utime;
      last = s.last_utime;
    }
    const double span_s = static_cast<double>(last - first) * 1e-6;
    LcmBus bus(url);
    Sink sink(bus);
    const auto t0 = std::chrono::steady_clock::now();
    ChildProcess replay({std::string(AERIE_BIN_DIR) + "/aerie", "log", "replay", db.string(),
                         "--flight", "1", "--bus", url, "--speed", "4"});
    std::optional<ExitStatus> rc;
    while (!(rc = replay.wait_for(1ms))) bus.handle(5ms);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bus.handle(300ms);
    EXPECT_EQ(rc, 0);
    EXPECT_EQ(sink.got, sent) << "aerie log replay delivered " << sink.got.size() << " of "
                              << sent.size();
    // Never faster than asked. (How close to a quarter is the lockstep replay test's business:
    // here `took` includes starting a process, seconds on a busy machine.)
    EXPECT_GT(took, span_s / 4 * 0.9) << "recorded span " << span_s << " s";
  }
}

}  // namespace
}  // namespace aerie
