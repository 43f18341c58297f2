// The real-time multi-process mode, for real: the aerie-sim binary as its own process on LCM
// over UDP multicast (inside this test's private network namespace, see udpm_main.cpp), and this
// process as the agent: a SimClockExecutor following the simulated clock, a RemoteHal, the test
// Pilot, and an RTCM relay from the simulator's TCP base stream to the HAL. Links only
// aerie_hal_sim and, for the cameras rendered here from the published world state,
// aerie_hal_sim_camera (no world), as an agent process does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <signal.h>
#include <filesystem>
#include <fstream>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <ostream>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "agent/hal/sim/camera_params.hpp"
#include "agent/hal/sim/remote_camera.hpp"
#include "agent/hal/sim/remote_hal.hpp"
#include "protocol/channels.hpp"
#include "protocol/child_process.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/node_key.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/sim_clock_executor.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "sim/pilot.hpp"

namespace aerie::sim {
namespace {

using hal::RemoteHal;

using namespace std::chrono_literals;
using Stream = RemoteHal::Stream;
using Steady = std::chrono::steady_clock;

// The simulator's private key and a fleet file with its public key, once per test process.
struct SimKeys {
  SimKeys() {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("aerie_multiprocess_keys_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    key = dir / "sim.key";
    fleet = dir / "fleet.yaml";
    const PrivateKey k = PrivateKey::generate();
    k.save(key);
    roster = Roster({{aerie_msgs::header_t::SIMULATOR, Role::kSimulator, k.public_key()}});
    std::ofstream(fleet) << roster.yaml();
  }
  std::filesystem::path key, fleet;
  Roster roster;
};
const SimKeys& sim_keys() {
  static const SimKeys k;
  return k;
}
// aerie-sim's command line with its key and fleet file.
std::vector<std::string> sim_command(std::vector<std::string> args) {
  args.insert(args.begin(), std::string(AERIE_BIN_DIR) + "/aerie-sim");
  for (const std::string& a : {std::string("--key"), sim_keys().key.string(),
                               std::string("--fleet"), sim_keys().fleet.string()})
    args.push_back(a);
  return args;
}

// The simulator's RTCM 3 base stream (TCP on 127.0.0.1) relayed to the HAL, as the ground
// station's relay would; connects when the simulator is up (retrying every 100 ms of wall time).
class TcpRtcmRelay {
 public:
  TcpRtcmRelay(RealtimeExecutor& ex, hal::Hal& hal, std::uint16_t port)
      : ex_(ex), hal_(hal), socket_(ex.io_context()), port_(port) {
    connect();
  }
  std::uint64_t bytes() const { return bytes_; }

 private:
  void connect() {
    socket_ = boost::asio::ip::tcp::socket(ex_.io_context());
    socket_.async_connect({boost::asio::ip::make_address("127.0.0.1"), port_},
                          [this](const boost::system::error_code& ec) {
                            if (ec) {
                              retry_ = ex_.after(100ms, [this] { connect(); });
                              return;
                            }
                            read();
                          });
  }
  void read() {
    socket_.async_read_some(boost::asio::buffer(buf_),
                            [this](const boost::system::error_code& ec, std::size_t n) {
                              if (ec) return;
                              bytes_ += n;
                              hal_.send_rtcm(std::span(buf_.data(), n));
                              read();
                            });
  }
  RealtimeExecutor& ex_;
  hal::Hal& hal_;
  boost::asio::ip::tcp::socket socket_;
  std::uint16_t port_;
  std::array<std::uint8_t, 4096> buf_{};
  std::uint64_t bytes_ = 0;
  TimerHandle retry_;
};

struct Snapshot {
  Time sim;
  Steady::time_point wall;
  std::array<std::uint64_t, RemoteHal::kStreams> samples{};
};

Snapshot snap(const SimClockExecutor& ex, const RemoteHal& hal) {
  Snapshot s{ex.now(), Steady::now(), {}};
  for (std::size_t i = 0; i < RemoteHal::kStreams; ++i)
    s.samples[i] = hal.stats(static_cast<Stream>(i)).samples;
  return s;
}

TEST(MultiProcessSim, FliesAMavToAWaypointAndBackOverLcmAtRate5) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const double rate = 5;
  const std::string url = test::udpm_url(7671);
  const std::uint16_t rtcm_port = 7702;
  ChildProcess sim(sim_command({"--bus", url, "--rate", "5", "--scenario",
                                std::string(AERIE_SOURCE_DIR) + "/deploy/scenarios/ch3.yaml",
                                "--rtcm-port", std::to_string(rtcm_port), "--duration", "60"}));

