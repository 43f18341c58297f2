// The ESKF in lockstep with the simulator rig: the stand-in pilot flies a lawnmower on VIO,
// the estimator runs on the same HAL, and only the test reads the world's ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <memory>
#include <vector>

#include "agent/estimation/estimator_node.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/pilot.hpp"

namespace aerie::estimation {
namespace {

using namespace std::chrono_literals;

// Forwards to a SimHal; fans odometry out to a second subscriber (the pilot) and can hold GNSS
// fixes back by `gnss_delay` (released at the next IMU sample due) to exercise delayed updates.
class TeeHal final : public hal::Hal {
 public:
  TeeHal(hal::Hal& inner, Executor& ex) : inner_(inner), ex_(ex) {}
  void on_imu(Handler<hal::ImuSample> h) override {
    imu_ = std::move(h);
    inner_.on_imu([this](const hal::ImuSample& s) {
      while (!held_.empty() && held_.front().stamp + gnss_delay <= ex_.now()) {
        const hal::GnssFix g = held_.front();
        held_.pop_front();
        if (gnss_) gnss_(g);
      }
      if (imu_) imu_(s);
    });
  }
  void on_odometry(Handler<hal::VioOdometry> h) override {
    if (!odom_a_)
      odom_a_ = std::move(h);
    else
      odom_b_ = std::move(h);
    inner_.on_odometry([this](const hal::VioOdometry& o) {
      if (odom_a_) odom_a_(o);
      if (odom_b_) odom_b_(o);
    });
  }
  void on_gnss(Handler<hal::GnssFix> h) override {
    gnss_ = std::move(h);
    inner_.on_gnss([this](const hal::GnssFix& g0) {
      hal::GnssFix g = g0;
      if (corrupt && corrupt(g.stamp)) g.latitude_deg += 3.0 / 111e3;  // ~3 m north, still FIXED
      if (gnss_delay == Duration{}) {
        if (gnss_) gnss_(g);
      } else {
        held_.push_back(g);
      }
    });
  }
  void on_range(Handler<hal::RangeSample> h) override { inner_.on_range(std::move(h)); }
  void on_battery(Handler<hal::BatterySample> h) override { inner_.on_battery(std::move(h)); }
  void on_gripper(Handler<hal::GripperState> h) override { inner_.on_gripper(std::move(h)); }
  void send_rtcm(std::span<const std::uint8_t> b) override { inner_.send_rtcm(b); }
  void command(const hal::AttitudeThrustCommand& c) override { inner_.command(c); }
  bool arm(bool a) override { return inner_.arm(a); }
  bool armed() const override { return inner_.armed(); }
  void set_magnet(bool on) override { inner_.set_magnet(on); }

  Duration gnss_delay{};
  std::function<bool(Time)> corrupt;  // fixes for which it returns true are outliers

