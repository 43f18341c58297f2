// The tracking controller: its box QP and MPC pieces in isolation, then in lockstep SIL with the
// simulator rig (controller on the ESKF estimate, errors measured against world truth).
#include "agent/control/tracking_controller.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "protocol/constants.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "sim/lockstep_rig.hpp"
#include "tests/agent/flight_rig.hpp"

namespace aerie::control {
namespace {

using namespace std::chrono_literals;
using testing::Flyer;
using testing::RampTrajectory;

double kkt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lb,
           const Eigen::VectorXd& ub, const Eigen::VectorXd& u) {
  const Eigen::VectorXd grad = H * u + g;
  double worst = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    EXPECT_GE(u(i), lb(i) - 1e-12);
    EXPECT_LE(u(i), ub(i) + 1e-12);
    if (u(i) <= lb(i) + 1e-12)
      worst = std::max(worst, -grad(i));
    else if (u(i) >= ub(i) - 1e-12)
      worst = std::max(worst, grad(i));
    else
      worst = std::max(worst, std::abs(grad(i)));
  }
  return worst;
}

TEST(BoxQp, RandomProblemsSatisfyKkt) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 1);
  int bound_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int dim = 1 + trial % 20;
    Eigen::MatrixXd M(dim, dim);
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j) M(i, j) = n(rng);
    // Ill-conditioned on purpose for some: M M' + small ridge.
    const Eigen::MatrixXd H =
        M * M.transpose() + (trial % 3 == 0 ? 1e-3 : 1.0) * Eigen::MatrixXd::Identity(dim, dim);
    Eigen::VectorXd g(dim), lb(dim), ub(dim);
    for (int i = 0; i < dim; ++i) {
      g(i) = 5 * n(rng);
      lb(i) = -std::abs(n(rng));
      ub(i) = std::abs(n(rng));
    }
    const Eigen::VectorXd u = solve_box_qp(H, g, lb, ub);
    EXPECT_LE(kkt(H, g, lb, ub, u), 1e-6) << "trial " << trial;
    for (int i = 0; i < dim; ++i) bound_active += (u(i) == lb(i) || u(i) == ub(i));
  }
  EXPECT_GT(bound_active, 100);  // the test does exercise the constraints
}

TEST(BoxQp, UnconstrainedOptimumWhenInside) {
  Eigen::Matrix2d H;
  H << 2, 0.5, 0.5, 1;
  const Eigen::Vector2d g(-1, 0.3);
  const Eigen::VectorXd u =
      solve_box_qp(H, g, Eigen::Vector2d::Constant(-10), Eigen::Vector2d::Constant(10));
  EXPECT_LT((u - H.ldlt().solve(-g)).norm(), 1e-12);
}

TEST(AxisMpc, HoldsAReferenceItStartsOnAndRejectsAKnownDisturbance) {
  const ControllerConfig c;
  Eigen::Matrix3d A;
  A << 0, 1, 0, 0, -c.drag, 1, 0, 0, -1 / c.pitch_time_constant;
  const AxisMpc mpc(A, Eigen::Vector3d(0, 0, 1 / c.pitch_time_constant), Eigen::Vector3d(0, 1, 0),
                    Eigen::Vector3d(30, 4, 0), 1.0, 0.1, 20);
  // Steady flight at 2 m/s with a 0.4 m/s^2 disturbance: the input that keeps it is
  // drag * v - d, and the MPC asks exactly for it.
  const double v = 2, d = 0.4, u_keep = c.drag * v - d;
  Eigen::MatrixXd xr(20, 3);
  for (int k = 0; k < 20; ++k) xr.row(k) << v * 0.1 * (k + 1), v, u_keep;
  const Eigen::VectorXd U =
      mpc.solve(Eigen::Vector3d(0, v, u_keep), d, xr, Eigen::VectorXd::Constant(20, u_keep), -3, 3);
  EXPECT_NEAR(U(0), u_keep, 1e-9);
  EXPECT_NEAR(U(19), u_keep, 1e-9);
  // A 1 m step: the first input is towards the reference and within the box.
  xr.col(0).array() += 1;
  const Eigen::VectorXd S =
      mpc.solve(Eigen::Vector3d(0, v, u_keep), d, xr, Eigen::VectorXd::Constant(20, u_keep), -3, 3);
  EXPECT_GT(S(0), u_keep + 0.5);
  EXPECT_LE(S.maxCoeff(), 3 + 1e-12);
}