  RealtimeExecutor driver;
  LcmBus bus(url);
  bus.attach(driver);
  SimClockExecutor ex(driver, bus, sim_keys().roster);
  RemoteHal hal(bus, ex, 1);
  TcpRtcmRelay relay(driver, hal, rtcm_port);

  // Ground truth of MAV 1, from the bus (the agent never reads it; the test does).
  std::vector<std::pair<Time, Eigen::Vector3d>> truth;
  auto truth_sub = subscribe<aerie_msgs::sim_ground_truth_t>(
      bus, std::string(channels::kSimGroundTruth),
      [&](const aerie_msgs::sim_ground_truth_t& m, std::string_view) {
        for (const auto& b : m.bodies)
          if (b.kind == aerie_msgs::body_state_t::KIND_MAV && b.id == 1)
            truth.emplace_back(from_utime(m.header.utime),
                               Eigen::Vector3d(b.position.x, b.position.y, b.position.z));
      });

  // Timers of the agent's kind: a 100 Hz control loop and a 1 Hz status, in simulated time.
  std::vector<Time> control, status;
  auto control_timer = ex.every(10ms, [&] { control.push_back(ex.now()); });
  auto status_timer = ex.every(1s, [&] { status.push_back(ex.now()); });

  std::optional<Eigen::Vector3d> vio;
  hal.on_odometry([&](const hal::VioOdometry& o) { vio = o.position; });
  std::map<hal::FixType, int> fixes;
  hal.on_gnss([&](const hal::GnssFix& g) { ++fixes[g.fix]; });

  // Once the simulated clock runs: the pilot (waypoints in the odom frame, which starts at the
  // true position), then measurement from 1 s of simulated time on.
  std::unique_ptr<Pilot> pilot;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  const Eigen::Vector3d offset(10, 0, 4);
  std::optional<Snapshot> first, last;
  auto begin = ex.after(1s, [&] {
    ASSERT_TRUE(vio.has_value());
    start = *vio;
    first = snap(ex, hal);
    pilot = std::make_unique<Pilot>(
        hal,
        std::vector<Eigen::Vector3d>{start + Eigen::Vector3d(0, 0, 4), start + offset,
                                     start + Eigen::Vector3d(0, 0, 4)},
        true, 3.0);
  });
  auto watch = ex.every(100ms, [&] {
    const bool landed = pilot && pilot->done() && !hal.armed();
    if (landed || (first && ex.now() - first->sim > 90s)) {
      last = snap(ex, hal);
      ex.stop();
    }
  });
  driver.run_for(40s);  // wall time: the flight needs about 30 s simulated, 6 s at rate 5
  sim.signal(SIGINT);
  const std::optional<ExitStatus> rc = sim.wait_for(10s);
  EXPECT_TRUE(rc && *rc == 0) << "aerie-sim did not exit cleanly on SIGINT";

  ASSERT_TRUE(pilot) << "no simulated clock or odometry arrived";
  ASSERT_TRUE(last) << "the flight did not end within the wall-time limit";
  EXPECT_TRUE(pilot->done());
  EXPECT_FALSE(hal.armed());
  EXPECT_DOUBLE_EQ(ex.rate(), rate);

  // The MAV reached the waypoint and came back (truth, enu).
  ASSERT_GT(truth.size(), 100u);
  const Eigen::Vector3d true_start = truth.front().second;
  double closest = 1e9;
  for (const auto& [t, p] : truth) closest = std::min(closest, (p - (true_start + offset)).norm());
  EXPECT_LT(closest, 1.0);
  const Eigen::Vector3d end = truth.back().second;
  EXPECT_LT((end - true_start).head<2>().norm(), 1.0);
  EXPECT_LT(end.z(), 0.5);

