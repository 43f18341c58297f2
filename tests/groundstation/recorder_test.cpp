// The telemetry recorder on the real bus (InProcessBus on the lockstep executor) and a real
// SQLite file in a temporary directory; the crash test kills a real writer process with SIGKILL.
#include "groundstation/recorder.hpp"

#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/sim_clock_t.hpp"
#include "groundstation/flight_log.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/sim_clock_executor.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;
namespace fs = std::filesystem;

const Time kStart = from_utime(1'700'000'000'000'000);

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("aerie_recorder_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    db_path = dir / "telemetry.db";
  }
  void TearDown() override { fs::remove_all(dir); }

  RecorderOptions options() const {
    RecorderOptions o;
    o.database = db_path;
    o.batch_rows = 100;
    o.batch_period = 50ms;
    return o;
  }

  fs::path dir;
  fs::path db_path;
  LockstepExecutor ex{kStart};
  InProcessBus bus{ex};
};

// Rows of one query, every column as text ("NULL" for null), for compact comparisons.
std::vector<std::vector<std::string>> rows(const fs::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<std::vector<std::string>> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<std::string> r;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      const auto* t = sqlite3_column_text(s, c);
      r.push_back(t != nullptr ? reinterpret_cast<const char*>(t) : "NULL");
    }
    out.push_back(std::move(r));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

std::int64_t count(const fs::path& file, const std::string& sql) {
  const auto r = rows(file, sql);
  return r.empty() ? -1 : std::stoll(r[0][0]);
}

Bytes file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}

TEST(RecorderHeader, ParsedFromKnownTypesOnly) {
  aerie_msgs::heartbeat_t hb{};
  hb.header.utime = 1234567890123;
  hb.header.sender = 7;
  hb.header.seq = 0x0102030405060708;
  const Bytes b = encode(hb);
  const auto h = parse_header(b);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->utime, 1234567890123);
  EXPECT_EQ(h->sender, 7);
  EXPECT_EQ(h->seq, 0x0102030405060708);
  EXPECT_EQ(lcm_fingerprint(b), static_cast<std::uint64_t>(aerie_msgs::heartbeat_t::getHash()));
  // A nested type (no header of its own), foreign bytes, and too few bytes: no header.
  EXPECT_FALSE(parse_header(encode(aerie_msgs::header_t{})).has_value());
  Bytes foreign(64, 0xab);
  EXPECT_FALSE(parse_header(foreign).has_value());
  EXPECT_FALSE(parse_header(std::span(b).first(27)).has_value());
  EXPECT_FALSE(lcm_fingerprint(std::span(b).first(7)).has_value());
}

TEST_F(RecorderTest, RecordsEveryMatchingMessageWithItsHeaderFingerprintAndBytes) {
  std::vector<Bytes> sent;
  {
    Recorder rec(bus, ex, options());
    EXPECT_EQ(rec.db().journal_mode(), "wal");
    EXPECT_EQ(rec.db().synchronous(), 1);
    EXPECT_EQ(rec.db().user_version(), TelemetryDb::kSchemaVersion);
    Publisher<aerie_msgs::heartbeat_t> hb(bus, ex, "AERIE_HEARTBEAT", 3);
    Publisher<aerie_msgs::odometry_t> odo(bus, ex, "AERIE_ODOMETRY", 4);
    for (int i = 0; i < 5; ++i) {
      aerie_msgs::heartbeat_t h{};
      h.uptime = i;
      hb.publish(h);
      sent.push_back(encode(h));
      aerie_msgs::odometry_t o{};
      o.agent_id = 4;
      odo.publish(o);
      sent.push_back(encode(o));
      ex.run_for(10ms);
    }
    const Bytes foreign{1, 2, 3};
    bus.publish("AERIE_FOREIGN", foreign);
    sent.push_back(foreign);
    bus.publish("OTHER_CHANNEL", foreign);  // not matched by AERIE_.*
    ex.run_for(1ms);
    EXPECT_EQ(rec.stats().messages, 11u);
  }
  const auto r = rows(db_path,
                      "SELECT flight, recv_utime, channel, utime, sender, seq, fingerprint, "
                      "hex(data) FROM messages ORDER BY id");
  ASSERT_EQ(r.size(), 11u);
  for (int i = 0; i < 5; ++i) {
    const auto& h = r[2 * i];
    const std::string t = std::to_string(to_utime(kStart) + i * 10'000);
    EXPECT_EQ(h,
              (std::vector<std::string>{"1", t, "AERIE_HEARTBEAT", t, "3", std::to_string(i + 1),
                                        std::to_string(aerie_msgs::heartbeat_t::getHash()), h[7]}));
    EXPECT_EQ(r[2 * i + 1][2], "AERIE_ODOMETRY");
    EXPECT_EQ(r[2 * i + 1][4], "4");
  }
  EXPECT_EQ(r[10], (std::vector<std::string>{"1", r[10][1], "AERIE_FOREIGN", "NULL", "NULL", "NULL",
                                             "NULL", "010203"}));
  // Raw bytes are stored exactly.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT data FROM messages ORDER BY id", -1, &s, nullptr);
  for (const Bytes& b : sent) {
    ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
    const auto* d = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 0));
    EXPECT_EQ(Bytes(d, d + sqlite3_column_bytes(s, 0)), b);
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  // Indexes for time and MAV.
  EXPECT_EQ(count(db_path,
                  "SELECT count(*) FROM sqlite_master WHERE type = 'index' AND name IN "
                  "('messages_time', 'messages_sender', 'events_time', 'events_agent')"),
            4);
}