TEST(TrackingController, SignConventionsAndFrames) {
  TrackingController ctl;
  estimation::Estimate est;
  est.odom_yaw = 0.3;
  // Heading 90 deg in enu (facing north); a reference 1 m north and 1 m west.
  est.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  navigation::Setpoint sp;
  sp.position = Eigen::Vector3d(-1, 1, 0);
  sp.yaw = M_PI / 2;
  const std::vector<navigation::Setpoint> ref(21, sp);
  const hal::AttitudeThrustCommand cmd = ctl.update(est, ref, 0.01);
  // North is forward: positive pitch. West is left: negative roll (positive roll goes right).
  EXPECT_GT(cmd.pitch_rad, 0.05);
  EXPECT_LT(cmd.roll_rad, -0.05);
  ASSERT_TRUE(cmd.yaw_rad.has_value());
  EXPECT_NEAR(*cmd.yaw_rad, M_PI / 2 + 0.3, 1e-12);
  EXPECT_GE(cmd.thrust_mps2, kG);
  EXPECT_LE(std::abs(cmd.pitch_rad), ctl.config().tilt_limit_rad + 1e-12);
  EXPECT_LE(std::abs(cmd.roll_rad), ctl.config().tilt_limit_rad + 1e-12);
}

struct Tracking {
  double rmse_3d = 0, rmse_h = 0, rmse_z = 0, max_h = 0;
  long samples = 0;
  double path_m = 0;
  int collisions = 0, crashes = 0;
  double wall_s = 0;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  double update_us = 0;  // [us] mean wall time of one controller update
};

