// The simulated HAL's sensors (IMU statistics, RTK fix states driven by RTCM corrections, VIO
// drift, lidar, battery, gripper), the ground truth on the bus, and determinism of whole runs.
#include "sim/sim_hal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/sim_clock_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "protocol/channels.hpp"
#include "protocol/constants.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/simulation_keys.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/pilot.hpp"
#include "sim/rtcm_base.hpp"

namespace aerie::sim {
namespace {

// The simulator's signer (its simulation key), as aerie-sim signs its clock.
const Signer& sim_signer() {
  static const Signer s(aerie_msgs::header_t::SIMULATOR,
                        simulation_key(aerie_msgs::header_t::SIMULATOR));
  return s;
}

Scenario resting(std::uint64_t seed = 1) {
  Scenario s;
  s.seed = seed;
  s.objects.enabled = false;
  s.mavs = {MavStart{1, {0, 0, 0}, 0}};
  return s;
}

struct Stats {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  int n = 0;
  void add(const Eigen::Vector3d& v) {
    sum += v;
    sq += v.cwiseProduct(v);
    ++n;
  }
  Eigen::Vector3d mean() const { return sum / n; }
  Eigen::Vector3d std() const {
    return (sq / n - mean().cwiseProduct(mean())).cwiseMax(0).cwiseSqrt();
  }
};

TEST(SimHal, ImuNoiseAndBiasAtRest) {
  Scenario s = resting();
  s.imu.accel_bias_walk = 0;
  s.imu.gyro_bias_walk = 0;
  LockstepExecutor ex;
  World world(s);
  world.start(ex);
  SimHal hal(world, ex, 1);
  Stats acc, gyr;
  Time last{};
  hal.on_imu([&](const hal::ImuSample& m) {
    if (acc.n > 0) {
      EXPECT_EQ(m.stamp - last, std::chrono::milliseconds(5));
    }
    last = m.stamp;
    acc.add(m.accel);
    gyr.add(m.gyro);
  });
  ex.run_for(std::chrono::seconds(50));
  ASSERT_EQ(acc.n, 10000);
  const Eigen::Vector3d expected_acc = hal.accel_bias() + Eigen::Vector3d(0, 0, kG);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(acc.std()[i], 0.02, 0.02 * 0.05) << i;
    EXPECT_NEAR(gyr.std()[i], 0.002, 0.002 * 0.05) << i;
    EXPECT_NEAR(acc.mean()[i], expected_acc[i], 4 * 0.02 / 100) << i;
    EXPECT_NEAR(gyr.mean()[i], hal.gyro_bias()[i], 4 * 0.002 / 100) << i;
  }
}

TEST(SimHal, ImuBiasRandomWalkHasTheConfiguredSpread) {
  // Over many seeds, the bias after T seconds has variance init^2 + walk^2 * T.
  const double T = 100;
  double sum_sq = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    Scenario s = resting(seed);
    s.imu.accel_bias_std = 0.01;
    s.imu.accel_bias_walk = 0.01;
    LockstepExecutor ex;
    World world(s);
    SimHal hal(world, ex, 1);
    ex.run_for(from_seconds(T));
    sum_sq += hal.accel_bias().squaredNorm();
    n += 3;
  }
  const double expected = 0.01 * 0.01 + 0.01 * 0.01 * T;
  EXPECT_NEAR(sum_sq / n, expected, expected * 0.2);
}

// A world with a hovering-at-rest MAV whose HAL gets the base's RTCM while `link_up`.
struct RtkRig {
  explicit RtkRig(Scenario s = resting())
      : world(std::move(s)), hal(world, ex, 1), base(world.scenario().base.position, 0, 5, 1, 99) {
    base.on_frame([this](std::span<const std::uint8_t> f) {
      if (link_up) hal.send_rtcm(f);
    });
    base.start(ex);
    world.start(ex);
  }
  std::vector<std::string> fix_changes() const {
    std::vector<std::string> out;
    for (const Event& e : world.events())
      if (e.kind == aerie_msgs::sim_event_kind_t::FIX) out.push_back(e.detail);
    return out;
  }
  LockstepExecutor ex;
  World world;
  SimHal hal;
  RtcmBase base;
  bool link_up = true;
};