TEST_F(RecorderTest, CommitsEveryNRowsAndOnTheTimer) {
  Recorder rec(bus, ex, options());  // 100 rows or 50 ms
  std::vector<std::uint64_t> reported;
  rec.on_commit = [&](const RecorderStats& s) { reported.push_back(s.committed_messages); };
  const Bytes b(40, 7);
  for (int i = 0; i < 250; ++i) bus.publish("AERIE_X", b);
  ex.run_for(1ms);
  EXPECT_EQ(rec.stats().messages, 250u);
  EXPECT_EQ(rec.stats().committed_messages, 200u);
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM messages"), 200);  // another connection
  ex.run_for(50ms);                                                 // the timer commits the rest
  EXPECT_EQ(rec.stats().committed_messages, 250u);
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM messages"), 250);
  EXPECT_EQ(reported, (std::vector<std::uint64_t>{100, 200, 250}));
  ex.run_for(500ms);  // nothing new: no empty commits
  EXPECT_EQ(rec.stats().commits, 3u);
}

TEST_F(RecorderTest, FlightsEventsAndSummary) {
  {
    RecorderOptions o = options();
    o.flight_name = "morning";
    o.notes = "wind 4 m/s";
    Recorder rec(bus, ex, o);
    Publisher<aerie_msgs::heartbeat_t> hb(bus, ex, "AERIE_HEARTBEAT", 2);
    for (int i = 0; i < 11; ++i) {
      aerie_msgs::heartbeat_t h{};
      hb.publish(h);
      ex.run_for(100ms);
    }
    rec.record_event(2, "link_lost", "no heartbeat from MAV 2 for 3 s");
    ex.run_for(1s);
  }
  ex.run_for(10s);
  {
    Recorder rec(bus, ex, options());
    EXPECT_EQ(rec.flight_id(), 2);
    Publisher<aerie_msgs::odometry_t> odo(bus, ex, "AERIE_ODOMETRY", 5);
    aerie_msgs::odometry_t o{};
    odo.publish(o);
    ex.run_for(1ms);
  }
  const TelemetryDb db = open_log(db_path);
  const auto flights = list_flights(db);
  ASSERT_EQ(flights.size(), 2u);
  EXPECT_EQ(flights[0].name, "morning");
  EXPECT_EQ(flights[0].notes, "wind 4 m/s");
  EXPECT_EQ(flights[0].start_utime, to_utime(kStart));
  EXPECT_EQ(flights[0].end_utime, to_utime(kStart + 2100ms));
  EXPECT_EQ(flights[0].messages, 11u);
  EXPECT_EQ(flights[0].events, 1u);
  EXPECT_EQ(flights[1].messages, 1u);

  const FlightSummary s = summarize(db, 1);
  ASSERT_EQ(s.channels.size(), 1u);
  EXPECT_EQ(s.channels[0].name, "AERIE_HEARTBEAT");
  EXPECT_EQ(s.channels[0].messages, 11u);
  EXPECT_NEAR(s.channels[0].rate_hz(), 10.0, 1e-9);
  ASSERT_EQ(s.senders.size(), 1u);
  EXPECT_EQ(s.senders[0].name, "2");
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].kind, "link_lost");
  EXPECT_EQ(s.events[0].agent, 2);
  EXPECT_EQ(s.last_utime - s.first_utime, 1'000'000);
  const FlightSummary all = summarize(db, std::nullopt);
  EXPECT_EQ(all.messages, 12u);
  EXPECT_EQ(all.senders.size(), 2u);
  EXPECT_NE(error_of([&] { summarize(db, 42); }).find("no flight 42"), std::string::npos);
}