 private:
  hal::Hal& inner_;
  Executor& ex_;
  Handler<hal::ImuSample> imu_;
  Handler<hal::VioOdometry> odom_a_, odom_b_;
  Handler<hal::GnssFix> gnss_;
  std::deque<hal::GnssFix> held_;
};

// A lawnmower in odom around MAV 1's launch point: climb to 5 m, 80 m lanes 8 m apart.
std::vector<Eigen::Vector3d> lawnmower(const Eigen::Vector3d& start) {
  std::vector<Eigen::Vector3d> w{start + Eigen::Vector3d(0, 0, 5)};
  for (int k = 0; k < 8; ++k) {
    const double y = start.y() + 8.0 * k;
    const double x0 = k % 2 == 0 ? start.x() : start.x() + 80, x1 = k % 2 == 0 ? x0 + 80 : x0 - 80;
    w.push_back({x0, y, 5});
    w.push_back({x1, y, 5});
  }
  return w;
}

struct Sample {
  double t;               // [s] since the rig started
  Eigen::Vector3d error;  // estimate - truth [m]
  hal::FixType fix;
  bool flying;
  double horizontal_std;  // [m] the filter's own
};

struct Flight {
  std::vector<Sample> samples;
  std::vector<Eigen::Vector3d> estimates;  // at 1 Hz, for determinism
  PreflightResult preflight_before_fix, preflight_at_takeoff;
  Stats stats;
  long estimates_count = 0;
  std::size_t waypoints_reached = 0;
  double path_m = 0;  // true horizontal distance flown
};

struct FlightOptions {
  std::uint64_t seed = 1;
  double flight_s = 300;
  std::optional<double> outage_start_s;  // after take-off
  double outage_s = 60;
  Duration gnss_delay{};
  // Every `outlier_every`-th fix after take-off is moved ~3 m (0: none).
  int outlier_every = 0;
  EskfConfig config{};
};

Flight fly(const FlightOptions& opt) {
  sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.seed = opt.seed;
  LockstepExecutor ex;
  InProcessBus bus(ex);
  sim::LockstepRig rig(std::move(s), ex, bus);
  TeeHal tee(rig.hal(1), ex);
  tee.gnss_delay = opt.gnss_delay;
  int gnss_count = 0;
  bool flying = false;
  if (opt.outlier_every > 0)
    tee.corrupt = [&](Time) { return flying && ++gnss_count % opt.outlier_every == 0; };
  EstimatorNode node(tee, ex, LocalFrame(rig.world().scenario().origin), opt.config);
  const Time t0 = ex.now();
  Flight f;
  Eigen::Vector3d last_truth = Eigen::Vector3d::Zero();
  node.on_estimate = [&](const Estimate& e) {
    ++f.estimates_count;
    const sim::MavState& m = *rig.world().mav(1);
    if (!f.samples.empty()) f.path_m += (m.position - last_truth).head<2>().norm();
    last_truth = m.position;
    f.samples.push_back({to_seconds(e.stamp - t0), e.position - m.position, node.fix(), flying,
                         std::sqrt(e.position_cov(0, 0) + e.position_cov(1, 1))});
  };
  ex.run_for(1s);
  f.preflight_before_fix = node.preflight();
  ex.run_for(19s);  // corrections flow: FIXED after a few seconds; biases settle on the ground
  f.preflight_at_takeoff = node.preflight();
  flying = true;
  sim::Pilot pilot(tee, lawnmower(rig.world().mav(1)->position), false, 2.0);
  auto one_hz = ex.every(1s, [&] {
    if (node.latest()) f.estimates.push_back(node.latest()->position);
  });
  if (opt.outage_start_s) {
    ex.run_for(from_seconds(*opt.outage_start_s));
    rig.rtcm_link_up = false;
    ex.run_for(from_seconds(opt.outage_s));
    rig.rtcm_link_up = true;
    ex.run_for(from_seconds(opt.flight_s - *opt.outage_start_s - opt.outage_s));
  } else {
    ex.run_for(from_seconds(opt.flight_s));
  }
  f.stats = node.filter().stats();
  f.waypoints_reached = pilot.reached();
  return f;
}

FlightOptions options(std::uint64_t seed, double flight_s, Duration gnss_delay = {}) {
  FlightOptions o;
  o.seed = seed;
  o.flight_s = flight_s;
  o.gnss_delay = gnss_delay;
  return o;
}

struct Rmse {
  double horizontal = 0, vertical = 0;
};

Rmse rmse(const std::vector<Sample>& v, double from_s, double to_s) {
  double h = 0, z = 0;
  long n = 0;
  for (const Sample& s : v)
    if (s.flying && s.t >= from_s && s.t <= to_s) {
      h += s.error.head<2>().squaredNorm();
      z += s.error.z() * s.error.z();
      ++n;
    }
  return {std::sqrt(h / std::max(1L, n)), std::sqrt(z / std::max(1L, n))};
}

TEST(Eskf, RtkFixedFiveMinuteLawnmowerMeetsRmse) {
  const Flight f = fly({});
  const Rmse r = rmse(f.samples, 20, 320);
  RecordProperty("rmse_horizontal_m", std::to_string(r.horizontal));
  RecordProperty("rmse_vertical_m", std::to_string(r.vertical));
  std::printf(
      "RTK fixed 300 s: horizontal RMSE %.4f m, vertical RMSE %.4f m; %ld estimates "
      "(%.1f Hz); vio %ld/%ld rejected, rtk %ld fused %ld rejected\n",
      r.horizontal, r.vertical, f.estimates_count, f.estimates_count / 320.0, f.stats.vio_fused,
      f.stats.vio_rejected, f.stats.rtk_fused, f.stats.rtk_rejected);
  std::printf("flew %.0f m through %zu waypoints\n", f.path_m, f.waypoints_reached);
  EXPECT_GT(f.path_m, 500);
  EXPECT_GE(f.waypoints_reached, 10u);
  EXPECT_LE(r.horizontal, 0.05);
  EXPECT_LE(r.vertical, 0.10);
  EXPECT_GE(f.estimates_count / 320.0, 100.0);
  EXPECT_TRUE(f.preflight_at_takeoff.ok) << f.preflight_at_takeoff.reason;
}

TEST(Eskf, SixtySecondRtkOutageStaysBelowOneMetreAndRecoversWithoutJump) {
  FlightOptions o;
  o.flight_s = 200;
  o.outage_start_s = 60;
  if (std::getenv("AERIE_ESKF_NO_RAMP")) o.config.fix_return_scale = 1;  // for comparison
  const Flight f = fly(o);
  const double cut = 20 + 60, back = cut + 60;
  double max_err = 0, max_step = 0, max_1s = 0;
  double first_fixed_after = -1;
  for (std::size_t i = 1; i < f.samples.size(); ++i) {
    const Sample& s = f.samples[i];
    if (s.t >= cut && s.t <= back + 30) max_err = std::max(max_err, s.error.norm());
    if (s.t >= back && first_fixed_after < 0 && s.fix == hal::FixType::kFixed)
      first_fixed_after = s.t;
  }
  ASSERT_GT(first_fixed_after, 0) << "the fix never returned";
  // The covariance grows while RTK is lost and shrinks again once it is back.
  auto std_at = [&](double t) {
    for (const Sample& s : f.samples)
      if (s.t >= t) return s.horizontal_std;
    return 0.0;
  };
  std::printf("horizontal std: %.3f m before the cut, %.3f m at the end of it, %.3f m 20 s after\n",
              std_at(cut - 1), std_at(first_fixed_after - 0.1), std_at(first_fixed_after + 20));
  EXPECT_GT(std_at(first_fixed_after - 0.1), 2 * std_at(cut - 1));
  EXPECT_LT(std_at(first_fixed_after + 20), std_at(first_fixed_after - 0.1));
  // Jump: change of the estimate's error across the return of the fix, sample to sample and
  // over any 1 s window, from 1 s before the fix returns to 20 s after.
  for (std::size_t i = 1; i < f.samples.size(); ++i) {
    const Sample& s = f.samples[i];
    if (s.t < first_fixed_after - 1 || s.t > first_fixed_after + 20) continue;
    max_step = std::max(max_step, (s.error - f.samples[i - 1].error).norm());
    for (std::size_t j = i; j < f.samples.size() && f.samples[j].t <= s.t + 1.0; ++j)
      max_1s = std::max(max_1s, (f.samples[j].error - s.error).norm());
  }
  const Rmse after = rmse(f.samples, first_fixed_after + 20, 220);
  std::printf(
      "60 s RTK outage: max error %.3f m; fix back at %.1f s; max error step %.4f m, "
      "max change over 1 s %.3f m; RMSE after h %.4f v %.4f m; forced %ld\n",
      max_err, first_fixed_after, max_step, max_1s, after.horizontal, after.vertical,
      f.stats.rtk_forced);
  EXPECT_LT(max_err, 1.0);
  EXPECT_LT(max_1s, 0.2);
  EXPECT_LE(after.horizontal, 0.05);
}

TEST(Eskf, PreflightRefusesWithoutRtkFix) {
  const Flight f = fly(options(1, 1));
  EXPECT_FALSE(f.preflight_before_fix.ok);
  EXPECT_NE(f.preflight_before_fix.reason.find("RTK not FIXED"), std::string::npos)
      << f.preflight_before_fix.reason;
  EXPECT_TRUE(f.preflight_at_takeoff.ok) << f.preflight_at_takeoff.reason;
}

// Every second on the ground: refused with a reason until FIXED, the biases and the VIO/RTK
// agreement are good, then accepted.
TEST(Eskf, PreflightReasonsOnTheGround) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  sim::LockstepRig rig(sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml"), ex, bus);
  EstimatorNode node(rig.hal(1), ex, LocalFrame(rig.world().scenario().origin));
  std::vector<std::string> reasons;
  for (int s = 0; s < 20; ++s) {
    ex.run_for(1s);
    const PreflightResult r = node.preflight();
    reasons.push_back(r.ok ? "ok" : r.reason);
    std::printf("t=%2d s fix %d: %s\n", s + 1, static_cast<int>(node.fix()),
                reasons.back().c_str());
  }
  EXPECT_NE(reasons.front().find("RTK not FIXED"), std::string::npos) << reasons.front();
  EXPECT_EQ(reasons.back(), "ok");
  const Estimate& e = *node.latest();
  const Eigen::Vector3d ba = e.accel_bias - rig.hal(1).accel_bias(),
                        bg = e.gyro_bias - rig.hal(1).gyro_bias();
  std::printf("bias error after 20 s: accel %.4f %.4f %.4f m/s^2, gyro %.5f %.5f %.5f rad/s\n",
              ba.x(), ba.y(), ba.z(), bg.x(), bg.y(), bg.z());
  EXPECT_LT(ba.norm(), 0.05);
  EXPECT_LT(bg.norm(), 0.002);
  // Once FIXED, still refused for a while (too few fixes, biases) before it is accepted.
  const auto first_fixed = std::find_if(reasons.begin(), reasons.end(), [](const std::string& r) {
    return r.find("RTK not FIXED") == std::string::npos;
  });
  ASSERT_NE(first_fixed, reasons.end());
  EXPECT_NE(*first_fixed, "ok");
}

TEST(Eskf, SameSeedSameEstimate) {
  const Flight a = fly(options(3, 30)), b = fly(options(3, 30)), c = fly(options(4, 30));
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  ASSERT_FALSE(a.estimates.empty());
  for (std::size_t i = 0; i < a.estimates.size(); ++i) EXPECT_EQ(a.estimates[i], b.estimates[i]);
  EXPECT_NE(a.estimates.back(), c.estimates.back());
}

TEST(Eskf, RtkOutliersAreGatedOut) {
  FlightOptions o = options(1, 60);
  o.outlier_every = 7;  // ~1.4 outliers/s, isolated
  const Flight f = fly(o);
  const Rmse r = rmse(f.samples, 20, 80);
  double max_err = 0;
  for (const Sample& s : f.samples)
    if (s.flying) max_err = std::max(max_err, s.error.norm());
  std::printf("3 m RTK outliers: %ld rejected, %ld forced; RMSE h %.4f v %.4f m, max %.3f m\n",
              f.stats.rtk_rejected, f.stats.rtk_forced, r.horizontal, r.vertical, max_err);
  EXPECT_GE(f.stats.rtk_rejected, 80);
  EXPECT_EQ(f.stats.rtk_forced, 0);
  EXPECT_LE(r.horizontal, 0.05);
  EXPECT_LT(max_err, 0.2);
}

TEST(Eskf, DelayedRtkIsReplayedAndStillMeetsRmse) {
  const Flight f = fly(options(1, 60, 150ms));
  const Rmse r = rmse(f.samples, 20, 80);
  std::printf(
      "RTK delayed 150 ms: horizontal RMSE %.4f m, vertical %.4f m; %ld delayed, %ld too "
      "old\n",
      r.horizontal, r.vertical, f.stats.delayed, f.stats.too_old);
  EXPECT_GT(f.stats.delayed, 500);
  EXPECT_EQ(f.stats.too_old, 0);
  EXPECT_LE(r.horizontal, 0.05);
  EXPECT_LE(r.vertical, 0.10);
}

}  // namespace
}  // namespace aerie::estimation