// `mismatch`: the simulated autopilot differs from the controller's model (gains, time
// constants, drag): the observer has to absorb it.
Tracking fly_lawnmower(std::uint64_t seed, double wind_speed, double gust_std, double yaw = 0,
                       bool mismatch = false) {
  const auto wall0 = std::chrono::steady_clock::now();
  sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.seed = seed;
  s.objects.enabled = false;
  s.mavs = {sim::MavStart{1, Eigen::Vector3d(-30, -20, 0), 0}};
  s.wind.mean_mps = Eigen::Vector3d(0.8, 0.6, 0) * wind_speed;  // from the south-west
  s.wind.gust_std_mps = gust_std;
  if (mismatch) {
    s.mav.roll_gain = 0.68;    // model 0.75
    s.mav.pitch_gain = 0.86;   // model 0.78
    s.mav.roll_tau_s = 0.30;   // model 0.257
    s.mav.pitch_tau_s = 0.22;  // model 0.259
    s.mav.drag = 0.05;         // model 0.01: 5 m/s wind -> 0.25 m/s^2
  }
  LockstepExecutor ex;
  InProcessBus bus(ex);
  sim::LockstepRig rig(std::move(s), ex, bus);
  Flyer flyer(rig.hal(1), ex, rig.world().frame());
  const Time t0 = ex.now();
  ex.run_for(20s);  // RTK fix and biases on the ground
  const Eigen::Vector3d ground = rig.world().mav(1)->position;
  // Legs of 20..40 m (varying), 6 m apart.
  std::vector<Eigen::Vector3d> w{ground, Eigen::Vector3d(ground.x(), ground.y(), 5)};
  const double legs[] = {30, 40, 20, 35, 25, 40};
  double x = ground.x(), y = ground.y();
  for (int k = 0; k < 6; ++k) {
    if (k > 0) {
      y += 6;
      w.push_back({x, y, 5});
    }
    x += (k % 2 == 0 ? 1 : -1) * legs[k];
    w.push_back({x, y, 5});
  }
  const double t_start = 20.5;
  const RampTrajectory traj(w, 2.0, 4.0, t_start, yaw);
  const double t_measure = t_start + traj.duration(5 - ground.z()) + 2.0;  // after the climb
  Tracking r;
  double h2 = 0, z2 = 0;
  Eigen::Vector3d last = ground;
  flyer.on_control = [&](const estimation::Estimate& e, const navigation::Setpoint& sp) {
    const double t = to_seconds(e.stamp - t0);
    const sim::MavState& m = *rig.world().mav(1);
    r.path_m += (m.position - last).norm();
    last = m.position;
    if (t < t_measure || t > traj.end() + 2) return;
    const Eigen::Vector3d err = m.position - sp.position;
    h2 += err.head<2>().squaredNorm();
    z2 += err.z() * err.z();
    r.max_h = std::max(r.max_h, err.head<2>().norm());
    ++r.samples;
  };
  flyer.take_off([&](Time t) { return traj.at(to_seconds(t - t0)); });
  ex.run_for(from_seconds(traj.end() + 3 - 20));
  const double n = std::max(1L, r.samples);
  r.rmse_h = std::sqrt(h2 / n);
  r.rmse_z = std::sqrt(z2 / n);
  r.rmse_3d = std::sqrt((h2 + z2) / n);
  for (const sim::Event& ev : rig.world().events()) {
    r.collisions += ev.kind == aerie_msgs::sim_event_kind_t::COLLISION;
    r.crashes += ev.kind == aerie_msgs::sim_event_kind_t::CRASH;
  }
  r.final_position = rig.world().mav(1)->position;
  r.update_us = 1e6 * flyer.update_wall_s / std::max(1L, flyer.updates);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

TEST(TrackingController, LawnmowerInFiveMetrePerSecondWindMeetsRmse) {
  const Tracking r = fly_lawnmower(1, 5.0, 1.5);
  std::printf(
      "lawnmower 2 m/s 4 m/s^2, wind 5 m/s + 1.5 m/s gusts: RMSE 3d %.4f m (horizontal %.4f, "
      "vertical %.4f), max horizontal %.3f m, %ld samples, %.0f m flown, wall %.2f s, "
      "%.1f us per controller update\n",
      r.rmse_3d, r.rmse_h, r.rmse_z, r.max_h, r.samples, r.path_m, r.wall_s, r.update_us);
  RecordProperty("rmse_3d_m", std::to_string(r.rmse_3d));
  RecordProperty("rmse_horizontal_m", std::to_string(r.rmse_h));
  RecordProperty("max_horizontal_m", std::to_string(r.max_h));
  EXPECT_GT(r.path_m, 200);
  EXPECT_GT(r.samples, 8000);
  EXPECT_LE(r.rmse_3d, 0.15);
  EXPECT_EQ(r.crashes, 0);
}

TEST(TrackingController, LawnmowerRmseOverSeedsAndHeadings) {
  double worst = 0;
  for (std::uint64_t seed = 2; seed <= 5; ++seed) {
    // Seeds 4 and 5 fly with the nose 45 / -120 deg off east: the MPC's heading frame and the
    // odom yaw conversion are exercised, and the legs need roll and pitch together.
    const double yaw = seed == 4 ? M_PI / 4 : seed == 5 ? -2 * M_PI / 3 : 0;
    const Tracking r = fly_lawnmower(seed, 5.0, 1.5, yaw);
    std::printf("seed %llu yaw %.0f deg: RMSE 3d %.4f m, max horizontal %.3f m\n",
                static_cast<unsigned long long>(seed), yaw * 180 / M_PI, r.rmse_3d, r.max_h);
    worst = std::max(worst, r.rmse_3d);
  }
  RecordProperty("worst_rmse_3d_m", std::to_string(worst));
  EXPECT_LE(worst, 0.15);
}

TEST(TrackingController, LawnmowerWithAutopilotModelMismatch) {
  const Tracking r = fly_lawnmower(6, 5.0, 1.5, 0, true);
  std::printf(
      "lawnmower with model mismatch (gains 0.68/0.86, tau 0.30/0.22 s, drag 0.05): RMSE 3d "
      "%.4f m, max horizontal %.3f m\n",
      r.rmse_3d, r.max_h);
  RecordProperty("mismatch_rmse_3d_m", std::to_string(r.rmse_3d));
  EXPECT_LE(r.rmse_3d, 0.15);
  EXPECT_EQ(r.crashes, 0);
}

TEST(TrackingController, SameSeedSameFlight) {
  const Tracking a = fly_lawnmower(9, 5.0, 1.5), b = fly_lawnmower(9, 5.0, 1.5);
  EXPECT_EQ(a.rmse_3d, b.rmse_3d);
  EXPECT_EQ(a.final_position, b.final_position);
}

TEST(TrackingController, HoverWithPayloadHasNoSteadyError) {
  sim::Scenario s = sim::Scenario::load(AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml");
  s.mavs = {sim::MavStart{1, Eigen::Vector3d(-30, -20, 0), 0}};
  LockstepExecutor ex;
  InProcessBus bus(ex);
  sim::LockstepRig rig(std::move(s), ex, bus);
  Flyer flyer(rig.hal(1), ex, rig.world().frame());
  const Time t0 = ex.now();
  ex.run_for(20s);
  const Eigen::Vector3d ground = rig.world().mav(1)->position;
  const Eigen::Vector3d hover(ground.x(), ground.y(), 4);
  const RampTrajectory traj({ground, hover}, 1.0, 2.0, 20.5);
  std::vector<std::pair<double, Eigen::Vector3d>> err;  // (t, truth - reference)
  flyer.on_control = [&](const estimation::Estimate& e, const navigation::Setpoint& sp) {
    err.emplace_back(to_seconds(e.stamp - t0), rig.world().mav(1)->position - sp.position);
  };
  flyer.take_off([&](Time t) { return traj.at(to_seconds(t - t0)); });
  ex.run_for(20s);  // hover at 4 m
  // The 2 kg orange object is attached to the MAV (as if picked up): 3.5 kg -> 5.5 kg.
  int large = -1;
  for (std::size_t i = 0; i < rig.world().objects().size(); ++i)
    if (rig.world().objects()[i].mass_kg >= 2.0) large = static_cast<int>(i);
  ASSERT_GE(large, 0);
  const double t_attach = to_seconds(ex.now() - t0);
  rig.world().objects()[static_cast<std::size_t>(large)].carried_by = 1;
  // Held firmly (the scenario's magnet could not lift it: the payload, not the gripper, is what
  // this test is about).
  rig.world().objects()[static_cast<std::size_t>(large)].hold_force_n = 200;
  rig.world().mavs()[0].carrying = large;
  ex.run_for(15s);
  double worst_transient = 0, max_late = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& [t, e] : err) {
    if (t >= t_attach) worst_transient = std::max(worst_transient, e.norm());
    if (t >= t_attach + 5) {
      mean += e;
      max_late = std::max(max_late, e.norm());
      ++n;
    }
  }
  mean /= std::max(1, n);
  const Eigen::Vector3d d = flyer.controller().disturbance();
  std::printf(
      "payload 2 kg attached in hover: worst error %.3f m; from 5 s after: mean error "
      "(%.4f, %.4f, %.4f) m, max %.4f m; disturbance estimate (%.2f, %.2f, %.2f) m/s^2 "
      "(expected z %.2f)\n",
      worst_transient, mean.x(), mean.y(), mean.z(), max_late, d.x(), d.y(), d.z(),
      kG * (1 - 5.5 / 3.5));
  RecordProperty("payload_steady_mean_error_m", std::to_string(mean.norm()));
  EXPECT_LT(mean.norm(), 0.03);
  EXPECT_LT(max_late, 0.10);
  EXPECT_NEAR(d.z(), kG * (1 - 5.5 / 3.5), 0.3);
  for (const sim::Event& ev : rig.world().events())
    EXPECT_NE(ev.kind, aerie_msgs::sim_event_kind_t::CRASH);
}

}  // namespace
}  // namespace aerie::control