// A ground station on the simulator's clock (aerie-gs --sim-clock) records from its start, before
// the simulator's first clock message: every row gets the wall clock's time (here a second
// lockstep clock far from the simulated one), and its simulated time beside it once that is known.
TEST_F(RecorderTest, EveryRowIsOnOneTimeBaseWithTheSimulatedTimeBesideIt) {
  constexpr std::int32_t kSim = aerie_msgs::header_t::SIMULATOR;
  const Time sim_start = kStart + 3h;
  SimClockExecutor sim(ex, bus, simulation_roster({1}));
  const Signer sim_signer(kSim, simulation_key(kSim));
  Publisher<aerie_msgs::sim_clock_t> clock(bus, ex, "AERIE_SIM_CLOCK", kSim, &sim_signer);
  Publisher<aerie_msgs::heartbeat_t> hb(bus, ex, "AERIE_HEARTBEAT", 1);
  aerie_msgs::heartbeat_t beat{};
  {
    RecorderOptions o = options();
    o.stamp_clock = &ex;
    o.sim_time = [&sim]() -> std::optional<Time> {
      if (!sim.synced()) return std::nullopt;
      return sim.now();
    };
    Recorder rec(bus, sim, o);
    ex.run_for(1s);
    hb.publish(beat);  // before the simulated clock
    rec.record_event(0, "gs_started", "before the simulated clock");
    ex.run_for(1s);
    for (int i = 0; i < 5; ++i) {
      aerie_msgs::sim_clock_t c{};
      c.sim_utime = to_utime(sim_start + i * 100ms);
      c.rate = 5;
      clock.publish_at(c, sim_start + i * 100ms);
      ex.run_for(20ms);
      hb.publish(beat);
      ex.run_for(20ms);
    }
    rec.record_event(0, "mission_sent", "on the simulated clock");
    ex.run_for(1s);
  }
  const TelemetryDb db = open_log(db_path);
  const FlightInfo f = flight(db, 1);
  EXPECT_EQ(f.start_utime, to_utime(kStart));
  ASSERT_TRUE(f.end_utime.has_value());
  const auto in_flight = [&](const std::string& t) {
    return std::stoll(t) >= f.start_utime && std::stoll(t) <= *f.end_utime;
  };
  const auto messages = rows(db_path,
                             "SELECT recv_utime, sim_utime, channel FROM messages "
                             "WHERE channel = 'AERIE_HEARTBEAT' ORDER BY id");
  ASSERT_EQ(messages.size(), 6u);
  EXPECT_EQ(messages[0][1], "NULL");  // no simulated time yet
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_TRUE(in_flight(messages[i][0])) << i << ": " << messages[i][0];
    if (i > 0) {
      EXPECT_EQ(messages[i][1], std::to_string(to_utime(sim_start + (i - 1) * 100ms))) << i;
    }
  }
  const auto events = rows(db_path, "SELECT utime, sim_utime FROM events ORDER BY id");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(in_flight(events[0][0]) && in_flight(events[1][0]));
  EXPECT_EQ(events[0][1], "NULL");
  EXPECT_EQ(events[1][1], std::to_string(to_utime(sim_start + 400ms)));
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM messages WHERE recv_utime < " +
                               std::to_string(f.start_utime) + " OR recv_utime > " +
                               std::to_string(*f.end_utime)),
            0);
  const FlightSummary s = summarize(db, 1);
  EXPECT_LE(s.last_utime - s.first_utime, *f.end_utime - f.start_utime);
  ASSERT_TRUE(s.first_sim_utime.has_value());
  EXPECT_EQ(*s.last_sim_utime - *s.first_sim_utime, 400'000);
}