TEST(SimHal, RtkFixedNoiseHasTheConfiguredStd) {
  RtkRig rig;
  Stats err;
  hal::FixType worst = hal::FixType::kFixed;
  rig.hal.on_gnss([&](const hal::GnssFix& f) {
    if (rig.world.time_s() < 4) return;  // acquiring
    worst = std::min(worst, f.fix);
    const Eigen::Vector3d p =
        rig.world.frame().to_enu({f.latitude_deg, f.longitude_deg, f.height_m});
    err.add(p - rig.world.mavs()[0].position);
    EXPECT_NEAR(f.covariance(0, 0), 0.02 * 0.02, 1e-12);
    EXPECT_NEAR(f.covariance(2, 2), 0.10 * 0.10, 1e-12);
    EXPECT_GE(f.satellites, 14);
  });
  rig.ex.run_for(std::chrono::seconds(1005));
  ASSERT_GE(err.n, 10000);
  EXPECT_EQ(worst, hal::FixType::kFixed);
  EXPECT_NEAR(err.std().x(), 0.02, 0.002);
  EXPECT_NEAR(err.std().y(), 0.02, 0.002);
  EXPECT_NEAR(err.std().z(), 0.10, 0.010);
  EXPECT_NEAR(err.mean().norm(), 0, 0.005);
  EXPECT_EQ(rig.hal.rtcm_stats().crc_errors, 0u);
}

TEST(SimHal, RtkDegradesWhenCorrectionsStopAndRecovers) {
  RtkRig rig;
  std::vector<std::pair<double, hal::FixType>> seen;
  rig.hal.on_gnss([&](const hal::GnssFix& f) {
    if (seen.empty() || seen.back().second != f.fix) seen.push_back({rig.world.time_s(), f.fix});
  });
  rig.ex.run_for(std::chrono::seconds(20));
  EXPECT_EQ(rig.hal.fix(), hal::FixType::kFixed);
  // Corrections stop at t = 20 s; the last frame arrived at 20 s (1 Hz epochs at whole seconds).
  rig.link_up = false;
  rig.ex.run_for(std::chrono::seconds(10));
  EXPECT_EQ(rig.hal.fix(), hal::FixType::kFloat);
  rig.ex.run_for(std::chrono::seconds(30));
  EXPECT_EQ(rig.hal.fix(), hal::FixType::kSingle);
  rig.link_up = true;
  rig.ex.run_for(std::chrono::seconds(10));
  EXPECT_EQ(rig.hal.fix(), hal::FixType::kFixed);
  const std::vector<std::string> expected{"SINGLE->FLOAT", "FLOAT->FIXED",  "FIXED->FLOAT",
                                          "FLOAT->SINGLE", "SINGLE->FLOAT", "FLOAT->FIXED"};
  EXPECT_EQ(rig.fix_changes(), expected);
  // Timing: FLOAT within 5 s (+ one 10 Hz sample) of the last correction, SINGLE after 30 s,
  // FIXED 3 s after corrections resume.
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_NEAR(seen[1].first, 3, 0.15);
  EXPECT_NEAR(seen[2].first, 20 + 5, 0.15);
  EXPECT_NEAR(seen[3].first, 20 + 30, 0.15);
  EXPECT_NEAR(seen[4].first, 61, 0.15);
  EXPECT_NEAR(seen[5].first, 61 + 3, 0.15);
}

TEST(SimHal, GnssOutageReportsNoFix) {
  Scenario s = resting();
  s.gnss.outages = {Outage{10, 5}};
  RtkRig rig(s);
  int none = 0;
  rig.hal.on_gnss([&](const hal::GnssFix& f) { none += f.fix == hal::FixType::kNone ? 1 : 0; });
  rig.ex.run_for(std::chrono::seconds(20));
  EXPECT_NEAR(none, 50, 1);
  EXPECT_EQ(rig.hal.fix(), hal::FixType::kFixed);
}

TEST(SimHal, CorruptedRtcmDoesNotKeepTheFix) {
  RtkRig rig;
  rig.base.on_frame([&](std::span<const std::uint8_t> f) {
    std::vector<std::uint8_t> bad(f.begin(), f.end());
    bad[bad.size() / 2] ^= 0x10;
    rig.hal.send_rtcm(bad);
  });
  rig.ex.run_for(std::chrono::seconds(20));
  EXPECT_EQ(rig.hal.fix(), hal::FixType::kSingle);
  EXPECT_GT(rig.hal.rtcm_stats().crc_errors, 0u);
}