  // Sensors arrive at their rates in simulated time.
  const double sim_s = to_seconds(last->sim - first->sim);
  const double wall_s = to_seconds(last->wall - first->wall);
  const std::map<Stream, double> rates{{Stream::kImu, 200},     {Stream::kVio, 30},
                                       {Stream::kGnss, 10},     {Stream::kRange, 100},
                                       {Stream::kBattery, 10},  {Stream::kGripper, 50},
                                       {Stream::kAutopilot, 50}};
  std::uint64_t delivered = 0, lost = 0, dropped = 0;
  for (const auto& [s, hz] : rates) {
    const auto i = static_cast<std::size_t>(s);
    const double got = static_cast<double>(last->samples[i] - first->samples[i]) / sim_s;
    const auto& st = hal.stats(s);
    delivered += st.samples;
    lost += st.lost;
    dropped += st.dropped;
    if (s != Stream::kAutopilot) {  // the autopilot also reports after every arm request
      EXPECT_NEAR(got, hz, hz * 0.02 + 1.0 / sim_s) << name_of(s);
    }
    std::printf(
        "  %-9s %7.2f Hz in simulated time (%.0f Hz of wall time), %llu lost, %llu "
        "dropped\n",
        std::string(name_of(s)).c_str(), got, got * sim_s / wall_s,
        static_cast<unsigned long long>(st.lost), static_cast<unsigned long long>(st.dropped));
  }
  std::printf(
      "  real-time factor %.3f (asked %.0f) over %.2f s simulated / %.2f s wall; "
      "%llu samples, %llu lost, %llu dropped; %llu actuator messages sent, %llu arm "
      "retries; %llu RTCM bytes relayed; clock messages %llu, stale %llu\n",
      sim_s / wall_s, rate, sim_s, wall_s, static_cast<unsigned long long>(delivered),
      static_cast<unsigned long long>(lost), static_cast<unsigned long long>(dropped),
      static_cast<unsigned long long>(hal.sent()),
      static_cast<unsigned long long>(hal.arm_retries()),
      static_cast<unsigned long long>(relay.bytes()),
      static_cast<unsigned long long>(ex.clock_messages()),
      static_cast<unsigned long long>(ex.stale()));
  EXPECT_NEAR(sim_s / wall_s, rate, rate * 0.15);
  EXPECT_LE(static_cast<double>(lost), 0.001 * static_cast<double>(delivered));
  EXPECT_GT(fixes[hal::FixType::kFixed], 0) << "corrections relayed over TCP and LCM";
  EXPECT_GT(relay.bytes(), 1000u);

