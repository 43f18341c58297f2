// The web dashboard with a fleet of 100 simulated MAVs against a baseline of 3, in the same run.
//
// The fleet: a real GroundStation (fleet view over its own registry, no missions: the planner
// takes at most 64 MAVs) on a real-time executor in a thread of its own, fed with every MAV's
// signed traffic at the agents' rates (odometry_t 5 Hz, agent_status_t 1 Hz, heartbeat_t 1 Hz,
// deploy/agent/params.yaml), each MAV flying a circle. The dashboard: a real Dashboard (HTTP and
// WebSocket on 127.0.0.1, a free port) on a second real-time executor and thread, so that the CPU
// time of that thread is the HTTP/WebSocket side alone: refreshing and serialising the state
// document once per push, writing it to every client, answering requests. (aerie-gs runs both on
// one thread; the work is the same.) The thread only reads FleetView snapshots, which are
// thread-safe, and without missions or an operator key nothing else of the ground station.
//
// BM_DashboardCpu/mavs/clients: real WebSocket clients (Beast, on the benchmark's thread) read
// every state pushed (10 Hz); one GET /api/state a second besides. One iteration is one second
// of wall time; its time (manual) is the dashboard thread's CPU time in that second, so the
// median "Time" in ms per iteration is the HTTP/WebSocket side's share of one core in per mille
// (target: at most 50 ms, 5 % of a core). Counters: the share in percent, states each client
// received per second, bytes of a state document.
//
// BM_PageFrameRate/mavs: the page in Debian's Chromium (headless, --disable-gpu) through
// playwright-core, driven by bench/dashboard_frame_rate.mjs, which counts requestAnimationFrame
// callbacks over windows of 2 s after the fleet is on the map and prints their median (target:
// at least 30 frames/s), and Chromium's main thread over those windows (counters per second of
// them: task_ms, script_ms, layout_ms, layouts, style_ms). Needs node and playwright-core in
// build/web-test (installed by the web.browser.setup test); skipped with an error without them.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <spdlog/spdlog.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <future>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/ground_station.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"
#include "web/access_token.hpp"
#include "web/dashboard.hpp"

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

std::vector<std::int32_t> ids_of(int n) {
  std::vector<std::int32_t> ids;
  for (int id = 1; id <= n; ++id) ids.push_back(id);
  return ids;
}