TEST(SimHal, VioDriftsInFlightAndIsLocallyAccurate) {
  Scenario s = resting();
  s.mavs[0].position = {0, 0, 10};
  s.vio.yaw_drift = 0.01;
  LockstepExecutor ex;
  World world(s);
  world.start(ex);
  SimHal hal(world, ex, 1);
  int n = 0;
  double max_local = 0;
  Eigen::Vector3d prev_odom, prev_true;
  hal.on_odometry([&](const hal::VioOdometry& o) {
    const Eigen::Vector3d truth = world.mavs()[0].position;
    if (n++ > 0) {
      const double d = ((o.position - prev_odom).norm() - (truth - prev_true).norm());
      max_local = std::max(max_local, std::abs(d));
    }
    prev_odom = o.position;
    prev_true = truth;
  });
  ASSERT_TRUE(hal.arm(true));
  hal::AttitudeThrustCommand hover;
  hover.thrust_mps2 = kG;
  hover.pitch_rad = 0.02;  // drift slowly forward
  hal.command(hover);
  ex.run_for(std::chrono::seconds(300));
  EXPECT_NEAR(n, 300 * 30, 2);
  EXPECT_LT(max_local, 0.1);  // frame-to-frame motion is accurate
  EXPECT_GT(hal.vio_position_offset().norm(), 0.02);
  EXPECT_GT(std::abs(hal.vio_yaw_offset()), 0.005);
}

TEST(SimHal, LidarBatteryGripper) {
  Scenario s = resting();
  s.mavs[0].position = {0, 0, 5};
  LockstepExecutor ex;
  World world(s);
  world.start(ex);
  SimHal hal(world, ex, 1);
  ASSERT_TRUE(hal.arm(true));
  hal::AttitudeThrustCommand c;
  c.thrust_mps2 = kG;
  hal.command(c);
  Stats range;
  int batteries = 0, contacts = 0, gripper = 0;
  double last_v = 1e9;
  hal.on_range([&](const hal::RangeSample& r) {
    ASSERT_TRUE(r.valid);
    range.add(Eigen::Vector3d::Constant(r.range_m));
  });
  hal.on_battery([&](const hal::BatterySample& b) {
    ++batteries;
    last_v = b.voltage_v;
    EXPECT_GT(b.current_a, 20);
  });
  hal.on_gripper([&](const hal::GripperState& g) {
    ++gripper;
    contacts += g.contact ? 1 : 0;
    EXPECT_TRUE(g.magnet_on);
  });
  hal.set_magnet(true);
  ex.run_for(std::chrono::seconds(10));
  EXPECT_NEAR(range.mean().x(), 5, 0.01);
  EXPECT_NEAR(range.std().x(), 0.02, 0.003);
  EXPECT_EQ(batteries, 100);
  EXPECT_LT(last_v, 16.8);
  EXPECT_EQ(gripper, 500);
  EXPECT_EQ(contacts, 0);  // nothing under the pad: the Hall sensors see nothing
}

TEST(SimHal, PublishesGroundTruthAndClock) {
  Scenario s;
  LockstepExecutor ex;
  InProcessBus bus(ex);
  World world(s);
  world.start(ex);
  WorldPublisher pub(world, bus, ex, sim_signer(), 0);
  int truths = 0, clocks = 0;
  std::size_t bodies = 0;
  auto a = subscribe<aerie_msgs::sim_ground_truth_t>(
      bus, std::string(channels::kSimGroundTruth),
      [&](const aerie_msgs::sim_ground_truth_t& m, std::string_view) {
        ++truths;
        bodies = m.bodies.size();
      });
  auto b =
      subscribe<aerie_msgs::sim_clock_t>(bus, std::string(channels::kSimClock),
                                         [&](const aerie_msgs::sim_clock_t& m, std::string_view) {
                                           // The world's time after its last completed step: at
                                           // most one physics step behind.
                                           EXPECT_LE(m.header.utime - m.sim_utime, 2500);
                                           EXPECT_GE(m.header.utime - m.sim_utime, 0);
                                           ++clocks;
                                         });
  ex.run_for(std::chrono::seconds(2));
  EXPECT_NEAR(truths, 100, 1);
  EXPECT_NEAR(clocks, 21, 1);
  EXPECT_EQ(bodies, 1u + 1 + 10 + 6 + 3);
}

