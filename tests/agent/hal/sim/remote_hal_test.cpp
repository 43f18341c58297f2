// The simulated HAL across a bus (HalServer in the simulator, RemoteHal in the agent), in one
// process on the lockstep executor: the agent sees exactly what a SimHal would deliver, commands
// reach the world, arming follows the simulated autopilot, and lost messages are counted.
#include "agent/hal/sim/remote_hal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "protocol/channels.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/sim_clock_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "sim/hal_server.hpp"
#include "sim/pilot.hpp"
#include "sim/rtcm_base.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace aerie::sim {
namespace {

using hal::RemoteHal;

using namespace std::chrono_literals;

const Time kT0 = from_utime(1'700'000'000'000'000);

Scenario one_mav() {
  Scenario s;
  s.seed = 7;
  s.objects.enabled = false;
  s.mavs = {MavStart{1, {0, 0, 0}, 0}};
  return s;
}

// Everything a SimHal delivers, to compare two HALs sample by sample.
struct Recorder {
  std::vector<hal::ImuSample> imu;
  std::vector<hal::VioOdometry> vio;
  std::vector<hal::GnssFix> gnss;
  std::vector<hal::RangeSample> range;
  std::vector<hal::BatterySample> battery;
  std::vector<hal::GripperState> gripper;
  explicit Recorder(hal::Hal& h) {
    h.on_imu([this](const hal::ImuSample& s) { imu.push_back(s); });
    h.on_odometry([this](const hal::VioOdometry& s) { vio.push_back(s); });
    h.on_gnss([this](const hal::GnssFix& s) { gnss.push_back(s); });
    h.on_range([this](const hal::RangeSample& s) { range.push_back(s); });
    h.on_battery([this](const hal::BatterySample& s) { battery.push_back(s); });
    h.on_gripper([this](const hal::GripperState& s) { gripper.push_back(s); });
  }
};

// The simulator's world and server, a twin world with a direct SimHal (same seed: same samples),
// and the agent's side: a SimClockExecutor and a RemoteHal, all on one lockstep executor.
struct Rig {
  explicit Rig(Scenario s = one_mav(), Bus* agent_bus = nullptr)
      : served(s), twin(s), agent_bus_(agent_bus != nullptr ? *agent_bus : bus) {
    served.start(ex);
    twin.start(ex);
    server = std::make_unique<HalServer>(served, ex, bus, 1);
    direct = std::make_unique<SimHal>(twin, ex, 1);
    follower = std::make_unique<SimClockExecutor>(ex, agent_bus_, simulation_roster({1}));
    remote = std::make_unique<RemoteHal>(agent_bus_, *follower, 1);
  }
  LockstepExecutor ex{kT0};
  InProcessBus bus{ex};
  World served, twin;
  Bus& agent_bus_;
  std::unique_ptr<HalServer> server;
  std::unique_ptr<SimHal> direct;
  std::unique_ptr<SimClockExecutor> follower;
  std::unique_ptr<RemoteHal> remote;
};

template <class T, class Eq>
void expect_prefix(const std::vector<T>& remote, const std::vector<T>& direct, Eq eq,
                   const char* what) {
  ASSERT_GT(remote.size(), 0u) << what;
  // The remote side is at most one delivery behind.
  ASSERT_LE(remote.size(), direct.size()) << what;
  ASSERT_GE(remote.size() + 1, direct.size()) << what;
  for (std::size_t i = 0; i < remote.size(); ++i) {
    // Stamps travel in whole microseconds (header.utime): the 30 Hz VIO's 33 333 333 ns period
    // arrives truncated.
    ASSERT_EQ(to_utime(remote[i].stamp), to_utime(direct[i].stamp)) << what << " " << i;
    ASSERT_LT(direct[i].stamp - remote[i].stamp, 1us) << what << " " << i;
    ASSERT_TRUE(eq(remote[i], direct[i])) << what << " " << i;
  }
}

TEST(RemoteHal, DeliversExactlyWhatSimHalDelivers) {
  Rig r;
  Recorder remote(*r.remote), direct(*r.direct);
  r.ex.run_for(10s);
  expect_prefix(
      remote.imu, direct.imu,
      [](auto& a, auto& b) { return a.accel == b.accel && a.gyro == b.gyro; }, "imu");
  expect_prefix(
      remote.vio, direct.vio,
      [](auto& a, auto& b) {
        return a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs() &&
               a.velocity == b.velocity && a.pose_covariance == b.pose_covariance &&
               a.velocity_covariance == b.velocity_covariance;
      },
      "vio");
  expect_prefix(
      remote.gnss, direct.gnss,
      [](auto& a, auto& b) {
        return a.latitude_deg == b.latitude_deg && a.longitude_deg == b.longitude_deg &&
               a.height_m == b.height_m && a.fix == b.fix && a.satellites == b.satellites &&
               a.covariance == b.covariance;
      },
      "gnss");
  expect_prefix(
      remote.range, direct.range,
      [](auto& a, auto& b) { return a.range_m == b.range_m && a.valid == b.valid; }, "range");
  expect_prefix(
      remote.battery, direct.battery,
      [](auto& a, auto& b) { return a.voltage_v == b.voltage_v && a.current_a == b.current_a; },
      "battery");
  expect_prefix(
      remote.gripper, direct.gripper,
      [](auto& a, auto& b) { return a.magnet_on == b.magnet_on && a.contact == b.contact; },
      "gripper");
  EXPECT_EQ(remote.imu.size(), 2000u);
  // The follower's clock is the newest stamp: the last delivered samples' time.
  EXPECT_GE(r.follower->now(), remote.imu.back().stamp);
  EXPECT_LT(r.follower->now() - remote.imu.back().stamp, 5ms);
  for (std::size_t s = 0; s < RemoteHal::kStreams; ++s) {
    const auto& st = r.remote->stats(static_cast<RemoteHal::Stream>(s));
    EXPECT_EQ(st.lost, 0u) << s;
    EXPECT_EQ(st.dropped, 0u) << s;
  }
}

TEST(RemoteHal, HandlersSeeTheSampleStampAsTheExecutorsTime) {
  Rig r;
  int checked = 0;
  r.remote->on_imu([&](const hal::ImuSample& s) {
    EXPECT_EQ(r.follower->now(), s.stamp);
    ++checked;
  });
  std::vector<Time> ticks;
  auto t = r.follower->every(10ms, [&] { ticks.push_back(r.follower->now()); });
  r.ex.run_for(2s);
  EXPECT_EQ(checked, 400);
  ASSERT_GT(ticks.size(), 190u);
  for (std::size_t i = 0; i < ticks.size(); ++i)
    EXPECT_EQ(ticks[i] - r.follower->first_time(), 10ms * static_cast<int>(i + 1));
}

TEST(RemoteHal, FliesAsSimHalFlies) {
  // The same pilot through a RemoteHal and through a SimHal: commands reach the world before the
  // next physics step either way, so both MAVs fly the same path.
  Rig r;
  const std::vector<Eigen::Vector3d> wps{{0, 0, 4}, {8, 3, 4}, {0, 0, 4}};
  Pilot remote_pilot(*r.remote, wps, true, 3.0);
  Pilot direct_pilot(*r.direct, wps, true, 3.0);
  EXPECT_TRUE(r.remote->armed());  // at once, as SimHal
  double closest = 1e9;
  auto probe = r.ex.every(10ms, [&] {
    closest = std::min(closest, (r.served.mavs()[0].position - Eigen::Vector3d(8, 3, 4)).norm());
  });
  r.ex.run_for(40s);
  EXPECT_TRUE(remote_pilot.done());
  EXPECT_LT(closest, 0.6);
  const MavState& a = r.served.mavs()[0];
  const MavState& b = r.twin.mavs()[0];
  EXPECT_LT((a.position - b.position).norm(), 1e-6);
  EXPECT_EQ(a.armed, b.armed);
  EXPECT_EQ(r.served.events().size(), r.twin.events().size());
  EXPECT_EQ(r.server->stats().actuator_lost, 0u);
  EXPECT_GT(r.server->stats().actuator_received, 500u);  // 30 Hz while flying
}

TEST(RemoteHal, ArmingFollowsTheSimulatedAutopilot) {
  Rig r;
  r.ex.run_for(100ms);
  EXPECT_FALSE(r.remote->armed());
  EXPECT_TRUE(r.remote->arm(true));
  EXPECT_TRUE(r.remote->armed());
  r.ex.run_for(100ms);
  EXPECT_TRUE(r.served.mavs()[0].armed);
  EXPECT_TRUE(r.remote->armed());
  // A crash disarms; the agent sees it within an autopilot period, and arming is refused.
  r.served.mavs()[0].crashed = true;
  r.served.mavs()[0].armed = false;
  r.ex.run_for(100ms);
  EXPECT_FALSE(r.remote->armed());
  EXPECT_FALSE(r.remote->arm(true));
  EXPECT_FALSE(r.remote->armed());
  EXPECT_TRUE(r.remote->arm(false));
  EXPECT_EQ(r.remote->arm_retries(), 0u);
}

TEST(RemoteHal, MagnetAndRtcmReachTheSimulator) {
  Rig r;
  r.remote->set_magnet(true);
  r.ex.run_for(100ms);
  EXPECT_TRUE(r.served.mavs()[0].magnet_on);
  // Corrections through the remote HAL bring the receiver to FIXED, as through a SimHal.
  RtcmBase base(r.served.scenario().base.position, 0, 5, 1, 1);
  base.on_frame([&](std::span<const std::uint8_t> f) { r.remote->send_rtcm(f); });
  base.start(r.ex);
  hal::FixType last = hal::FixType::kNone;
  r.remote->on_gnss([&](const hal::GnssFix& g) { last = g.fix; });
  r.ex.run_for(30s);
  EXPECT_EQ(r.server->hal().fix(), hal::FixType::kFixed);
  EXPECT_EQ(last, hal::FixType::kFixed);
  EXPECT_GT(r.server->stats().rtcm_bytes, 10000u);
  EXPECT_EQ(r.server->hal().rtcm_stats().crc_errors, 0u);
}

TEST(RemoteHal, TheCamerasProgressReachesTheSimulator) {
  Rig r;
  r.ex.run_for(1s);
  EXPECT_EQ(r.server->camera_done_stamp(), std::nullopt);  // no camera yet
  const Time t1 = r.follower->now() - 300ms;
  r.remote->camera_done(t1);
  r.ex.run_for(100ms);
  EXPECT_EQ(r.server->camera_done_stamp(), t1);  // the frame's time, not the sending time
  const std::uint64_t applied = r.server->stats().actuator_received;
  r.remote->camera_done(t1 - 200ms);  // older: not sent
  r.remote->camera_done(t1);          // the same: not sent
  r.ex.run_for(100ms);
  EXPECT_EQ(r.server->stats().actuator_received, applied);
  r.remote->camera_done(t1 + 200ms);
  r.ex.run_for(100ms);
  EXPECT_EQ(r.server->camera_done_stamp(), t1 + 200ms);
  EXPECT_EQ(r.server->stats().actuator_invalid, 0u);
}

// A bus that loses every `nth` message published on channels starting with `prefix`.
class LossyBus final : public Bus {
 public:
  LossyBus(Bus& inner, std::string prefix, int nth)
      : inner_(inner), prefix_(std::move(prefix)), nth_(nth) {}
  bool publish(std::string_view channel, std::span<const std::uint8_t> data) override {
    if (channel.starts_with(prefix_) && ++count_ % nth_ == 0) {
      ++lost_;
      return true;
    }
    return inner_.publish(channel, data);
  }
  Subscription subscribe(std::string pattern, Handler handler) override {
    return inner_.subscribe(std::move(pattern), std::move(handler));
  }
  int lost() const { return lost_; }

 protected:
  void unsubscribe(std::uint64_t) override {}

 private:
  Bus& inner_;
  std::string prefix_;
  int nth_, count_ = 0, lost_ = 0;
};

TEST(RemoteHal, CountsLostMessagesBothWays) {
  LockstepExecutor ex(kT0);
  InProcessBus bus(ex);
  LossyBus lossy_up(bus, "AERIE_SIM_IMU_", 10);
  World world(one_mav());
  world.start(ex);
  HalServer server(world, ex, lossy_up, 1);
  LossyBus lossy_down(bus, "AERIE_SIM_ACTUATOR_", 7);
  SimClockExecutor follower(ex, lossy_down, simulation_roster({1}));
  RemoteHal remote(lossy_down, follower, 1);
  int imu = 0;
  remote.on_imu([&](const hal::ImuSample&) { ++imu; });
  hal::AttitudeThrustCommand idle;
  auto t = follower.every(10ms, [&] { remote.command(idle); });
  ex.run_for(5s);
  const auto& st = remote.stats(RemoteHal::Stream::kImu);
  EXPECT_NEAR(static_cast<double>(st.lost + st.samples), 1000, 1);
  // The last loss may be after the last delivered message: not yet seen as a gap.
  EXPECT_NEAR(static_cast<double>(st.lost), lossy_up.lost(), 1);
  EXPECT_EQ(imu, static_cast<int>(st.samples));
  EXPECT_NEAR(static_cast<double>(server.stats().actuator_lost), lossy_down.lost(), 1);
}

}  // namespace
}  // namespace aerie::sim
