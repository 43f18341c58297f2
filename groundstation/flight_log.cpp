#include "groundstation/flight_log.hpp"

#include <lcm/eventlog.h>
#include <sqlite3.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace aerie {

namespace {

// A prepared statement finalized at scope exit.
class Query {
 public:
  Query(const TelemetryDb& db, const char* sql) : db_(db), s_(db.prepare(sql)) {}
  ~Query() { sqlite3_finalize(s_); }
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;
  Query& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) db_.fail(sqlite3_sql(s_));
    return false;
  }
  std::int64_t i64(int c) const { return sqlite3_column_int64(s_, c); }
  bool null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const auto* t = sqlite3_column_text(s_, c);
    return t != nullptr ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }

 private:
  const TelemetryDb& db_;
  sqlite3_stmt* s_;
};

constexpr const char* kFlightSelect =
    "SELECT f.id, f.name, f.notes, f.start_utime, f.end_utime,"
    " (SELECT count(*) FROM messages m WHERE m.flight = f.id),"
    " (SELECT count(*) FROM events e WHERE e.flight = f.id),"
    " max(coalesce(f.end_utime, f.start_utime),"
    "     coalesce((SELECT max(recv_utime) FROM messages m WHERE m.flight = f.id), 0),"
    "     coalesce((SELECT max(utime) FROM events e WHERE e.flight = f.id), 0))"
    " FROM flights f";

FlightInfo read_flight(const Query& q) {
  FlightInfo f;
  f.id = q.i64(0);
  f.name = q.text(1);
  f.notes = q.text(2);
  f.start_utime = q.i64(3);
  if (!q.null(4)) f.end_utime = q.i64(4);
  f.messages = static_cast<std::uint64_t>(q.i64(5));
  f.events = static_cast<std::uint64_t>(q.i64(6));
  f.last_utime = q.i64(7);
  return f;
}

void count_groups(const TelemetryDb& db, const char* sql, std::optional<std::int64_t> id,
                  std::vector<ChannelCount>& out) {
  Query q(db, sql);
  q.bind(1, id.value_or(0)).bind(2, id.has_value() ? 0 : 1);
  while (q.step()) {
    ChannelCount c;
    c.name = q.null(0) ? "none" : q.text(0);
    c.messages = static_cast<std::uint64_t>(q.i64(1));
    c.bytes = static_cast<std::uint64_t>(q.i64(2));
    c.first_utime = q.i64(3);
    c.last_utime = q.i64(4);
    out.push_back(std::move(c));
  }
}

}  // namespace

double ChannelCount::rate_hz() const {
  if (messages < 2 || last_utime <= first_utime) return 0.0;
  return static_cast<double>(messages - 1) / (static_cast<double>(last_utime - first_utime) * 1e-6);
}

TelemetryDb open_log(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) {
    throw std::runtime_error("telemetry database '" + file.string() + "': no such file");
  }
  return TelemetryDb(file, TelemetryDb::Mode::kReadOnly);
}

std::vector<FlightInfo> list_flights(const TelemetryDb& db) {
  Query q(db, (std::string(kFlightSelect) + " ORDER BY f.id").c_str());
  std::vector<FlightInfo> out;
  while (q.step()) out.push_back(read_flight(q));
  return out;
}

FlightInfo flight(const TelemetryDb& db, std::int64_t id) {
  Query q(db, (std::string(kFlightSelect) + " WHERE f.id = ?1").c_str());
  q.bind(1, id);
  if (!q.step()) {
    throw std::runtime_error("no flight " + std::to_string(id) + " in '" + db.file().string() +
                             "' (aerie log list shows the flights)");
  }
  return read_flight(q);
}

FlightSummary summarize(const TelemetryDb& db, std::optional<std::int64_t> id) {
  FlightSummary s;
  if (id) {
    s.flights.push_back(flight(db, *id));
  } else {
    s.flights = list_flights(db);
  }
  // ?1 flight id, ?2 = 1 for every flight.
  count_groups(db,
               "SELECT channel, count(*), sum(length(data)), min(recv_utime), max(recv_utime) "
               "FROM messages WHERE (flight = ?1 OR ?2) GROUP BY channel ORDER BY channel",
               id, s.channels);
  count_groups(db,
               "SELECT sender, count(*), sum(length(data)), min(recv_utime), max(recv_utime) "
               "FROM messages WHERE (flight = ?1 OR ?2) GROUP BY sender ORDER BY sender",
               id, s.senders);
  for (const auto& c : s.channels) {
    s.first_utime = s.messages == 0 ? c.first_utime : std::min(s.first_utime, c.first_utime);
    s.last_utime = std::max(s.last_utime, c.last_utime);
    s.messages += c.messages;
  }
  Query e(db,
          "SELECT utime, agent, kind, text FROM events WHERE (flight = ?1 OR ?2) "
          "ORDER BY utime, id");
  e.bind(1, id.value_or(0)).bind(2, id.has_value() ? 0 : 1);
  while (e.step()) {
    s.events.push_back(
        EventRow{e.i64(0), static_cast<std::int32_t>(e.i64(1)), e.text(2), e.text(3)});
  }
  return s;
}

