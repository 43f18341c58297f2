#include "groundstation/flight_log.hpp"

#include <lcm/eventlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "protocol/atomic_file.hpp"

namespace aerie {

namespace {

constexpr const char* kFlightSelect =
    "SELECT f.id, f.name, f.notes, f.start_utime, f.end_utime,"
    " (SELECT count(*) FROM messages m WHERE m.flight = f.id),"
    " (SELECT count(*) FROM events e WHERE e.flight = f.id),"
    " max(coalesce(f.end_utime, f.start_utime),"
    "     coalesce((SELECT max(recv_utime) FROM messages m WHERE m.flight = f.id), 0),"
    "     coalesce((SELECT max(utime) FROM events e WHERE e.flight = f.id), 0))"
    " FROM flights f";

FlightInfo read_flight(const sqlite::Statement& q) {
  FlightInfo f;
  f.id = q.column_int64(0);
  f.name = std::string(q.column_text(1));
  f.notes = std::string(q.column_text(2));
  f.start_utime = q.column_int64(3);
  if (!q.is_null(4)) f.end_utime = q.column_int64(4);
  f.messages = static_cast<std::uint64_t>(q.column_int64(5));
  f.events = static_cast<std::uint64_t>(q.column_int64(6));
  f.last_utime = q.column_int64(7);
  return f;
}

void count_groups(const TelemetryDb& db, const char* sql, std::optional<std::int64_t> id,
                  std::vector<ChannelCount>& out) {
  sqlite::Statement q = db.prepare(sql);
  q.bind(1, id.value_or(0)).bind(2, std::int64_t{id.has_value() ? 0 : 1});
  while (q.step()) {
    ChannelCount c;
    c.name = q.is_null(0) ? "none" : std::string(q.column_text(0));
    c.messages = static_cast<std::uint64_t>(q.column_int64(1));
    c.bytes = static_cast<std::uint64_t>(q.column_int64(2));
    c.first_utime = q.column_int64(3);
    c.last_utime = q.column_int64(4);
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
  sqlite::Statement q = db.prepare(std::string(kFlightSelect) + " ORDER BY f.id");
  std::vector<FlightInfo> out;
  while (q.step()) out.push_back(read_flight(q));
  return out;
}

FlightInfo flight(const TelemetryDb& db, std::int64_t id) {
  sqlite::Statement q = db.prepare(std::string(kFlightSelect) + " WHERE f.id = ?1");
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
  if (db.user_version() >= 2) {
    sqlite::Statement q =
        db.prepare("SELECT min(sim_utime), max(sim_utime) FROM messages WHERE (flight = ?1 OR ?2)");
    q.bind(1, id.value_or(0)).bind(2, std::int64_t{id.has_value() ? 0 : 1});
    if (q.step() && !q.is_null(0)) {
      s.first_sim_utime = q.column_int64(0);
      s.last_sim_utime = q.column_int64(1);
    }
  }
  sqlite::Statement e = db.prepare(
      "SELECT utime, agent, kind, text FROM events WHERE (flight = ?1 OR ?2) "
      "ORDER BY utime, id");
  e.bind(1, id.value_or(0)).bind(2, std::int64_t{id.has_value() ? 0 : 1});
  while (e.step()) {
    s.events.push_back(EventRow{e.column_int64(0), e.column_int(1), std::string(e.column_text(2)),
                                std::string(e.column_text(3))});
  }
  return s;
}

std::uint64_t export_lcm_log(const TelemetryDb& db, std::int64_t id,
                             const std::filesystem::path& out) {
  flight(db, id);  // throws for an unknown flight, before anything is written
  AtomicFile file(out);
  lcm_eventlog_t* log = lcm_eventlog_create(file.temp_path().c_str(), "w");
  if (log == nullptr) {
    throw std::runtime_error("cannot write '" + out.string() + "': " + std::strerror(errno));
  }
  std::uint64_t n = 0;
  try {
    sqlite::Statement s = db.prepare(
        "SELECT recv_utime, channel, data FROM messages WHERE flight = ?1 "
        "ORDER BY recv_utime, id");
    s.bind(1, id);
    while (s.step()) {
      const std::string_view channel = s.column_text(1);
      const std::span<const std::uint8_t> data = s.column_blob(2);
      lcm_eventlog_event_t ev{};
      ev.timestamp = s.column_int64(0);
      ev.channel = const_cast<char*>(channel.data());
      ev.channellen = static_cast<std::int32_t>(channel.size());
      ev.data = const_cast<std::uint8_t*>(data.data());
      ev.datalen = static_cast<std::int32_t>(data.size());
      if (lcm_eventlog_write_event(log, &ev) != 0) {
        throw std::runtime_error("cannot write '" + out.string() + "': " + std::strerror(errno));
      }
      ++n;
    }
  } catch (...) {
    lcm_eventlog_destroy(log);
    throw;
  }
  lcm_eventlog_destroy(log);
  file.commit();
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
  cursor_->bind(1, options_.flight);
  have_row_ = cursor_->step();
  if (have_row_) first_recv_ = cursor_->column_int64(0);
  start_ = executor_.now();
  timer_ = executor_.after(Duration::zero(), [this] { step(); });
}

LogReplayer::~LogReplayer() { timer_.reset(); }

void LogReplayer::step() {
  constexpr int kMaxPerReaction = 1000;  // let other reactions (the bus) run in between
  for (int i = 0; have_row_ && i < kMaxPerReaction; ++i) {
    const auto offset = std::chrono::microseconds(cursor_->column_int64(0) - first_recv_);
    const Time due =
        start_ + std::chrono::duration_cast<Duration>(
                     std::chrono::duration<double, std::micro>(offset.count() / options_.speed));
    const Time now = executor_.now();
    if (due > now) {
      timer_ = executor_.after(due - now, [this] { step(); });
      return;
    }
    if (bus_.publish(cursor_->column_text(1), cursor_->column_blob(2))) {
      ++published_;
    } else {
      ++refused_;
    }
    have_row_ = cursor_->step();
  }
  if (have_row_) {
    timer_ = executor_.after(Duration::zero(), [this] { step(); });
    return;
  }
  done_ = true;
  if (on_done_) on_done_();
}

}  // namespace aerie