  // Timers fired at exact multiples of their periods in simulated time, none skipped.
  ASSERT_GT(control.size(), 100u);
  for (std::size_t i = 0; i < control.size(); ++i)
    ASSERT_EQ(control[i] - ex.first_time(), 10ms * static_cast<std::int64_t>(i + 1)) << i;
  ASSERT_GT(status.size(), 5u);
  for (std::size_t i = 0; i < status.size(); ++i)
    ASSERT_EQ(status[i] - ex.first_time(), 1s * static_cast<std::int64_t>(i + 1)) << i;
}

// A process without a HAL (a ground station) follows the clock messages alone.
TEST(MultiProcessSim, AProcessWithoutAHalFollowsTheClockMessages) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::string url = test::udpm_url(7699);
  ChildProcess sim(
      sim_command({"--bus", url, "--rate", "5", "--rtcm-port", "-1", "--duration", "30"}));
  RealtimeExecutor driver;
  LcmBus bus(url);
  bus.attach(driver);
  SimClockExecutor ex(driver, bus, sim_keys().roster);
  std::vector<Time> control;
  auto c = ex.every(10ms, [&] { control.push_back(ex.now()); });
  std::optional<std::pair<Time, Steady::time_point>> first;
  std::uint64_t first_clocks = 0;
  auto stop = ex.every(1s, [&] {
    if (!first) {
      first = {ex.now(), Steady::now()};
      first_clocks = ex.clock_messages();
    } else if (ex.now() - first->first >= 10s) {
      ex.stop();
    }
  });
  driver.run_for(20s);
  sim.signal(SIGINT);
  EXPECT_TRUE(sim.wait_for(10s).has_value());
  ASSERT_TRUE(first);
  const double sim_s = to_seconds(ex.now() - first->first);
  const double wall_s = to_seconds(Steady::now() - first->second);
  ASSERT_NEAR(sim_s, 10, 1e-9);
  const double clock_hz = static_cast<double>(ex.clock_messages() - first_clocks) / sim_s;
  std::printf(
      "  clock only: %.2f clock messages per simulated second, real-time factor %.3f, "
      "%zu control ticks, %llu stale\n",
      clock_hz, sim_s / wall_s, control.size(), static_cast<unsigned long long>(ex.stale()));
  EXPECT_NEAR(clock_hz, 100, 1);
  EXPECT_NEAR(sim_s / wall_s, 5, 5 * 0.15);
  EXPECT_EQ(ex.stale(), 0u);  // nothing else moves the clock here
  for (std::size_t i = 0; i < control.size(); ++i)
    ASSERT_EQ(control[i] - ex.first_time(), 10ms * static_cast<std::int64_t>(i + 1)) << i;
}

// Figures for the issue: the real-time factor reached and what the agent side loses at several
// speed factors (Challenge 3, 3 MAVs on the ground, all sensors of all MAVs on the bus; this
// process follows MAV 1 and counts every MAV's IMU). 3 s of wall time each.
struct RateCase {
  double rate;
  int imu_batch;
};
void PrintTo(const RateCase& c, std::ostream* os) {
  *os << "--rate " << c.rate << " --imu-batch " << c.imu_batch;
}
class MultiProcessRate : public ::testing::TestWithParam<RateCase> {};

TEST_P(MultiProcessRate, FollowsTheSimulatedClock) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const double rate = GetParam().rate;
  const int batch = GetParam().imu_batch;
  const std::string url = test::udpm_url(7672 + static_cast<int>(rate));
  char rate_arg[32];
  std::snprintf(rate_arg, sizeof rate_arg, "%g", rate);
  ChildProcess sim(
      sim_command({"--bus", url, "--rate", rate_arg, "--scenario",
                   std::string(AERIE_SOURCE_DIR) + "/deploy/scenarios/ch3.yaml", "--rtcm-port",
                   "-1", "--duration", "30", "--imu-batch", std::to_string(batch)}));
  RealtimeExecutor driver;
  LcmBus bus(url);
  bus.attach(driver);
  SimClockExecutor ex(driver, bus, sim_keys().roster);
  std::vector<std::unique_ptr<RemoteHal>> hals;
  for (int id = 1; id <= 3; ++id) hals.push_back(std::make_unique<RemoteHal>(bus, ex, id));
  std::uint64_t ticks = 0;
  auto control = ex.every(10ms, [&] { ++ticks; });
  std::optional<Snapshot> first, last;
  std::uint64_t first_ticks = 0;
  auto begin = ex.after(1s, [&] {
    first = snap(ex, *hals[0]);
    first_ticks = ticks;
  });
  // Measured over 3 s of wall time after the first simulated second.
  std::optional<Steady::time_point> until;
  auto watch = driver.every(20ms, [&] {
    if (first && !until) until = Steady::now() + 3s;
    if (until && Steady::now() >= *until) {
      last = snap(ex, *hals[0]);
      driver.stop();
    }
  });
  driver.run_for(20s);
  sim.signal(SIGINT);
  EXPECT_TRUE(sim.wait_for(10s).has_value());
  ASSERT_TRUE(first && last) << "no simulated clock arrived";
  const double sim_s = to_seconds(last->sim - first->sim);
  const double wall_s = to_seconds(last->wall - first->wall);
  std::uint64_t samples = 0, lost = 0, dropped = 0, late = 0;
  for (const auto& h : hals)
    for (std::size_t i = 0; i < RemoteHal::kStreams; ++i) {
      const auto& st = h->stats(static_cast<Stream>(i));
      samples += st.samples;
      lost += st.lost;
      dropped += st.dropped;
      late += st.late;
    }
  const auto imu = static_cast<std::size_t>(Stream::kImu);
  const double imu_hz = static_cast<double>(last->samples[imu] - first->samples[imu]) / sim_s;
  const double ctrl_hz = static_cast<double>(ticks - first_ticks) / sim_s;
  std::printf(
      "  --rate %g --imu-batch %d: real-time factor %.3f; MAV 1 IMU %.2f Hz simulated (%.0f Hz "
      "wall); 100 Hz timer %.2f Hz simulated; 3 MAVs: %llu samples, %llu lost (%.3f %%), %llu "
      "dropped, %llu late; about %.0f sensor messages per wall second on the bus\n",
      rate, batch, sim_s / wall_s, imu_hz, imu_hz * sim_s / wall_s, ctrl_hz,
      static_cast<unsigned long long>(samples), static_cast<unsigned long long>(lost),
      100.0 * static_cast<double>(lost) / static_cast<double>(samples + lost),
      static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(late),
      3 * (250 + 200.0 / batch) * sim_s / wall_s);
  EXPECT_NEAR(sim_s / wall_s, rate, rate * 0.15);
  EXPECT_NEAR(imu_hz, 200, 200 * 0.02);
  EXPECT_NEAR(ctrl_hz, 100, 100 * 0.02);
  EXPECT_LE(static_cast<double>(lost), 0.001 * static_cast<double>(samples));
}