TEST(SimHal, PublishesEveryWorldEventBeforeTheNextClock) {
  using K = aerie_msgs::sim_event_kind_t;
  Scenario s;
  LockstepExecutor ex;
  InProcessBus bus(ex);
  World world(s);
  world.start(ex);
  WorldPublisher pub(world, bus, ex, sim_signer(), 0);
  std::vector<aerie_msgs::sim_event_t> got;
  auto sub = subscribe<aerie_msgs::sim_event_t>(
      bus, std::string(channels::kSimEvent),
      [&](const aerie_msgs::sim_event_t& m, std::string_view) { got.push_back(m); });
  ex.run_for(std::chrono::milliseconds(500));
  world.log({world.time_s(), K::COLLISION, 1, 2, 0.75, ""});
  world.log({world.time_s(), K::CRASH, 2, 0, 4.5, "ground"});
  world.log({world.time_s(), K::COLLISION, 2, 3, 0.5, ""});
  ex.run_for(std::chrono::milliseconds(150));  // one clock period (10 Hz) and a bit
  ASSERT_EQ(got.size(), world.events().size());
  const std::size_t first = got.size() - 3;
  EXPECT_EQ(got[first].kind.value, K::COLLISION);
  EXPECT_EQ(got[first].kind_count, 1);
  EXPECT_EQ(got[first].body, 1);
  EXPECT_EQ(got[first].other, 2);
  EXPECT_DOUBLE_EQ(got[first].value, 0.75);
  EXPECT_EQ(got[first + 1].kind.value, K::CRASH);
  EXPECT_EQ(got[first + 1].detail, "ground");
  EXPECT_EQ(got[first + 1].kind_count, world.event_count(K::CRASH));
  EXPECT_EQ(got[first + 2].kind_count, 2);
  EXPECT_EQ(got.back().header.seq, static_cast<std::int64_t>(got.size()));
  EXPECT_EQ(got.back().header.sender, aerie_msgs::header_t::SIMULATOR);
}

// A 3-MAV Challenge 3 mission in lockstep: take off, cross paths, land; returns the event log.
std::string mission_log(std::uint64_t seed) {
  Scenario s = Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.seed = seed;
  LockstepExecutor ex;
  World world(s);
  world.start(ex);
  RtcmBase base(s.base.position, s.base.station_id, 5, 1, hal::derive_seed(seed, 50));
  std::vector<std::unique_ptr<SimHal>> hals;
  std::vector<std::unique_ptr<Pilot>> pilots;
  for (const MavStart& m : s.mavs) hals.push_back(std::make_unique<SimHal>(world, ex, m.id));
  base.on_frame([&](std::span<const std::uint8_t> f) {
    for (auto& h : hals) h->send_rtcm(f);
  });
  base.start(ex);
  for (std::size_t i = 0; i < hals.size(); ++i) {
    const Eigen::Vector3d p = s.mavs[i].position;
    const double alt = 4 + static_cast<double>(i);
    pilots.push_back(
        std::make_unique<Pilot>(*hals[i],
                                std::vector<Eigen::Vector3d>{p + Eigen::Vector3d(0, 0, alt),
                                                             {-p.x() * 0.2, 10, alt},
                                                             p + Eigen::Vector3d(0, 0, alt)},
                                true, 3.0));
  }
  ex.run_for(std::chrono::seconds(120));
  std::ostringstream out;
  world.write_log(out);
  for (const MavState& m : world.mavs())
    out << m.id << " " << m.position.transpose() << " " << m.charge_ah << "\n";
  return out.str();
}

TEST(SimDeterminism, SameSeedSameLogDifferentSeedDiffers) {
  const std::string a = mission_log(5), b = mission_log(5), c = mission_log(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a.find("takeoff"), std::string::npos) << a;
  EXPECT_NE(a.find("landed"), std::string::npos) << a;
  EXPECT_NE(a.find("FLOAT->FIXED"), std::string::npos) << a;
  EXPECT_EQ(a.find("crash"), std::string::npos) << a;
}

}  // namespace
}  // namespace aerie::sim

namespace aerie::sim {
namespace {

TEST(SimLockstepRig, ThreeMavsGetFixesAndTruthOnTheBus) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  LockstepRig rig(Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml"), ex, bus);
  int truths = 0;
  auto sub = subscribe<aerie_msgs::sim_ground_truth_t>(
      bus, std::string(channels::kSimGroundTruth),
      [&](const aerie_msgs::sim_ground_truth_t&, std::string_view) { ++truths; });
  std::vector<std::unique_ptr<Pilot>> pilots;
  for (int id : {1, 2, 3})
    pilots.push_back(std::make_unique<Pilot>(
        rig.hal(id), std::vector<Eigen::Vector3d>{rig.world().mav(id)->position +
                                                  Eigen::Vector3d(0, 0, 3.0 + id)}));
  ex.run_for(std::chrono::seconds(20));
  for (int id : {1, 2, 3}) {
    EXPECT_EQ(rig.hal(id).fix(), hal::FixType::kFixed);
    // Target: the launch point (body origin on the legs) plus 3 + id metres.
    EXPECT_NEAR(rig.world().mav(id)->position.z(), 0.35 + 3.0 + id, 0.3) << id;
  }
  EXPECT_NEAR(truths, 1000, 2);
  rig.rtcm_link_up = false;
  ex.run_for(std::chrono::seconds(6));
  for (int id : {1, 2, 3}) EXPECT_EQ(rig.hal(id).fix(), hal::FixType::kFloat);
}

}  // namespace
}  // namespace aerie::sim