TEST_F(RecorderTest, BadFilesAreRefusedWithOneClearErrorAndLeftAlone) {
  // Unwritable path.
  RecorderOptions o = options();
  o.database = "/no/such/dir/telemetry.db";
  std::string e = error_of([&] { Recorder r(bus, ex, o); });
  EXPECT_NE(e.find("/no/such/dir/telemetry.db"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;

  // A corrupt file: refused, and not one byte of it changed.
  o.database = dir / "corrupt.db";
  {
    std::ofstream out(o.database, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>(i * 37));
  }
  const Bytes before = file_bytes(o.database);
  e = error_of([&] { Recorder r(bus, ex, o); });
  EXPECT_NE(e.find(o.database.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not a database"), std::string::npos) << e;
  EXPECT_EQ(file_bytes(o.database), before);
  EXPECT_FALSE(fs::exists(o.database.string() + "-wal"));
  e = error_of([&] { open_log(o.database); });
  EXPECT_NE(e.find("not a database"), std::string::npos) << e;

  // Another program's SQLite file.
  o.database = dir / "other.db";
  {
    sqlite3* db = nullptr;
    sqlite3_open(o.database.c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE t(x); PRAGMA user_version=1", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  e = error_of([&] { Recorder r(bus, ex, o); });
  EXPECT_NE(e.find("not a telemetry database"), std::string::npos) << e;

  // A newer schema.
  { Recorder r(bus, ex, options()); }
  {
    sqlite3* db = nullptr;
    sqlite3_open(db_path.c_str(), &db);
    sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  e = error_of([&] { Recorder r(bus, ex, options()); });
  EXPECT_NE(e.find("schema version 99 is newer than this program's (2)"), std::string::npos) << e;
  e = error_of([&] { open_log(db_path); });
  EXPECT_NE(e.find("schema version 99"), std::string::npos) << e;

  // A missing file for reading.
  e = error_of([&] { open_log(dir / "missing.db"); });
  EXPECT_NE(e.find("missing.db': no such file"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "missing.db"));
}

TEST_F(RecorderTest, AFullDiskIsCountedNotFatalAndCommittedRowsStay) {
  Recorder rec(bus, ex, options());  // 100 rows or 50 ms
  const Bytes b(200, 1);
  for (int i = 0; i < 300; ++i) bus.publish("AERIE_X", b);
  ex.run_for(60ms);
  ASSERT_EQ(rec.stats().committed_messages, 300u);
  // Cap the file at its current size: the next pages cannot be written (SQLITE_FULL).
  rec.db().exec("PRAGMA max_page_count = 1");
  for (int i = 0; i < 3000; ++i) bus.publish("AERIE_X", b);
  ex.run_for(200ms);  // no exception escapes the handlers or the timer
  EXPECT_GT(rec.stats().write_errors, 0u);
  EXPECT_GT(rec.stats().lost_messages, 0u);
  EXPECT_EQ(rec.stats().messages, rec.stats().committed_messages);
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM messages"),
            static_cast<std::int64_t>(rec.stats().committed_messages));
  EXPECT_EQ(rows(db_path, "PRAGMA integrity_check"),
            (std::vector<std::vector<std::string>>{{"ok"}}));
}

TEST_F(RecorderTest, UnknownFlightIsRefusedAndNothingIsWritten) {
  { Recorder r(bus, ex, options()); }
  const TelemetryDb db = open_log(db_path);
  const fs::path out = dir / "out.lcmlog";
  const std::string e = error_of([&] { export_lcm_log(db, 7, out); });
  EXPECT_NE(e.find("no flight 7 in"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& f : fs::directory_iterator(dir))  // no temporary left beside it either
    EXPECT_EQ(f.path().string().find("out.lcmlog"), std::string::npos) << f.path();
  EXPECT_NE(error_of([&] {
              LogReplayer r(db, bus, ex, {7, 1.0});
            }).find("no flight 7"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              LogReplayer r(db, bus, ex, {1, 0.0});
            }).find("speed"),
            std::string::npos);
}

// Records a flight of mixed traffic; returns what was sent, in order.
std::vector<std::pair<std::string, Bytes>> record_flight(InProcessBus& bus, LockstepExecutor& ex,
                                                         const RecorderOptions& o) {
  std::vector<std::pair<std::string, Bytes>> sent;
  Recorder rec(bus, ex, o);
  Publisher<aerie_msgs::heartbeat_t> hb(bus, ex, "AERIE_HEARTBEAT", 1);
  Publisher<aerie_msgs::odometry_t> odo(bus, ex, "AERIE_ODOMETRY", 2);
  for (int i = 0; i < 300; ++i) {
    if (i % 3 == 0) {
      aerie_msgs::heartbeat_t h{};
      h.uptime = i;
      hb.publish(h);
      sent.emplace_back("AERIE_HEARTBEAT", encode(h));
    } else {
      aerie_msgs::odometry_t m{};
      m.agent_id = 2;
      m.position.x = i;
      odo.publish(m);
      sent.emplace_back("AERIE_ODOMETRY", encode(m));
    }
    ex.run_for(std::chrono::milliseconds(1 + i % 7));
  }
  return sent;
}

TEST_F(RecorderTest, ExportWritesAnLcmLogOfTheFlight) {
  const auto sent = record_flight(bus, ex, options());
  const TelemetryDb db = open_log(db_path);
  const fs::path out = dir / "flight1.lcmlog";
  EXPECT_EQ(export_lcm_log(db, 1, out), sent.size());
  lcm_eventlog_t* log = lcm_eventlog_create(out.c_str(), "r");
  ASSERT_NE(log, nullptr);
  std::size_t i = 0;
  std::int64_t last = 0;
  while (lcm_eventlog_event_t* ev = lcm_eventlog_read_next_event(log)) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(std::string(ev->channel, ev->channellen), sent[i].first);
    const auto* d = static_cast<const std::uint8_t*>(ev->data);
    EXPECT_EQ(Bytes(d, d + ev->datalen), sent[i].second);
    EXPECT_GE(ev->timestamp, last);
    last = ev->timestamp;
    ++i;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  EXPECT_EQ(i, sent.size());
}

TEST_F(RecorderTest, ReplayPublishesWithTheOriginalTimingScaled) {
  const auto sent = record_flight(bus, ex, options());
  const TelemetryDb db = open_log(db_path);
  std::vector<std::int64_t> recv;
  for (const auto& r : rows(db_path, "SELECT recv_utime FROM messages ORDER BY id")) {
    recv.push_back(std::stoll(r[0]));
  }
  std::vector<std::pair<std::string, Bytes>> got;
  std::vector<Time> at;
  auto sub = bus.subscribe("AERIE_.*", [&](const BusMessage& m) {
    got.emplace_back(std::string(m.channel), Bytes(m.data.begin(), m.data.end()));
    at.push_back(ex.now());
  });
  bool done = false;
  const Time t0 = ex.now();
  LogReplayer replay(db, bus, ex, {1, 2.0}, [&] { done = true; });
  ex.run_for(10s);
  ASSERT_TRUE(done);
  EXPECT_EQ(replay.published(), sent.size());
  EXPECT_EQ(got, sent);
  ASSERT_EQ(at.size(), recv.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto want = std::chrono::microseconds((recv[i] - recv[0]) / 2);
    EXPECT_LE(std::chrono::abs(at[i] - t0 - want), 1us) << i;
  }
}

// A database of schema version 1 (no sim_utime) is migrated when opened for writing: its rows
// stay, with NULL simulated times.
TEST_F(RecorderTest, VersionOneDatabaseIsMigrated) {
  record_flight(bus, ex, options());
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db,
                           "ALTER TABLE messages DROP COLUMN sim_utime; ALTER TABLE events DROP "
                           "COLUMN sim_utime; PRAGMA user_version=1",
                           nullptr, nullptr, nullptr),
              SQLITE_OK)
        << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  const std::int64_t before = count(db_path, "SELECT count(*) FROM messages");
  ASSERT_GT(before, 0);
  EXPECT_FALSE(summarize(open_log(db_path), 1).first_sim_utime.has_value());  // read as it is
  {
    RecorderOptions o = options();
    o.sim_time = [this]() -> std::optional<Time> { return ex.now(); };
    Recorder rec(bus, ex, o);
    EXPECT_EQ(rec.db().user_version(), 2);
    rec.record_event(0, "resumed", "after the migration");
  }
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM messages"), before);
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM messages WHERE sim_utime IS NOT NULL"), 0);
  EXPECT_EQ(count(db_path, "SELECT count(*) FROM events WHERE sim_utime IS NOT NULL"), 1);
}

// A writer process records heavy traffic and reports each commit's count on a pipe; it is
// killed with SIGKILL mid-write. The database must open, pass integrity_check, and hold every
// message up to (at least) the last reported commit, contiguous and intact.
TEST_F(RecorderTest, KillNineLosesAtMostTheOpenBatch) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string writer = std::string(AERIE_BIN_DIR) + "/aerie-test-recorder-writer";
  ASSERT_TRUE(fs::exists(writer)) << writer;
  std::uint64_t last_reported = 0;
  int reports = 0;
  {
    ChildProcess child({writer, db_path.string(), std::to_string(fds[1]), "1000"});
    ::close(fds[1]);
    std::string buf;
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (last_reported < 60000 && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fds[0], POLLIN, 0};
      if (::poll(&p, 1, 1000) <= 0) continue;
      char tmp[4096];
      const ssize_t n = ::read(fds[0], tmp, sizeof tmp);
      if (n <= 0) break;
      buf.append(tmp, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = buf.find('\n')) != std::string::npos) {
        last_reported = std::stoull(buf.substr(0, nl));
        ++reports;
        buf.erase(0, nl + 1);
      }
    }
    child.signal(SIGKILL);
    const auto rc = child.wait_for(5s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 128 + SIGKILL);
  }
  ::close(fds[0]);
  ASSERT_GE(last_reported, 60000u) << "the writer did not commit enough in 60 s";
  EXPECT_GE(reports, 60);

  EXPECT_EQ(rows(db_path, "PRAGMA integrity_check"),
            (std::vector<std::vector<std::string>>{{"ok"}}));
  const std::int64_t n = count(db_path, "SELECT count(*) FROM messages");
  EXPECT_GE(n, static_cast<std::int64_t>(last_reported));
  std::printf("killed after %d commits; last reported committed %llu, in the file %lld\n", reports,
              static_cast<unsigned long long>(last_reported), static_cast<long long>(n));
  // Contiguous: seq 1..n, no gaps, every blob decodes with the seq of its row.
  EXPECT_EQ(count(db_path, "SELECT max(seq) - min(seq) + 1 FROM messages"), n);
  EXPECT_EQ(count(db_path, "SELECT min(seq) FROM messages"), 1);
  EXPECT_EQ(count(db_path, "SELECT count(DISTINCT seq) FROM messages"), n);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT seq, data FROM messages", -1, &s, nullptr);
  std::int64_t bad = 0;
  while (sqlite3_step(s) == SQLITE_ROW) {
    const auto* d = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 1));
    auto m = decode<aerie_msgs::odometry_t>(
        std::span<const std::uint8_t>(d, static_cast<std::size_t>(sqlite3_column_bytes(s, 1))));
    if (!m || m->header.seq != sqlite3_column_int64(s, 0) ||
        m->position.x != static_cast<double>(m->header.seq)) {
      ++bad;
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  EXPECT_EQ(bad, 0);
  // The flight has no end time (it never stopped cleanly), and the file takes a new session.
  EXPECT_EQ(rows(db_path, "SELECT end_utime FROM flights")[0][0], "NULL");
  {
    Recorder rec(bus, ex, options());
    EXPECT_EQ(rec.flight_id(), 2);
  }
  const TelemetryDb log = open_log(db_path);
  EXPECT_EQ(list_flights(log)[0].messages, static_cast<std::uint64_t>(n));
}

}  // namespace
}  // namespace aerie
