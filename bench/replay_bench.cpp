// Seeking in a recorded flight (aerie replay): the fleet at a random time of a 20-minute flight
// log, from the LoggedFleet's index, beside the same state rebuilt by reading the log's rows from
// the flight's start up to that time (what a replay without an index does on every jump).
//
// The log: 20 minutes of three MAVs as `aerie demo` records them (per MAV odometry 5 Hz, status
// and heartbeat 1 Hz; relay health 1 Hz; the simulator's ground truth at 50 Hz, 2 KB each, the
// bulk of the file), written by the real Recorder into a temporary file once per run.
//   BM_Index             LoggedFleet's construction (one pass over the flight)
//   BM_SeekIndexed       snapshot_at(random t) + plan_at(t)
//   BM_SeekFromStart     the rows from the start up to t, each decoded (the baseline)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/flight_log.hpp"
#include "groundstation/logged_fleet.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace aerie;

const Time kStart = from_utime(1'700'000'000'000'000);
constexpr double kSeconds = 20 * 60;
constexpr int kMavs = 3;

aerie_msgs::header_t header_of(std::int32_t sender, Time at) {
  aerie_msgs::header_t h{};
  h.sender = sender;
  h.utime = to_utime(at);
  return h;
}

const fs::path& log_file() {
  static const fs::path file = [] {
    const fs::path f =
        fs::temp_directory_path() / ("aerie_replay_bench_" + std::to_string(::getpid()) + ".db");
    LockstepExecutor ex(kStart);
    InProcessBus bus(ex);
    RecorderOptions ro;
    ro.database = f;
    ro.checkpoint_pages = 0;
    Recorder recorder(bus, ex, ro);
    const std::vector<std::uint8_t> truth(2000, 0x55);
    int step = 0;
    TimerHandle tick = ex.every(
        20ms,
        [&] {
          const Time now = ex.now();
          const double t = to_seconds(now - kStart);
          const int n = step++;
          recorder.record_message(channels::kSimGroundTruth, truth);
          if (n % 10 != 0) return;  // 5 Hz
          for (int k = 1; k <= kMavs; ++k) {
            aerie_msgs::odometry_t o{};
            o.header = header_of(k, now);
            o.agent_id = k;
            o.position.x = k + std::sin(t / 30) * 20;
            o.position.y = std::cos(t / 30) * 20;
            o.position.z = 5;
            o.orientation[0] = 1;
            recorder.record_message(channels::kOdometry, encode(o));
            if (n % 50 != 0) continue;  // 1 Hz
            aerie_msgs::agent_status_t s{};
            s.header = header_of(k, now);
            s.agent_id = k;
            s.battery_voltage = 16;
            s.battery_remaining = 0.9;
            recorder.record_message(channels::kAgentStatus, encode(s));
            aerie_msgs::heartbeat_t hb{};
            hb.header = header_of(k, now);
            hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
            recorder.record_message(channels::kHeartbeat, encode(hb));
          }
        },
        Duration::zero());
    while (ex.now() < kStart + from_seconds(kSeconds) && ex.step()) {
    }
    recorder.flush();
    return f;
  }();
  return file;
}

struct Cleanup {
  ~Cleanup() {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(log_file().string() + suffix);
  }
};

Time random_time(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, kSeconds);
  return kStart + from_seconds(u(rng));
}

void BM_Index(benchmark::State& state) {
  const TelemetryDb db = open_log(log_file());
  std::uint64_t rows = 0;
  for (auto _ : state) {
    LoggedFleet fleet(db, LoggedFleetOptions{.flight = 1});
    rows = fleet.stats().rows;
    benchmark::DoNotOptimize(fleet.end());
  }
  state.counters["fleet_rows"] = static_cast<double>(rows);
  state.counters["log_rows"] = static_cast<double>(flight(db, 1).messages);
}
BENCHMARK(BM_Index)->Unit(benchmark::kMillisecond);

void BM_SeekIndexed(benchmark::State& state) {
  const TelemetryDb db = open_log(log_file());
  const LoggedFleet fleet(db, LoggedFleetOptions{.flight = 1});
  std::mt19937_64 rng(7);
  for (auto _ : state) {
    const Time t = random_time(rng);
    FleetSnapshot s = fleet.snapshot_at(t);
    benchmark::DoNotOptimize(s.mavs.data());
    benchmark::DoNotOptimize(fleet.plan_at(t));
  }
}
BENCHMARK(BM_SeekIndexed)->Unit(benchmark::kMicrosecond);

// The baseline: the fleet's newest odometry and status per MAV at t, read from the rows between
// the flight's start and t in receive order (the recorder's time index), each decoded.
void BM_SeekFromStart(benchmark::State& state) {
  const TelemetryDb db = open_log(log_file());
  sqlite::Statement q = db.prepare(
      "SELECT channel, data FROM messages WHERE flight = 1 AND recv_utime <= ?1 "
      "ORDER BY recv_utime, id");
  std::mt19937_64 rng(7);
  for (auto _ : state) {
    const Time t = random_time(rng);
    q.reset();
    q.bind(1, to_utime(t));
    std::vector<aerie_msgs::odometry_t> odometry(kMavs + 1);
    std::vector<aerie_msgs::agent_status_t> status(kMavs + 1);
    while (q.step()) {
      const std::string_view channel = q.column_text(0);
      if (channel == channels::kOdometry) {
        if (auto m = decode<aerie_msgs::odometry_t>(q.column_blob(1)); m && m->agent_id <= kMavs)
          odometry[m->agent_id] = *m;
      } else if (channel == channels::kAgentStatus) {
        if (auto m = decode<aerie_msgs::agent_status_t>(q.column_blob(1));
            m && m->agent_id <= kMavs)
          status[m->agent_id] = *m;
      }
    }
    benchmark::DoNotOptimize(odometry.data());
    benchmark::DoNotOptimize(status.data());
  }
}
BENCHMARK(BM_SeekFromStart)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const Cleanup cleanup;
  log_file();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