// CPU time [s] the thread has used so far.
double thread_cpu_s(std::thread& t) {
  clockid_t clock{};
  pthread_getcpuclockid(t.native_handle(), &clock);
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// `n` MAVs' traffic into a ground station, and its dashboard, each on a thread of its own.
class Fleet {
 public:
  explicit Fleet(int n) : n_(n), bus_(gs_ex_) {
    aerie::GroundStationOptions o;
    o.key = aerie::simulation_key(aerie_msgs::header_t::GROUND_STATION);
    const std::vector<std::int32_t> ids = ids_of(n);
    o.roster = aerie::simulation_roster(ids);
    o.view.fleet.assign(ids.begin(), ids.end());
    o.status_period = aerie::Duration::zero();
    gs_ = std::make_unique<aerie::GroundStation>(bus_, gs_ex_, &gs_ex_, std::move(o));
    for (int id = 1; id <= n; ++id) agents_.emplace_back(id, aerie::simulation_key(id));
    aerie::web::DashboardOptions d;
    d.listen.endpoint = tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
    d.token = aerie::web::make_access_token();
    dashboard_ = std::make_unique<aerie::web::Dashboard>(
        *gs_, bus_, gs_ex_, web_ex_, aerie::simulation_roster(ids_of(n)), std::nullopt, d);
    port_ = dashboard_->local_endpoint().port();
    feed_timer_ = gs_ex_.every(
        200ms, [this] { feed(); }, 0ms);
    gs_thread_ = std::thread([this] { gs_ex_.run(); });
    web_thread_ = std::thread([this] { web_ex_.run(); });
  }
  ~Fleet() {
    web_ex_.stop();
    web_thread_.join();
    gs_ex_.stop();
    gs_thread_.join();
    dashboard_.reset();
    feed_timer_.reset();
    gs_.reset();
  }
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  std::uint16_t port() const { return port_; }
  double web_cpu_s() { return thread_cpu_s(web_thread_); }
  // MAVs whose link is up in the newest snapshot.
  int up() const { return gs_->view().snapshot()->totals.up; }

 private:
  template <class T>
  void publish(std::string_view channel, T m, const aerie::Signer& signer) {
    m.header.utime = aerie::to_utime(gs_ex_.now());
    m.header.sender = signer.node_id();
    m.header.seq = signer.next_seq<T>();
    signer.sign(m);
    bus_.publish(channel, aerie::encode(m));
  }

  // One 200 ms slot: every MAV's odometry, a fifth of them their status and heartbeat.
  void feed() {
    const double t = 0.2 * static_cast<double>(slot_);
    for (int id = 1; id <= n_; ++id) {
      const aerie::Signer& a = agents_[static_cast<std::size_t>(id - 1)];
      // Circles of 15 m at 3 m/s around points of a 10 x 10 grid 40 m apart.
      const double cx = 40.0 * ((id - 1) % 10), cy = 40.0 * ((id - 1) / 10);
      const double w = 3.0 / 15.0, phase = w * t + 0.6 * id;
      aerie_msgs::odometry_t odo{};
      odo.agent_id = id;
      odo.position = {cx + 15 * std::cos(phase), cy + 15 * std::sin(phase), 10};
      odo.velocity = {-3 * std::sin(phase), 3 * std::cos(phase), 0};
      odo.orientation[0] = 1;
      publish(aerie::channels::kOdometry, odo, a);
      if (id % 5 != static_cast<int>(slot_ % 5)) continue;
      aerie_msgs::agent_status_t s{};
      s.agent_id = id;
      s.mission_state.value = aerie_msgs::mission_state_t::EXPLORE;
      s.mission_id = 1000 + id;
      s.battery_voltage = 15.8 - 0.001 * t;
      s.battery_remaining = 0.9 - 0.0001 * t;
      s.rtk_fix.value = aerie_msgs::rtk_fix_t::FIXED;
      s.rtk_satellites = 17;
      s.rtk_correction_age = 0.4;
      s.estimator_health.value = aerie_msgs::estimator_health_t::OK;
      s.waypoint_index = static_cast<std::int32_t>(slot_ / 5) % 40;
      s.waypoint_count = 40;
      publish(aerie::channels::kAgentStatus, s, a);
      aerie_msgs::heartbeat_t hb{};
      hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
      publish(aerie::channels::kHeartbeat, hb, a);
    }
    ++slot_;
  }

  int n_;
  aerie::RealtimeExecutor gs_ex_;
  aerie::RealtimeExecutor web_ex_;
  aerie::InProcessBus bus_;
  std::unique_ptr<aerie::GroundStation> gs_;
  std::vector<aerie::Signer> agents_;
  std::unique_ptr<aerie::web::Dashboard> dashboard_;
  aerie::TimerHandle feed_timer_;
  std::uint64_t slot_ = 0;
  std::uint16_t port_ = 0;
  std::thread gs_thread_;
  std::thread web_thread_;
};

// A page's WebSocket: reads every message, counts the states.
struct Client {
  explicit Client(asio::io_context& io) : ws(io) {}
  beast::websocket::stream<tcp::socket> ws;
  beast::flat_buffer buffer;
  std::uint64_t states = 0;
  std::size_t last_bytes = 0;

  void read() {
    ws.async_read(buffer, [this](beast::error_code ec, std::size_t bytes) {
      if (ec) return;
      const std::string_view text(static_cast<const char*>(buffer.data().data()),
                                  buffer.data().size());
      if (text.find("\"type\":\"state\"") != std::string_view::npos) {
        ++states;
        last_bytes = bytes;
      }
      buffer.consume(buffer.size());
      read();
    });
  }
};

// A script's GET /api/state, answered in full.
void get_state(asio::io_context& io, std::uint16_t port) {
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  beast::http::request<beast::http::empty_body> req(beast::http::verb::get, "/api/state", 11);
  req.set(beast::http::field::host, "127.0.0.1");
  beast::http::write(stream, req);
  beast::flat_buffer buffer;
  beast::http::response<beast::http::string_body> res;
  beast::http::read(stream, buffer, res);
}

void BM_DashboardCpu(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  const int mavs = static_cast<int>(state.range(0));
  const int clients = static_cast<int>(state.range(1));
  Fleet fleet(mavs);
  asio::io_context io;
  std::vector<std::unique_ptr<Client>> ws;
  for (int i = 0; i < clients; ++i) {
    auto c = std::make_unique<Client>(io);
    c->ws.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), fleet.port()));
    c->ws.handshake("127.0.0.1", "/ws");
    c->read();
    ws.push_back(std::move(c));
  }
  io.run_for(1500ms);  // every MAV heard, every client served
  if (fleet.up() != mavs) state.SkipWithError("not every MAV is up before the timing");
  std::uint64_t states = 0;
  double cpu = 0;
  for (auto _ : state) {
    for (const auto& c : ws) states -= c->states;
    const double cpu0 = fleet.web_cpu_s();
    get_state(io, fleet.port());
    io.restart();
    io.run_for(1s);
    const double used = fleet.web_cpu_s() - cpu0;
    for (const auto& c : ws) states += c->states;
    cpu += used;
    state.SetIterationTime(used);
  }
  const double seconds = static_cast<double>(state.iterations());
  state.counters["core_pct"] = 100 * cpu / seconds;
  state.counters["states_per_s_per_client"] =
      static_cast<double>(states) / seconds / std::max(1, clients);
  state.counters["state_bytes"] = static_cast<double>(ws.empty() ? 0 : ws.front()->last_bytes);
}
BENCHMARK(BM_DashboardCpu)
    ->ArgNames({"mavs", "clients"})
    ->Args({3, 1})
    ->Args({100, 1})
    ->Args({100, 10})
    ->UseManualTime()
    ->Iterations(2)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