// The cameras of all three MAVs of Challenge 3 (2048 x 1536, 5 Hz), rendered in this process from
// the ground truth aerie-sim publishes: frames arrive at their rate in simulated time, on the
// simulator's 200 ms grid, at most a truth period late; figures: rendering cost per frame here and
// the real-time factor with the cameras on. 4 s of wall time after 3 s of it.
class MultiProcessCamera : public ::testing::TestWithParam<double> {};

TEST_P(MultiProcessCamera, FramesArriveAtTheirRateInSimulatedTime) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const double rate = GetParam();
  const std::string file = std::string(AERIE_SOURCE_DIR) + "/deploy/scenarios/ch3.yaml";
  const hal::ScenarioCameras cameras = hal::load_scenario_cameras(file);  // as aerie-agent reads it
  const std::string url = test::udpm_url(7650 + static_cast<int>(rate));
  char rate_arg[32];
  std::snprintf(rate_arg, sizeof rate_arg, "%g", rate);
  ChildProcess sim(sim_command({"--bus", url, "--rate", rate_arg, "--scenario", file, "--rtcm-port",
                                "-1", "--duration", "40"}));
  RealtimeExecutor driver;
  LcmBus bus(url);
  bus.attach(driver);
  SimClockExecutor ex(driver, bus, sim_keys().roster);
  struct Mav {
    std::unique_ptr<RemoteHal> hal;
    std::unique_ptr<hal::RemoteCamera> camera;
    std::vector<Time> stamps;
    Duration max_delay{};
    bool sizes_ok = true;
  };
  std::vector<Mav> mavs(3);
  for (int id = 1; id <= 3; ++id) {
    Mav& m = mavs[static_cast<std::size_t>(id - 1)];
    m.hal = std::make_unique<RemoteHal>(bus, ex, id);
    m.camera = std::make_unique<hal::RemoteCamera>(*m.hal, bus, ex, cameras,
                                                   hal::RenderThreading::kCaller);
    m.hal->on_camera([&m, &ex](const hal::CameraFrame& f) {
      m.stamps.push_back(f.stamp);
      m.max_delay = std::max(m.max_delay, ex.now() - f.stamp);
      m.sizes_ok = m.sizes_ok && f.intrinsics.width == 2048 && f.intrinsics.height == 1536 &&
                   f.bgr && f.bgr->size() == 2048u * 1536u * 3u;
    });
  }
  struct Mark {
    Time sim;
    Steady::time_point wall;
    std::array<std::size_t, 3> frames;
    std::array<double, 3> render_s;
    std::array<std::uint64_t, 3> rendered;
  };
  auto mark = [&] {
    Mark k{ex.now(), Steady::now(), {}, {}, {}};
    for (std::size_t i = 0; i < 3; ++i) {
      k.frames[i] = mavs[i].stamps.size();
      k.render_s[i] = mavs[i].camera->stats().render_s;
      k.rendered[i] = mavs[i].camera->stats().frames;
    }
    return k;
  };
  std::optional<Mark> first, last;
  // From 3 s of wall time on: the renderers are built at the first frames (texture and ray
  // table, stats().setup_s), which stalls this process; it then catches up on the backlog.
  auto begin = ex.after(from_seconds(3.0 * rate), [&] { first = mark(); });
  std::optional<Steady::time_point> until;
  auto watch = driver.every(20ms, [&] {
    if (first && !until) until = Steady::now() + 4s;
    if (until && Steady::now() >= *until) {
      last = mark();
      driver.stop();
    }
  });
  driver.run_for(25s);
  sim.signal(SIGINT);
  EXPECT_TRUE(sim.wait_for(10s).has_value());
  ASSERT_TRUE(first && last) << "no simulated clock arrived";
  const double sim_s = to_seconds(last->sim - first->sim);
  const double wall_s = to_seconds(last->wall - first->wall);
  double render_s = 0, render_max_s = 0, setup_s = 0;
  std::uint64_t rendered = 0, lost = 0, samples = 0, late = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const Mav& m = mavs[i];
    const auto start = m.camera->world_start();
    ASSERT_TRUE(start.has_value());
    const double hz = static_cast<double>(last->frames[i] - first->frames[i]) / sim_s;
    EXPECT_NEAR(hz, 5.0, 5.0 * 0.02 + 1.0 / sim_s) << "MAV " << i + 1;
    EXPECT_TRUE(m.sizes_ok);
    for (std::size_t j = 0; j < m.stamps.size(); ++j) {
      ASSERT_EQ((m.stamps[j] - *start) % 200ms, Duration{}) << j;
      if (j > 0) {
        ASSERT_EQ(m.stamps[j] - m.stamps[j - 1], 200ms) << "MAV " << i + 1 << " " << j;
      }
    }
    EXPECT_LE(m.max_delay, 20ms) << "MAV " << i + 1;
    render_s += last->render_s[i] - first->render_s[i];
    rendered += last->rendered[i] - first->rendered[i];
    render_max_s = std::max(render_max_s, m.camera->stats().render_max_s);
    late += m.camera->stats().late;
    setup_s = std::max(setup_s, m.camera->stats().setup_s);
    for (std::size_t k = 0; k < RemoteHal::kStreams; ++k) {
      lost += m.hal->stats(static_cast<Stream>(k)).lost;
      samples += m.hal->stats(static_cast<Stream>(k)).samples;
    }
  }
  const double per_frame_ms = 1e3 * render_s / static_cast<double>(rendered);
  std::printf(
      "  --rate %g, 3 cameras 2048x1536 at 5 Hz rendered here: real-time factor %.3f over %.2f s "
      "simulated / %.2f s wall; %llu frames, rendering %.2f ms per frame (max %.2f ms), %.0f %% of "
      "one core; %llu late; renderer setup %.0f ms each; sensors %llu samples, %llu lost\n",
      rate, sim_s / wall_s, sim_s, wall_s, static_cast<unsigned long long>(rendered), per_frame_ms,
      1e3 * render_max_s, 100.0 * render_s / wall_s, static_cast<unsigned long long>(late),
      1e3 * setup_s, static_cast<unsigned long long>(samples),
      static_cast<unsigned long long>(lost));
  EXPECT_GT(rendered, 0u);
  EXPECT_NEAR(sim_s / wall_s, rate, rate * 0.15);
}

INSTANTIATE_TEST_SUITE_P(Rates, MultiProcessCamera, ::testing::Values(1.0, 5.0),
                         [](const auto& info) {
                           return "x" + std::to_string(static_cast<int>(info.param));
                         });

INSTANTIATE_TEST_SUITE_P(Rates, MultiProcessRate,
                         ::testing::Values(RateCase{1, 1}, RateCase{10, 1}, RateCase{20, 10}),
                         [](const auto& info) {
                           return "x" + std::to_string(static_cast<int>(info.param.rate)) +
                                  "_batch" + std::to_string(info.param.imu_batch);
                         });

}  // namespace
}  // namespace aerie::sim
