// Telemetry recorder throughput.
//
// Google Benchmark part: the insert rate from an in-process feed, (a) calling record_message()
// directly and (b) through the InProcessBus on the lockstep executor, into a SQLite file on disk.
//
// End-to-end part (after the benchmarks; as root, inside a private network namespace with a
// multicast route on lo, as the udpm tests): a publisher sends N messages on real LCM udpm at a
// fixed rate while `aerie-gs --record DB` and the stock `lcm-logger` record the same traffic;
// prints messages received / lost by each and the CPU each used (getrusage of the child).
//   --e2e-rates=20000,50000,100000  --e2e-seconds=2  --e2e-no-logger (aerie-gs alone)  --no-e2e
#include <benchmark/benchmark.h>
#include <lcm/eventlog.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aerie_msgs/heartbeat_t.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

fs::path scratch() {
  const fs::path d = fs::path(AERIE_BENCH_DIR) / ("recorder_bench_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A 200-byte message with a real Aerie header (heartbeat_t fingerprint), padded.
Bytes message(std::int64_t seq) {
  aerie_msgs::heartbeat_t hb{};
  hb.header.utime = 1'700'000'000'000'000 + seq;
  hb.header.sender = static_cast<std::int32_t>(1 + seq % 8);
  hb.header.seq = seq;
  Bytes b = aerie::encode(hb);
  b.resize(200, 0x5a);
  return b;
}

void BM_RecordMessageDirect(benchmark::State& state) {
  const fs::path db = scratch() / "direct.db";
  fs::remove(db);
  aerie::LockstepExecutor ex;
  aerie::InProcessBus bus(ex);
  aerie::RecorderOptions o;
  o.database = db;
  o.batch_rows = static_cast<std::size_t>(state.range(0));
  std::vector<Bytes> msgs;
  for (int i = 0; i < 1024; ++i) msgs.push_back(message(i));
  {
    aerie::Recorder rec(bus, ex, o);
    std::size_t i = 0;
    for (auto _ : state) {
      rec.record_message("AERIE_BENCH", msgs[i++ & 1023]);
    }
    rec.flush();
  }
  state.SetItemsProcessed(state.iterations());
  fs::remove_all(db.parent_path());
}
BENCHMARK(BM_RecordMessageDirect)->Arg(1000)->Arg(5000)->MinTime(2.0)->UseRealTime();

// The BASELINES.md figure, measured in the same run: plain SQLite, WAL + NORMAL, one prepared
// insert of a 200-byte blob into a table without secondary indexes, 1000 rows per transaction.
void BM_SqliteBaselineInsert(benchmark::State& state) {
  const fs::path db = scratch() / "baseline.db";
  fs::remove(db);
  sqlite3* h = nullptr;
  sqlite3_open(db.c_str(), &h);
  sqlite3_exec(h,
               "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; "
               "CREATE TABLE t(id INTEGER PRIMARY KEY, data BLOB NOT NULL)",
               nullptr, nullptr, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, "INSERT INTO t(data) VALUES (?1)", -1, &s, nullptr);
  const Bytes b = message(1);
  std::int64_t n = 0;
  sqlite3_exec(h, "BEGIN", nullptr, nullptr, nullptr);
  for (auto _ : state) {
    sqlite3_bind_blob(s, 1, b.data(), static_cast<int>(b.size()), SQLITE_STATIC);
    sqlite3_step(s);
    sqlite3_reset(s);
    if (++n % 1000 == 0) sqlite3_exec(h, "COMMIT; BEGIN", nullptr, nullptr, nullptr);
  }
  sqlite3_exec(h, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_finalize(s);
  sqlite3_close(h);
  state.SetItemsProcessed(state.iterations());
  fs::remove_all(db.parent_path());
}
BENCHMARK(BM_SqliteBaselineInsert)->MinTime(2.0)->UseRealTime();

void BM_RecordThroughInProcessBus(benchmark::State& state) {
  const fs::path db = scratch() / "bus.db";
  fs::remove(db);
  aerie::LockstepExecutor ex;
  aerie::InProcessBus bus(ex);
  aerie::RecorderOptions o;
  o.database = db;
  std::vector<Bytes> msgs;
  for (int i = 0; i < 1000; ++i) msgs.push_back(message(i));
  {
    aerie::Recorder rec(bus, ex, o);
    for (auto _ : state) {
      for (const Bytes& m : msgs) bus.publish("AERIE_BENCH", m);
      ex.run_for(1ms);
    }
    rec.flush();
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  fs::remove_all(db.parent_path());
}
BENCHMARK(BM_RecordThroughInProcessBus)->MinTime(2.0)->UseRealTime();

// --- end to end on udpm ------------------------------------------------------------------------

// SIGINT (as an operator's Ctrl-C) and wait: the recorder commits its open batch.
void stop(std::unique_ptr<aerie::ChildProcess>& p) {
  if (!p) return;
  p->signal(SIGINT);
  p->wait();
}

std::int64_t db_count(const fs::path& db, const char* channel) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return -1;
  }
  sqlite3_busy_timeout(h, 1000);
  sqlite3_stmt* s = nullptr;
  std::int64_t n = -1;
  if (sqlite3_prepare_v2(h, "SELECT count(*) FROM messages WHERE channel = ?1", -1, &s, nullptr) ==
      SQLITE_OK) {
    sqlite3_bind_text(s, 1, channel, -1, SQLITE_STATIC);
    if (sqlite3_step(s) == SQLITE_ROW) n = sqlite3_column_int64(s, 0);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return n;
}

std::int64_t log_count(const fs::path& log, const char* channel) {
  lcm_eventlog_t* l = lcm_eventlog_create(log.c_str(), "r");
  if (l == nullptr) return -1;
  std::int64_t n = 0;
  while (lcm_eventlog_event_t* ev = lcm_eventlog_read_next_event(l)) {
    if (std::string_view(ev->channel, ev->channellen) == channel) ++n;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(l);
  return n;
}

void end_to_end(int rate, double seconds, bool with_logger) {
  const std::string url = aerie::test::udpm_url(7700);
  const fs::path dir = scratch();
  const fs::path db = dir / ("e2e_" + std::to_string(rate) + ".db");
  const fs::path log = dir / ("e2e_" + std::to_string(rate) + ".lcmlog");
  fs::remove(db);
  fs::remove(log);
  auto gs = std::make_unique<aerie::ChildProcess>(
      std::vector<std::string>{std::string(AERIE_BIN_DIR) + "/aerie-gs", "--http", "off", "--bus",
                               url, "--record", db.string()});
  std::unique_ptr<aerie::ChildProcess> logger;
  if (with_logger) {
    logger = std::make_unique<aerie::ChildProcess>(
        std::vector<std::string>{LCM_LOGGER, "--lcm-url=" + url, "-c", "AERIE_.*", "-f", "-q",
                                 "--flush-interval=100", log.string()});
  }
  aerie::LcmBus tx(url);
  // Warm up until both recorders have something of ours.
  const Bytes warm{0};
  bool ready = false;
  for (int i = 0; i < 500 && !ready; ++i) {
    tx.publish("AERIE_WARMUP", warm);
    std::this_thread::sleep_for(20ms);
    ready =
        db_count(db, "AERIE_WARMUP") > 0 && (!with_logger || log_count(log, "AERIE_WARMUP") > 0);
  }
  if (!ready) {
    std::printf("  %7d msg/s: recorders did not start\n", rate);
    stop(gs);
    stop(logger);
    return;
  }
  const auto n = static_cast<std::int64_t>(rate * seconds);
  std::vector<Bytes> msgs;
  for (int i = 0; i < 1024; ++i) msgs.push_back(message(i));
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t sent = 0;
  for (std::int64_t tick = 1; sent < n; ++tick) {
    // Send what is due every 1 ms, so the rate holds over each millisecond.
    const std::int64_t due = std::min<std::int64_t>(n, rate * tick / 1000);
    for (; sent < due; ++sent) tx.publish("AERIE_BENCH", msgs[sent & 1023]);
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(tick));
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(1s);  // let both drain
  stop(gs);
  stop(logger);
  const std::int64_t got_gs = db_count(db, "AERIE_BENCH");
  const std::int64_t got_logger = log_count(log, "AERIE_BENCH");
  std::printf("  %7d msg/s  sent %8lld in %.2f s (%.0f msg/s)\n", rate, static_cast<long long>(n),
              took, static_cast<double>(n) / took);
  std::printf(
      "      aerie-gs --record  received %8lld  lost %8lld (%5.2f %%)  CPU %.2f s (%.0f %% of %.2f "
      "s)\n",
      static_cast<long long>(got_gs), static_cast<long long>(n - got_gs),
      100.0 * static_cast<double>(n - got_gs) / static_cast<double>(n), gs->cpu_seconds(),
      100.0 * gs->cpu_seconds() / took, took);
  if (with_logger)
    std::printf(
        "      lcm-logger         received %8lld  lost %8lld (%5.2f %%)  CPU %.2f s (%.0f %% of "
        "%.2f "
        "s)\n",
        static_cast<long long>(got_logger), static_cast<long long>(n - got_logger),
        100.0 * static_cast<double>(n - got_logger) / static_cast<double>(n), logger->cpu_seconds(),
        100.0 * logger->cpu_seconds() / took, took);
  std::fflush(stdout);
}

// LCM udpm alone: a plain LcmBus subscriber (no SQLite) on a thread of this process counts what
// arrives while the main thread publishes at `rate`: the ceiling any LCM recorder has here.
void lcm_only(int rate, double seconds) {
  const std::string url = aerie::test::udpm_url(7701);
  std::atomic<std::int64_t> got{0};
  std::atomic<bool> stop_rx{false};
  std::atomic<bool> rx_ready{false};
  std::thread rx([&] {
    aerie::LcmBus bus(url);
    auto sub = bus.subscribe("AERIE_BENCH", [&](const aerie::BusMessage&) { ++got; });
    rx_ready = true;
    while (!stop_rx) bus.handle(50ms);
  });
  while (!rx_ready) std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(100ms);
  aerie::LcmBus tx(url);
  const auto n = static_cast<std::int64_t>(rate * seconds);
  const Bytes m = message(1);
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t sent = 0;
  for (std::int64_t tick = 1; sent < n; ++tick) {
    const std::int64_t due = std::min<std::int64_t>(n, rate * tick / 1000);
    for (; sent < due; ++sent) tx.publish("AERIE_BENCH", m);
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(tick));
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(1s);
  stop_rx = true;
  rx.join();
  std::printf(
      "  %7d msg/s  sent %8lld in %.2f s (%.0f msg/s)  plain LcmBus subscriber received "
      "%8lld  lost %8lld (%5.2f %%)\n",
      rate, static_cast<long long>(n), took, static_cast<double>(n) / took,
      static_cast<long long>(got.load()), static_cast<long long>(n - got.load()),
      100.0 * static_cast<double>(n - got.load()) / static_cast<double>(n));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> rates{20000, 50000, 100000};
  double seconds = 2.0;
  bool e2e = true;
  bool with_logger = true;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--e2e-rates=", 12) == 0) {
      rates.clear();
      std::stringstream ss(argv[i] + 12);
      for (std::string r; std::getline(ss, r, ',');) rates.push_back(std::stoi(r));
    } else if (std::strncmp(argv[i], "--e2e-seconds=", 14) == 0) {
      seconds = std::stod(argv[i] + 14);
    } else if (std::strcmp(argv[i], "--e2e-no-logger") == 0) {
      with_logger = false;
    } else if (std::strcmp(argv[i], "--no-e2e") == 0) {
      e2e = false;
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!e2e) return 0;
  const std::string why = aerie::test::prepare_udpm();
  if (!why.empty()) {
    std::printf("end to end on udpm not measured: %s\n", why.c_str());
    return 0;
  }
  std::printf(
      "\nend to end on LCM udpm (private network namespace, lo), 200-byte messages, %.1f s "
      "per rate; the same traffic recorded by aerie-gs --record and lcm-logger\n",
      seconds);
  for (int r : rates) end_to_end(r, seconds, with_logger);
  std::printf("\nLCM udpm alone (no recorder), same publisher\n");
  for (int r : rates) lcm_only(r, seconds);
  fs::remove_all(scratch());
  return 0;
}