std::uint64_t export_lcm_log(const TelemetryDb& db, std::int64_t id,
                             const std::filesystem::path& out) {
  flight(db, id);  // throws for an unknown flight, before anything is written
  const std::filesystem::path tmp = out.string() + ".tmp";
  lcm_eventlog_t* log = lcm_eventlog_create(tmp.c_str(), "w");
  if (log == nullptr) {
    throw std::runtime_error("cannot write '" + out.string() + "': " + std::strerror(errno));
  }
  std::uint64_t n = 0;
  try {
    sqlite3_stmt* s = db.prepare(
        "SELECT recv_utime, channel, data FROM messages WHERE flight = ?1 "
        "ORDER BY recv_utime, id");
    sqlite3_bind_int64(s, 1, id);
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      lcm_eventlog_event_t ev{};
      ev.timestamp = sqlite3_column_int64(s, 0);
      ev.channel = const_cast<char*>(reinterpret_cast<const char*>(sqlite3_column_text(s, 1)));
      ev.channellen = sqlite3_column_bytes(s, 1);
      ev.data = const_cast<void*>(sqlite3_column_blob(s, 2));
      ev.datalen = sqlite3_column_bytes(s, 2);
      if (lcm_eventlog_write_event(log, &ev) != 0) {
        sqlite3_finalize(s);
        throw std::runtime_error("cannot write '" + out.string() + "': " + std::strerror(errno));
      }
      ++n;
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) db.fail("reading flight " + std::to_string(id));
  } catch (...) {
    lcm_eventlog_destroy(log);
    std::filesystem::remove(tmp);
    throw;
  }
  lcm_eventlog_destroy(log);
  std::filesystem::rename(tmp, out);
  return n;
}

// --- LogReplayer -------------------------------------------------------------------------------

LogReplayer::LogReplayer(const TelemetryDb& db, Bus& bus, Executor& executor, ReplayOptions options,
                         std::function<void()> on_done)
    : db_(db), bus_(bus), executor_(executor), options_(options), on_done_(std::move(on_done)) {
  if (!(options_.speed > 0)) {
    throw std::invalid_argument("replay speed must be > 0, not " + std::to_string(options_.speed));
  }
  flight(db_, options_.flight);  // throws for an unknown flight
  cursor_ = db_.prepare(
      "SELECT recv_utime, channel, data FROM messages WHERE flight = ?1 ORDER BY recv_utime, id");
  sqlite3_bind_int64(cursor_, 1, options_.flight);
  const int rc = sqlite3_step(cursor_);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    sqlite3_finalize(cursor_);
    db_.fail("reading flight " + std::to_string(options_.flight));
  }
  have_row_ = rc == SQLITE_ROW;
  if (have_row_) first_recv_ = sqlite3_column_int64(cursor_, 0);
  start_ = executor_.now();
  timer_ = executor_.after(Duration::zero(), [this] { step(); });
}

LogReplayer::~LogReplayer() {
  timer_.reset();
  sqlite3_finalize(cursor_);
}

void LogReplayer::step() {
  constexpr int kMaxPerReaction = 1000;  // let other reactions (the bus) run in between
  for (int i = 0; have_row_ && i < kMaxPerReaction; ++i) {
    const auto offset = std::chrono::microseconds(sqlite3_column_int64(cursor_, 0) - first_recv_);
    const Time due =
        start_ + std::chrono::duration_cast<Duration>(
                     std::chrono::duration<double, std::micro>(offset.count() / options_.speed));
    const Time now = executor_.now();
    if (due > now) {
      timer_ = executor_.after(due - now, [this] { step(); });
      return;
    }
    const std::string_view channel(reinterpret_cast<const char*>(sqlite3_column_text(cursor_, 1)),
                                   static_cast<std::size_t>(sqlite3_column_bytes(cursor_, 1)));
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(cursor_, 2));
    const auto size = static_cast<std::size_t>(sqlite3_column_bytes(cursor_, 2));
    if (bus_.publish(channel, std::span<const std::uint8_t>(data, size))) {
      ++published_;
    } else {
      ++refused_;
    }
    const int rc = sqlite3_step(cursor_);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) db_.fail("reading flight during replay");
    have_row_ = rc == SQLITE_ROW;
  }
  if (have_row_) {
    timer_ = executor_.after(Duration::zero(), [this] { step(); });
    return;
  }
  done_ = true;
  if (on_done_) on_done_();
}

}  // namespace aerie