void BM_PageFrameRate(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  const int mavs = static_cast<int>(state.range(0));
  const std::string node_dir = std::string(AERIE_BINARY_DIR) + "/web-test";
  if (!std::filesystem::exists(node_dir + "/node_modules/playwright-core")) {
    state.SkipWithError("no playwright-core in build/web-test: run ctest -R web.browser.setup");
    return;
  }
  Fleet fleet(mavs);
  const std::string command =
      "node " + std::string(AERIE_SOURCE_DIR) + "/bench/dashboard_frame_rate.mjs " + node_dir +
      " http://127.0.0.1:" + std::to_string(fleet.port()) + "/ " + std::to_string(mavs) + " 5";
  double fps = 0, windows = 0;
  double task_ms = 0, script_ms = 0, layout_ms = 0, layouts = 0, style_ms = 0;
  for (auto _ : state) {
    FILE* out = popen(command.c_str(), "r");
    if (out == nullptr) {
      state.SkipWithError("cannot run node");
      return;
    }
    char line[512];
    std::string all;
    while (std::fgets(line, sizeof line, out) != nullptr) {
      all += line;
      std::sscanf(line, "frames_per_s median %lf of %lf windows", &fps, &windows);
      std::sscanf(line,
                  "main_thread task_ms_per_s %lf script_ms_per_s %lf layout_ms_per_s %lf "
                  "layouts_per_s %lf style_ms_per_s %lf",
                  &task_ms, &script_ms, &layout_ms, &layouts, &style_ms);
    }
    if (pclose(out) != 0 || windows == 0) {
      state.SkipWithError(("dashboard_frame_rate.mjs failed: " + all).c_str());
      return;
    }
  }
  state.counters["frames_per_s"] = fps;
  state.counters["windows"] = windows;
  state.counters["task_ms_per_s"] = task_ms;
  state.counters["script_ms_per_s"] = script_ms;
  state.counters["layout_ms_per_s"] = layout_ms;
  state.counters["layouts_per_s"] = layouts;
  state.counters["style_ms_per_s"] = style_ms;
}
BENCHMARK(BM_PageFrameRate)
    ->ArgNames({"mavs"})
    ->Arg(3)
    ->Arg(100)
    ->Iterations(1)
    ->Repetitions(1)  // the median is the script's, over its windows
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
