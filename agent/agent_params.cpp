#include "agent/agent_params.hpp"

#include <Eigen/Core>
#include <array>

namespace aerie {
namespace params {

// An Eigen 3-vector is a list of three numbers.
template <>
struct Value<Eigen::Vector3d> {
  static std::string type() { return "real[3]"; }
  static Eigen::Vector3d read(const Config& c, std::string_view key) {
    const auto v = c.get<std::vector<double>>(key);
    if (v.size() != 3) throw c.error(key, "expected 3 numbers [x, y, z]");
    return {v[0], v[1], v[2]};
  }
  static std::vector<double> numbers(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
  static std::string show(const Eigen::Vector3d& v) {
    const std::array<double, 3> xyz{v.x(), v.y(), v.z()};
    return format_list(xyz);
  }
};

// An Eigen 2-vector is a list of two numbers.
template <>
struct Value<Eigen::Vector2d> {
  static std::string type() { return "real[2]"; }
  static Eigen::Vector2d read(const Config& c, std::string_view key) {
    const auto v = c.get<std::vector<double>>(key);
    if (v.size() != 2) throw c.error(key, "expected 2 numbers [x, y]");
    return {v[0], v[1]};
  }
  static std::vector<double> numbers(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
  static std::string show(const Eigen::Vector2d& v) {
    const std::array<double, 2> xy{v.x(), v.y()};
    return format_list(xy);
  }
};

}  // namespace params

namespace {

using params::Range;
using A = AgentConfig;
using E = estimation::EskfConfig;
using P = estimation::PreflightConfig;
using C = control::ControllerConfig;
using V = control::AvoidanceConfig;
using N = navigation::NavigatorConfig;
using L = LandingConfig;
using G = fleet::GroundLinkOptions;
using PC = landing::PlatformConfig;
using TS = landing::TrackShape;
using DC = landing::DetectorConfig;
using FC = landing::FilterConfig;
using SC = pickup::SearchConfig;
using TC = tracking::TrackerConfig;
using TR = pickup::TargetRules;
using SV = pickup::ServoConfig;
using D = delivery::DeliveryConfig;
using LC = LeaseClientOptions;
using T = TrialConfig;

params::Table<AgentConfig> build() {
  params::Table<AgentConfig> t;
  const Range pos = Range::positive();
  const Range nonneg = Range::at_least(0);
  const Range fraction = Range::between(0, 1);

  // Timing and telemetry.
  t.add("timing.control_period_s", "s", Range::between(0.001, 0.1),
        "Period of the control step: navigator, collision avoidance, MPC, command to the HAL.",
        &A::control_period);
  t.add("telemetry.odometry_period_s", "s", Range::between(0.01, 10),
        "Period of the odometry_t the agent publishes for the others' collision avoidance.",
        &A::odometry_period);
  t.add("telemetry.status_period_s", "s", Range::between(0.05, 60),
        "Period of the agent_status_t the agent publishes.", &A::status_period);

  // Mission.
  t.add("mission.safe_altitude_m", "m", Range::between(0, 500),
        "Height in enu that ABORT climbs to at least.", &A::safe_altitude_m);
  t.add("mission.origin_tolerance_deg", "deg", Range::between(0, 1),
        "A mission's arena origin latitude and longitude must be this close to the agent's frame.",
        &A::origin_tolerance_deg);
  t.add("mission.origin_height_tolerance_m", "m", Range::between(0, 100),
        "A mission's arena origin height must be this close to the agent's frame.",
        &A::origin_height_tolerance_m);

  // Battery.
  t.add("battery.cells", "-", Range::between(1, 24), "Cells in series in the pack.",
        &A::battery_cells);
  t.add("battery.internal_resistance_ohm", "ohm", Range::between(0, 1),
        "Pack internal resistance, for the open-circuit voltage under load.",
        &A::battery_resistance_ohm);
  t.add("battery.cell_full_v", "V", Range::between(2, 5),
        "Open-circuit cell voltage of a full pack (100 %).", &A::cell_full_v);
  t.add("battery.cell_empty_v", "V", Range::between(2, 5),
        "Open-circuit cell voltage of an empty pack (0 %).", &A::cell_empty_v);
  t.add("battery.low_remaining", "-", fraction,
        "State of charge below which the battery is low (RETURN in flight, no take-off).",
        &A::low_battery_remaining);
  t.add("battery.low_for_s", "s", Range::between(0, 600),
        "How long the charge must stay low before the agent returns.", &A::low_battery_for);

  // Pre-flight check.
  t.add("preflight.required", "-", Range::any(),
        "START is refused until the estimator's pre-flight check passes.", &A::require_preflight);
  t.add("preflight.max_fix_age_s", "s", pos, "The last RTK fix must be FIXED and this fresh.",
        &A::preflight, &P::max_fix_age_s);
  t.add("preflight.max_accel_bias_std_mps2", "m/s^2", pos,
        "Largest accelerometer bias standard deviation (every axis) allowed for take-off.",
        &A::preflight, &P::max_accel_bias_std);
  t.add("preflight.max_gyro_bias_std_radps", "rad/s", pos,
        "Largest gyro bias standard deviation (every axis) allowed for take-off.", &A::preflight,
        &P::max_gyro_bias_std);
  t.add("preflight.max_position_std_m", "m", pos,
        "Largest horizontal position standard deviation allowed for take-off.", &A::preflight,
        &P::max_position_std);
  t.add("preflight.max_rtk_vio_disagreement_m", "m", pos,
        "Largest mean |RTK - estimate| over the recent FIXED fixes allowed for take-off.",
        &A::preflight, &P::max_rtk_vio_disagreement);
  t.add("preflight.min_fixed_fixes", "-", Range::between(1, 10000),
        "FIXED fixes fused in a row, none rejected, needed for take-off.", &A::preflight,
        &P::min_fixed_fixes);

  // Estimator.
  t.add("estimation.imu.accel_noise_std_mps2", "m/s^2", pos,
        "Accelerometer white noise per sample.", &A::estimator, &E::accel_noise_std);
  t.add("estimation.imu.gyro_noise_std_radps", "rad/s", pos, "Gyro white noise per sample.",
        &A::estimator, &E::gyro_noise_std);
  t.add("estimation.imu.accel_bias_walk", "m/s^2/sqrt(s)", pos,
        "Random walk of the accelerometer bias.", &A::estimator, &E::accel_bias_walk);
  t.add("estimation.imu.gyro_bias_walk", "rad/s/sqrt(s)", pos, "Random walk of the gyro bias.",
        &A::estimator, &E::gyro_bias_walk);
  t.add("estimation.vio.position_walk", "m/sqrt(s)", pos,
        "Random walk of the VIO frame's origin (its position drift).", &A::estimator,
        &E::odom_position_walk);
  t.add("estimation.vio.yaw_walk", "rad/sqrt(s)", pos,
        "Random walk of the VIO frame's heading (its yaw drift).", &A::estimator,
        &E::odom_yaw_walk);
  t.add("estimation.vio.position_var_min", "m^2", pos, "Floor on the variance of a VIO position.",
        &A::estimator, &E::vio_position_var_min);
  t.add("estimation.vio.rotation_var_min", "rad^2", pos, "Floor on the variance of a VIO attitude.",
        &A::estimator, &E::vio_rotation_var_min);
  t.add("estimation.vio.velocity_var_min", "m^2/s^2", pos,
        "Floor on the variance of a VIO velocity.", &A::estimator, &E::vio_velocity_var_min);
  t.add("estimation.initial.position_std_m", "m", pos,
        "Position uncertainty until the first GNSS fix.", &A::estimator, &E::initial_position_std);
  t.add("estimation.initial.velocity_std_mps", "m/s", pos, "Initial velocity uncertainty.",
        &A::estimator, &E::initial_velocity_std);
  t.add("estimation.initial.tilt_std_rad", "rad", pos, "Initial roll and pitch uncertainty.",
        &A::estimator, &E::initial_tilt_std);
  t.add("estimation.initial.odom_yaw_std_rad", "rad", pos,
        "Initial uncertainty of the VIO frame's heading against enu.", &A::estimator,
        &E::initial_odom_yaw_std);
  t.add("estimation.initial.accel_bias_std_mps2", "m/s^2", pos,
        "Initial accelerometer bias uncertainty.", &A::estimator, &E::initial_accel_bias_std);
  t.add("estimation.initial.gyro_bias_std_radps", "rad/s", pos, "Initial gyro bias uncertainty.",
        &A::estimator, &E::initial_gyro_bias_std);
  t.add("estimation.rtk.fixed_var_m2", "m^2", pos, "RTK FIXED position variance, east, north, up.",
        &A::estimator, &E::fixed_var);
  t.add("estimation.rtk.float_var_m2", "m^2", pos,
        "RTK FLOAT and SINGLE position variance, east, north, up.", &A::estimator, &E::float_var);
  t.add("estimation.rtk.nonfixed_period_s", "s", nonneg,
        "FLOAT and SINGLE fixes (correlated for tens of seconds) are fused at most once a period.",
        &A::estimator, &E::nonfixed_period_s);
  t.add("estimation.rtk.fix_return_scale", "-", Range::at_least(1),
        "After a return to FIXED the RTK variance starts this many times nominal.", &A::estimator,
        &E::fix_return_scale);
  t.add("estimation.rtk.fix_return_ramp_s", "s", pos,
        "Time over which that variance falls back to nominal.", &A::estimator,
        &E::fix_return_ramp_s);
  t.add("estimation.rtk.residual_window", "-", Range::between(1, 10000),
        "Recent FIXED residuals the pre-flight RTK/VIO agreement averages.", &A::estimator,
        &E::residual_window);
  t.add("estimation.gates.rtk", "-", pos,
        "Chi-square gate on an RTK position's Mahalanobis distance (3 dof; 16.27 is 99.9 %).",
        &A::estimator, &E::gate_rtk);
  t.add("estimation.gates.vio", "-", pos,
        "Chi-square gate on a VIO update's Mahalanobis distance (9 dof; 27.88 is 99.9 %).",
        &A::estimator, &E::gate_vio);
  t.add("estimation.gates.force_after_rejections", "-", Range::between(1, 100000),
        "After this many rejections in a row a measurement is fused, inflated onto the gate.",
        &A::estimator, &E::force_after_rejections);
  t.add("estimation.buffer_s", "s", Range::between(0.05, 10),
        "IMU history kept for delayed measurements.", &A::estimator, &E::buffer_s);

  // Tracking controller: the autopilot model, the MPC, the disturbance observer.
  t.add("control.model.roll_time_constant_s", "s", pos,
        "First-order time constant of the autopilot's roll response.", &A::control,
        &C::roll_time_constant);
  t.add("control.model.pitch_time_constant_s", "s", pos,
        "First-order time constant of the autopilot's pitch response.", &A::control,
        &C::pitch_time_constant);
  t.add("control.model.roll_gain", "-", pos, "Achieved over commanded roll angle.", &A::control,
        &C::roll_gain);
  t.add("control.model.pitch_gain", "-", pos, "Achieved over commanded pitch angle.", &A::control,
        &C::pitch_gain);
  t.add("control.model.drag_per_s", "1/s", nonneg, "Linear drag coefficient per unit mass.",
        &A::control, &C::drag);
  t.add("control.model.tilt_limit_rad", "rad", Range::between(0.05, 1.5),
        "Roll and pitch reference limit of the autopilot; commands never exceed it.", &A::control,
        &C::tilt_limit_rad);
  t.add("control.model.thrust_min_mps2", "m/s^2", nonneg,
        "Smallest mass-normalised thrust commanded in flight.", &A::control, &C::thrust_min);
  t.add("control.model.thrust_max_mps2", "m/s^2", pos, "Largest mass-normalised thrust commanded.",
        &A::control, &C::thrust_max);
  t.add("control.mpc.horizon_s", "s", Range::between(0.1, 10), "Prediction horizon.", &A::control,
        &C::horizon_s);
  t.add("control.mpc.step_s", "s", Range::between(0.01, 1),
        "Step of the prediction (the horizon has round(horizon_s / step_s) steps).", &A::control,
        &C::horizon_step_s);
  t.add("control.mpc.q_position", "1/m^2", nonneg, "Weight of the horizontal position error.",
        &A::control, &C::q_position);
  t.add("control.mpc.q_velocity", "s^2/m^2", nonneg, "Weight of the horizontal velocity error.",
        &A::control, &C::q_velocity);
  t.add("control.mpc.q_acceleration", "s^4/m^2", nonneg,
        "Weight of the error of the acceleration the current tilt produces.", &A::control,
        &C::q_acceleration);
  t.add("control.mpc.r_input", "s^4/m^2", pos, "Weight of the horizontal input error.", &A::control,
        &C::r_input);
  t.add("control.mpc.q_position_z", "1/m^2", nonneg, "Weight of the vertical position error.",
        &A::control, &C::q_position_z);
  t.add("control.mpc.q_velocity_z", "s^2/m^2", nonneg, "Weight of the vertical velocity error.",
        &A::control, &C::q_velocity_z);
  t.add("control.mpc.r_input_z", "s^4/m^2", pos, "Weight of the vertical input error.", &A::control,
        &C::r_input_z);
  t.add("control.mpc.input_margin", "-", Range::between(0.1, 1),
        "Share of the achievable tilt the MPC may ask for.", &A::control, &C::input_margin);
  t.add("control.mpc.thrust_floor_margin_mps2", "m/s^2", nonneg,
        "The MPC's vertical input stays this far above the smallest thrust.", &A::control,
        &C::thrust_floor_margin);
  t.add("control.observer.bandwidth_radps", "rad/s", pos,
        "Both poles of the velocity disturbance observer (wind, payload, gain errors).",
        &A::control, &C::observer_bandwidth);
  t.add("control.observer.limit_mps2", "m/s^2", pos,
        "The disturbance estimate is clamped to this per axis.", &A::control,
        &C::disturbance_limit);

  // Collision avoidance.
  t.add("avoidance.min_distance_m", "m", pos,
        "Centre-to-centre distance to another MAV never to be violated.", &A::avoidance,
        &V::min_distance);
  t.add("avoidance.margin_m", "m", nonneg, "Planned clearance beyond the minimum distance.",
        &A::avoidance, &V::margin);
  t.add("avoidance.obstacle_timeout_s", "s", pos,
        "Another MAV whose odometry is this old is forgotten.", &A::avoidance,
        &V::obstacle_timeout_s);
  t.add("avoidance.lookahead_s", "s", pos, "Conflicts further ahead than this are ignored.",
        &A::avoidance, &V::lookahead_s);
  t.add("avoidance.min_time_s", "s", pos, "A conflict is resolved over at least this long.",
        &A::avoidance, &V::min_time_s);
  t.add("avoidance.right_bias_m", "m", nonneg,
        "Right-hand tie break of the passing side (hysteresis of the side chosen).", &A::avoidance,
        &V::right_bias);
  t.add("avoidance.responsibility", "-", fraction,
        "Share of the needed change of relative velocity this MAV takes.", &A::avoidance,
        &V::responsibility);
  t.add("avoidance.repulsion_gain_mps", "m/s", nonneg,
        "Scale of the push away from a MAV inside the safe distance.", &A::avoidance,
        &V::repulsion_gain);
  t.add("avoidance.return_gain_per_s", "1/s", nonneg,
        "Pull of the reference offset back to the path.", &A::avoidance, &V::return_gain);
  t.add("avoidance.max_speed_mps", "m/s", pos, "Cap on the rate of the reference offset.",
        &A::avoidance, &V::max_speed);
  t.add("avoidance.max_accel_mps2", "m/s^2", pos,
        "Cap on the acceleration of the reference offset.", &A::avoidance, &V::max_accel);
  t.add("avoidance.rate_time_constant_s", "s", pos,
        "Time constant of the offset rate towards its target.", &A::avoidance,
        &V::rate_time_constant_s);
  t.add("avoidance.brake_accel_mps2", "m/s^2", pos,
        "Braking the closing-speed limit assumes: sqrt(2 brake_accel room).", &A::avoidance,
        &V::brake_accel);
  t.add("avoidance.brake_buffer_m", "m", nonneg,
        "Room left beyond the minimum distance when braking ends.", &A::avoidance,
        &V::brake_buffer);

  // Navigator.
  t.add("navigation.speed_mps", "m/s", pos, "Default cruise speed (a waypoint may ask for less).",
        &A::navigation, &N::speed);
  t.add("navigation.acceleration_mps2", "m/s^2", pos, "Ramp limit of every rest-to-rest leg.",
        &A::navigation, &N::acceleration);
  t.add("navigation.climb_speed_mps", "m/s", pos, "Speed of the take-off climb.", &A::navigation,
        &N::climb_speed);
  t.add("navigation.descent_speed_mps", "m/s", pos, "Speed of the landing descent.", &A::navigation,
        &N::descent_speed);
  t.add("navigation.arrival_radius_m", "m", pos,
        "A final waypoint or hold point is reached within this distance ...", &A::navigation,
        &N::arrival_radius);
  t.add("navigation.arrival_speed_mps", "m/s", pos, "... and slower than this.", &A::navigation,
        &N::arrival_speed);
  t.add("navigation.pass_radius_m", "m", pos,
        "An intermediate waypoint is passed within this distance.", &A::navigation,
        &N::pass_radius);
  t.add("navigation.touchdown_height_m", "m", pos,
        "The navigator's landing ends below this height over the landing point, slow.",
        &A::navigation, &N::touchdown_height);

  // Landing.
  t.add("landing.below_takeoff_m", "m", nonneg,
        "The landing reference presses this far under the standing height at take-off.",
        &A::landing, &L::below_takeoff_m);
  t.add("landing.touchdown_push_m", "m", pos,
        "Touchdown: the reference at least this far below the estimate ...", &A::landing,
        &L::touchdown_push_m);
  t.add("landing.touchdown_speed_mps", "m/s", pos, "... while slower than this ...", &A::landing,
        &L::touchdown_speed_mps);
  t.add("landing.touchdown_for_s", "s", nonneg, "... for this long; then disarmed.", &A::landing,
        &L::touchdown_for);

  // Challenge 1: the track's size (its pose comes with the mission), the detectors
  // (agent/landing/detector_config.hpp) and the tracker (agent/landing/platform_filter.hpp).
  t.add("platform.track.radius_m", "m", pos, "Radius of each circle of the figure eight.",
        &A::platform, &PC::track, &TS::radius_m);
  t.add("platform.track.centre_distance_m", "m", pos,
        "Distance between the circle centres (more than twice the radius).", &A::platform,
        &PC::track, &TS::centre_distance_m);
  t.add("platform.track.half_width_m", "m", pos, "Half the road's width.", &A::platform, &PC::track,
        &TS::half_width_m);
  t.add("platform.deck_height_m", "m", nonneg, "Height of the deck plane in enu.", &A::platform,
        &PC::deck_height_m);
  auto det = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.detector.") + name, unit, r, what, &A::platform, &PC::detector,
          member);
  };
  det("deck_size_m", "m", pos, "Side of the square deck.", &DC::deck_size_m);
  det("bar_width_m", "m", pos, "Width of a cross bar.", &DC::bar_width_m);
  det("bar_length_m", "m", pos, "Visible length of a cross bar (the ring's inner diameter).",
      &DC::bar_length_m);
  det("gradient_threshold", "-", Range::between(1, 255),
      "EDLines: gradient magnitude of an edge pixel [grey levels].", &DC::gradient_threshold);
  det("anchor_threshold", "-", Range::between(0, 255),
      "EDLines: an anchor's gradient exceeds its neighbours' by this [grey levels].",
      &DC::anchor_threshold);
  det("blur_sigma_px", "px", pos, "EDLines: Gaussian smoothing.", &DC::blur_sigma_px);
  det("line_fit_error_px", "px", pos, "EDLines: largest fitting error of a segment.",
      &DC::line_fit_error_px);
  det("min_line_length_px", "px", Range::between(2, 1000), "EDLines: shortest segment.",
      &DC::min_line_length_px);
  det("pyramid_min_deck_px", "px", pos,
      "The image is halved while the deck would still span this many pixels ...",
      &DC::pyramid_min_deck_px);
  det("max_pyramid_level", "-", Range::between(0, 4), "... at most this many times.",
      &DC::max_pyramid_level);
  det("roi_margin_m", "m", nonneg,
      "Region of interest: the prediction's uncertainty radius plus this margin.",
      &DC::roi_margin_m);
  det("merge_angle_deg", "deg", pos, "Pieces of one edge: directions this close ...",
      &DC::merge_angle_deg);
  det("merge_offset_m", "m", nonneg, "... ends this close to the line (plus a pixel) ...",
      &DC::merge_offset_m);
  det("merge_gap_m", "m", nonneg, "... and a gap this small (plus two pixels) are merged.",
      &DC::merge_gap_m);
  det("quad_min_side_m", "m", pos, "Quad: shortest side.", &DC::quad_min_side_m);
  det("quad_corner_gap_m", "m", pos, "Quad: a segment end this close to a corner meets it.",
      &DC::quad_corner_gap_m);
  det("quad_min_corner_angle_deg", "deg", Range::between(1, 90),
      "Quad: sides meet at least this steeply.", &DC::quad_min_corner_angle_deg);
  det("cross_min_segment_m", "m", pos, "Cross: shortest segment.", &DC::cross_min_segment_m);
  det("cross_line_angle_deg", "deg", pos, "Cross: two segments on one line differ in direction ...",
      &DC::cross_line_angle_deg);
  det("cross_line_offset_m", "m", pos, "... and offset (plus a pixel) by at most this.",
      &DC::cross_line_offset_m);
  det("cross_gap_min_m", "m", nonneg, "Cross: gap between the arms at least ...",
      &DC::cross_gap_min_m);
  det("cross_gap_max_m", "m", pos, "... and at most this.", &DC::cross_gap_max_m);
  det("cross_parallel_angle_deg", "deg", pos,
      "Cross: a bar's two edges differ in direction by at most this.",
      &DC::cross_parallel_angle_deg);
  det("cross_width_min_m", "m", nonneg, "Cross: a bar's width at least ...",
      &DC::cross_width_min_m);
  det("cross_width_max_m", "m", pos, "... and at most this.", &DC::cross_width_max_m);
  det("sigma_ratio", "-", pos, "Outliers: sigma of a quad's diagonal and side ratios (nominal 1).",
      &DC::sigma_ratio);
  det("sigma_scale", "-", pos, "Outliers: sigma of a quad's relative scale (nominal 1).",
      &DC::sigma_scale);
  det("sigma_width_m", "m", pos, "Outliers: sigma of a bar's widths.", &DC::sigma_width_m);
  det("sigma_diag_m", "m", pos, "Outliers: sigma of the crossing square's diagonals.",
      &DC::sigma_diag_m);
  det("min_score", "-", fraction, "Outliers: a detection's likelihood product must reach this.",
      &DC::min_score);
  det("duplicate_radius_m", "m", nonneg, "Detections of one detector closer than this are one.",
      &DC::duplicate_radius_m);
  auto trk = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.tracker.") + name, unit, r, what, &A::platform, &PC::tracker,
          member);
  };
  trk("particles", "-", Range::between(1, 1000000), "Particles of the filter.", &FC::particles);
  trk("speed_mps", "m/s", nonneg, "Nominal platform speed (the prior's mean).", &FC::speed_mps);
  trk("speed_sigma_mps", "m/s", nonneg, "Prior speed spread (sigma).", &FC::speed_sigma_mps);
  trk("speed_noise_mps", "m/s", nonneg, "Speed random walk per step (sigma).",
      &FC::speed_noise_mps);
  trk("steering_noise_rad", "rad", nonneg, "Steering noise per step (sigma).",
      &FC::steering_noise_rad);
  trk("across_sigma_m", "m", pos, "Prior lateral offset (sigma).", &FC::across_sigma_m);
  trk("across_limit_m", "m", pos, "Lateral offsets are truncated here.", &FC::across_limit_m);
  trk("measurement_sigma_m", "m", pos, "Detection error (sigma).", &FC::measurement_sigma_m);
  trk("resample_below", "-", fraction,
      "Resample when the effective sample size falls below this share of the particles.",
      &FC::resample_below);
  trk("convergence_radius_m", "m", pos, "Converged when enough weight lies this close ...",
      &FC::convergence_radius_m);
  trk("convergence_mass", "-", fraction, "... to the mean: this share.", &FC::convergence_mass);
  trk("reseed_gate_sigma", "-", pos,
      "A detection farther than this many sigmas from every particle reseeds ...",
      &FC::reseed_gate_sigma);
  trk("reseed_fraction", "-", fraction, "... this share of the particles at it.",
      &FC::reseed_fraction);

  auto fpt = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.footprint.") + name, unit, r, what, &A::platform, &PC::footprint,
          member);
  };
  using FP = landing::FootprintConfig;
  fpt("max_range_m", "m", pos,
      "Detection footprint: the deck is found at most this far from the camera ...",
      &FP::max_range_m);
  fpt("max_off_axis_deg", "deg", Range::between(1, 179), "... this far off the optical axis ...",
      &FP::max_off_axis_deg);
  fpt("min_height_m", "m", nonneg, "... with the camera at least this high over the deck ...",
      &FP::min_height_m);
  fpt("edge_margin_px", "px", nonneg, "... and its centre this far inside the image's border.",
      &FP::edge_margin_px);
  auto sea = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.search.") + name, unit, r, what, &A::platform, &PC::search, member);
  };
  using SE = landing::SearchConfig;
  sea("candidate_step_m", "m", pos, "Search: hover candidates along the track this far apart.",
      &SE::candidate_step_m);
  sea("samples", "-", Range::between(1, 100000), "Search: particles drawn by weight to score them.",
      &SE::samples);
  sea("window_s", "s", pos,
      "Search: a candidate's mass enters its footprint within this long after arrival ...",
      &SE::window_s);
  sea("window_step_s", "s", pos, "... tested this often.", &SE::window_step_s);
  sea("reach_accel_mps2", "m/s^2", pos,
      "Search: arrival times from the minimum-jerk reach at this peak acceleration ...",
      &SE::reach_accel_mps2);
  sea("reach_speed_mps", "m/s", pos, "... and this peak speed.", &SE::reach_speed_mps);
  sea("switch_ratio", "-", Range::between(1, 100),
      "Search: a new hover point must score this many times the current one.", &SE::switch_ratio);

  // Challenge 3: the object search (agent/pickup/object_search.hpp) and its tracker
  // (agent/tracking/object_tracker.hpp).
  t.add("objects.worker_thread", "-", Range::any(),
        "Detection runs off the control thread, frames arriving while it is busy are dropped "
        "(off: in the camera reaction, as lockstep runs do).",
        &A::objects, &SC::worker_thread);
  t.add("objects.measurement_std_m", "m", pos, "Error of a located detection, per axis.",
        &A::objects, &SC::measurement_std_m);
  t.add("objects.ground_height_m", "m", Range::between(-100, 100),
        "Height in enu of the ground the objects lie on.", &A::objects, &SC::ground_height_m);
  t.add("objects.report_period_s", "s", pos,
        "A confirmed track is reported DETECTED again at most this often.", &A::objects,
        &SC::report_period);
  t.add("objects.taken_memory_s", "s", pos,
        "Objects other agents report carried or delivered are skipped for this long.", &A::objects,
        &SC::taken_memory);
  auto tk = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("objects.tracker.") + name, unit, r, what, &A::objects, &SC::tracker, member);
  };
  tk("gate_m", "m", pos, "Largest distance of a detection from a track's prediction.", &TC::gate_m);
  tk("static_position_walk", "m^2/s", pos, "Position random walk of a static object.",
     &TC::static_position_walk);
  tk("moving_acceleration", "m^2/s^3", pos, "White acceleration noise of a moving object.",
     &TC::moving_acceleration);
  tk("moving_speed_std_mps", "m/s", nonneg, "Initial velocity uncertainty of a moving object.",
     &TC::moving_speed_std_mps);
  tk("forget_after_s", "s", pos, "A track not detected for this long ends.", &TC::forget_after_s);
  tk("confirm_after", "-", Range::between(1, 1000), "Detections before a track is confirmed.",
     &TC::confirm_after);

  // Challenge 3: target choice (agent/pickup/target_choice.hpp).
  t.add("pickup.enabled", "-", Range::any(),
        "Pick the objects found (off: look, track and report only).", &A::targets, &TR::enabled);
  t.add("pickup.max_attempts", "-", Range::between(1, 100),
        "An object attempted this many times is not chosen again.", &A::targets, &TR::max_attempts);
  t.add("pickup.dropbox_clearance_m", "m", nonneg,
        "Objects this close to the drop box centre are not targets.", &A::targets,
        &TR::dropbox_clearance_m);
  t.add("pickup.skip_radius_m", "m", nonneg,
        "A track this close to an object another agent carries or delivered is skipped.",
        &A::targets, &TR::skip_radius_m);

  t.add("pickup.max_distance_m", "m", pos,
        "Objects are chosen only this close to the MAV (well inside the view) ...", &A::targets,
        &TR::max_distance_m);
  t.add("pickup.moving_min_hits", "-", Range::between(1, 1000),
        "... and moving ones after this many detections (a settled velocity).", &A::targets,
        &TR::moving_min_hits);
  t.add("pickup.reacquire_radius_m", "m", pos,
        "A lost target's successor track lies this close to its predicted position ...",
        &A::targets, &TR::reacquire_radius_m);
  t.add("pickup.reacquire_after_s", "s", pos,
        "... once the target is not detected for this long; a track not detected for this long is "
        "never chosen as a target.",
        &A::targets, &TR::reacquire_after);

  // Challenge 3: the servo of the pick (agent/pickup/servo.hpp).
  auto sv = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("pickup.servo.") + name, unit, r, what, &A::servo, member);
  };
  sv("pad_offset_m", "m", Range::between(0, 5),
     "The gripper's magnet pad below the body origin (body -z).", &SV::pad_offset_m);
  sv("cone_half_angle_deg", "deg", Range::between(1, 80),
     "The pad descends only inside this cone above the target (it stays in view).",
     &SV::cone_half_angle_deg);
  sv("ball_radius_m", "m", pos, "Centred: the pad's horizontal offset below this ...",
     &SV::ball_radius_m);
  sv("ball_height_m", "m", pos, "... the pad this high over the target ...", &SV::ball_height_m);
  sv("ball_height_tolerance_m", "m", pos, "... to within this ...", &SV::ball_height_tolerance_m);
  sv("max_relative_speed_mps", "m/s", pos,
     "... and slower than this against it: magnet on, last descent.", &SV::max_relative_speed_mps);
  sv("abort_radius_m", "m", pos, "Last descent: back up into the cone beyond this offset.",
     &SV::abort_radius_m);
  sv("approach_speed_mps", "m/s", pos,
     "The reference closes the horizontal gap at most this much faster than the target moves.",
     &SV::approach_speed_mps);
  sv("descent_speed_mps", "m/s", pos, "Descent inside the cone.", &SV::descent_speed_mps);
  sv("contact_speed_mps", "m/s", pos, "The last descent towards the disc, magnet on.",
     &SV::contact_speed_mps);
  sv("press_m", "m", nonneg, "The last descent aims this far under the target's top.",
     &SV::press_m);
  sv("lift_speed_mps", "m/s", pos, "Climb back to the exploration altitude.", &SV::lift_speed_mps);
  sv("hold_check_height_m", "m", pos,
     "Lifted this far over the touch without contact: not held, another try from there.",
     &SV::hold_check_height_m);
  sv("lift_on_stalled_descent", "-", Range::any(),
     "A descent that stalls without Hall contact lifts too (else it waits for the time-out).",
     &SV::lift_on_stalled_descent);
  sv("stall_speed_mps", "m/s", pos, "Stalled: vertical speed below this ...", &SV::stall_speed_mps);
  sv("stall_for_s", "s", nonneg, "... for this long.", &SV::stall_for);
  sv("timeout_s", "s", pos, "A pick not done in this long fails.", &SV::timeout);
  sv("lost_after_s", "s", pos, "The pick fails when the target is not detected for this long.",
     &SV::lost_after);
  sv("retries", "-", Range::between(0, 10), "Lifts without the disc before the pick fails.",
     &SV::retries);
  sv("altitude_tolerance_m", "m", pos, "The lift ends this close to the exploration altitude.",
     &SV::altitude_tolerance_m);
  auto pln = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.planner.") + name, unit, r, what, &A::platform, &PC::planner,
          member);
  };
  using PL = landing::PlannerConfig;
  using IL = landing::InputLimits;
  pln("search_altitude_m", "m", nonneg, "Search: hover this high (enu z) over the search point.",
      &PL::search_altitude_m);
  pln("follow_height_m", "m", nonneg, "Follow: ride this high above the deck.",
      &PL::follow_height_m);
  pln("descent_speed_mps", "m/s", pos, "Final approach: descent speed relative to the deck.",
      &PL::descent_speed_mps);
  pln("max_descent_speed_mps", "m/s", pos, "Final approach: the descent speed's limit.",
      &PL::max_descent_speed_mps);
  pln("descent_ramp_s", "s", pos,
      "Final approach: time constant from the present vertical speed to the descent speed.",
      &PL::descent_ramp_s);
  pln("node_step_s", "s", pos, "Interception candidates every this long ...", &PL::node_step_s);
  pln("horizon_s", "s", pos, "... up to this far ahead (follow, final approach).", &PL::horizon_s);
  pln("search_horizon_s", "s", pos, "... up to this far ahead (search).", &PL::search_horizon_s);
  pln("time_weight", "m^2/s^6", nonneg,
      "Cost per second until interception, against the jerk integral.", &PL::time_weight);
  pln("infeasible_cost", "m^2/s^5", nonneg,
      "Cost of a ride-along primitive that fails the input test.", &PL::infeasible_cost);
  pln("speed_max_mps", "m/s", pos, "State limit: speed of every primitive.", &PL::speed_max_mps);
  pln("clearance_m", "m", nonneg, "State limit: search and follow stay this high above the deck.",
      &PL::clearance_m);
  t.add("platform.planner.thrust_min_mps2", "m/s^2", nonneg,
        "Input limit: least mass-normalised thrust.", &A::platform, &PC::planner, &PL::input,
        &IL::thrust_min_mps2);
  t.add("platform.planner.thrust_max_mps2", "m/s^2", pos,
        "Input limit: most mass-normalised thrust.", &A::platform, &PC::planner, &PL::input,
        &IL::thrust_max_mps2);
  t.add("platform.planner.tilt_max_rad", "rad", Range::between(0.01, 1.5),
        "Input limit: tilt of the thrust vector.", &A::platform, &PC::planner, &PL::input,
        &IL::tilt_max_rad);
  t.add("platform.planner.body_rate_max_rps", "rad/s", pos, "Input limit: roll/pitch rate.",
        &A::platform, &PC::planner, &PL::input, &IL::body_rate_max_rps);
  t.add("platform.planner.min_section_s", "s", pos,
        "The feasibility recursion gives up (infeasible) on sections shorter than this.",
        &A::platform, &PC::planner, &PL::input, &IL::min_section_s);
  auto saf = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.safety.") + name, unit, r, what, &A::platform, &PC::safety, member);
  };
  using SC = landing::SafetyConfig;
  saf("over_deck_threshold", "-", pos,
      "Descent check: Mahalanobis distance of the MAV from the deck (2-D) at most this.",
      &SC::over_deck_threshold);
  saf("beam_threshold", "-", pos,
      "Descent check: Mahalanobis distance of the lidar's contact point from the deck (3-D).",
      &SC::beam_threshold);
  saf("deck_half_size_m", "m", pos, "Half the deck's side (its extent in both tests).",
      &SC::deck_half_size_m);
  saf("deck_height_sigma_m", "m", pos, "Uncertainty of the deck plane's height.",
      &SC::deck_height_sigma_m);
  saf("range_sigma_m", "m", pos, "Lidar range noise.", &SC::range_sigma_m);
  auto tsk = [&](const char* name, const char* unit, Range r, const char* what, auto member) {
    t.add(std::string("platform.task.") + name, unit, r, what, &A::platform, &PC::task, member);
  };
  using TK = landing::LandingTaskConfig;
  tsk("max_view_angle_deg", "deg", Range::between(1, 179),
      "Camera: the fisheye's image circle, from the optical axis.", &TK::max_view_angle_deg);
  tsk("converged_seen_s", "s", pos,
      "SEARCH -> FOLLOW: the tracker converged and saw the deck this recently; the detector's "
      "region of interest from the prediction only while the deck was seen this recently.",
      &TK::converged_seen_s);
  tsk("align_radius_m", "m", pos, "FOLLOW -> LAND: within this of the deck horizontally ...",
      &TK::align_radius_m);
  tsk("align_speed_mps", "m/s", pos, "... slower than this relative to it ...",
      &TK::align_speed_mps);
  tsk("align_height_m", "m", pos, "... within this of the follow height ...", &TK::align_height_m);
  tsk("align_detection_rate", "-", Range::between(0, 1),
      "... seeing the deck in at least this share of the frames ...", &TK::align_detection_rate);
  tsk("aligned_for_s", "s", pos, "... for this long.", &TK::aligned_for_s);
  tsk("lost_after_s", "s", pos,
      "LOST: no detection for this long (FOLLOW, LAND above the blind height).", &TK::lost_after_s);
  tsk("blind_height_m", "m", nonneg,
      "LAND: below this over the deck the camera need not see it (the lidar check holds).",
      &TK::blind_height_m);
  tsk("contact_range_m", "m", pos,
      "CONTACT: the lidar within this (the legs' height and its noise) ...", &TK::contact_range_m);
  tsk("contact_speed_mps", "m/s", pos, "... and sinking slower than this: motors off.",
      &TK::contact_speed_mps);
  tsk("safety_below_m", "m", pos,
      "LAND: every lidar sample below this height over the deck is checked ...",
      &TK::safety_below_m);
  tsk("unsafe_samples", "-", Range::between(1, 100), "... this many failures in a row abort.",
      &TK::unsafe_samples);
  tsk("climbed_margin_m", "m", nonneg,
      "ABORT -> SEARCH: climbed to within this of the follow height.", &TK::climbed_margin_m);
  tsk("detection_probability", "-", Range::between(0, 0.99),
      "SEARCH: a frame without a detection keeps this share less of the weight inside the "
      "detection footprint.",
      &TK::detection_probability);
  tsk("search_period_s", "s", pos, "SEARCH: the hover point is chosen again this often.",
      &TK::search_period_s);
  tsk("climb_speed_mps", "m/s", pos,
      "Take-off climb speed of a landing mission (the task watches from the take-off on).",
      &TK::climb_speed_mps);

  // Ground link.
  t.add("link.fallback_after_s", "s", pos,
        "Without the ground station's heartbeat for this long the agent flies on alone.", &A::link,
        &G::fallback_after);
  t.add("link.check_period_s", "s", Range::between(0.001, 10), "Period of the heartbeat-age check.",
        &A::link, &G::check_period);

  // Delivery (agent/delivery/README.md).
  t.add("delivery.slots", "-", Range::between(1, 99),
        "Waiting points, zone drop points and zone time slots; agent id's slot is (id - 1) mod "
        "this (at least the fleet's size).",
        &A::delivery, &D::slots);
  t.add("delivery.first_angle_deg", "deg", Range::between(-360, 360),
        "Direction of slot 0's waiting point from the drop box (enu, from east, "
        "counter-clockwise); the others follow every 360 / slots.",
        &A::delivery, &D::first_angle_deg);
  t.add("delivery.wait_radius_m", "m", Range::between(0.5, 100),
        "Waiting points this far from the drop box centre (outside its airspace).", &A::delivery,
        &D::wait_radius_m);
  t.add("delivery.transit_radius_m", "m", Range::between(1, 200),
        "MAVs move around the box on a ring this far from it (more than the waiting radius).",
        &A::delivery, &D::transit_radius_m);
  t.add("delivery.ring_step_deg", "deg", Range::between(1, 90),
        "Longest chord of the transit ring, as the angle it spans.", &A::delivery,
        &D::ring_step_deg);
  t.add("delivery.held_off_s", "s", pos,
        "Held this long by another MAV near a waypoint on the ring (within the collision "
        "avoidance's clearance, slower than the arrival speed): on to the next one.",
        &A::delivery, &D::held_off);
  t.add("delivery.drop_height_m", "m", Range::between(0.3, 20),
        "Height of the MAV over the box top (or the zone's ground) when it releases the disc.",
        &A::delivery, &D::drop_height_m);
  t.add("delivery.drop_tolerance_m", "m", pos,
        "The disc is released within this horizontal distance of the drop point ...", &A::delivery,
        &D::drop_tolerance_m);
  t.add("delivery.drop_speed_mps", "m/s", pos, "... while the MAV is slower than this.",
        &A::delivery, &D::drop_speed_mps);
  t.add("delivery.release_time_s", "s", Range::between(0, 30),
        "After the magnet goes off the MAV stays over the drop point this long.", &A::delivery,
        &D::release_time);
  t.add("delivery.settle_timeout_s", "s", pos,
        "Not settled over the drop point after this long: climb out with the disc and retry.",
        &A::delivery, &D::settle_timeout);
  t.add("delivery.grant_timeout_s", "s", pos,
        "Waiting this long at the waiting point without a grant: drop in the dropping zone.",
        &A::delivery, &D::grant_timeout);
  t.add("delivery.lease_reserve_s", "s", nonneg,
        "Lease (or zone slot) time required beyond the estimated drop leg.", &A::delivery,
        &D::lease_reserve);
  t.add("delivery.rerequest_after_s", "s", nonneg,
        "A lease too short for the drop is released and asked for again after this long.",
        &A::delivery, &D::rerequest_after);
  t.add("delivery.zone.drop_radius_m", "m", Range::between(0, 100),
        "Each slot's drop point in the dropping zone lies this far from the zone's centre.",
        &A::delivery, &D::zone_drop_radius_m);
  t.add("delivery.zone.slot_s", "s", pos,
        "Length of one slot on the shared clock; a MAV is over the zone only in its own slot.",
        &A::delivery, &D::zone_slot);
  t.add("delivery.zone.guard_s", "s", nonneg,
        "Clock disagreement the slots allow for: no start before slot start + this, done by its "
        "end - this.",
        &A::delivery, &D::zone_guard);
  t.add("delivery.held_confirm_s", "s", nonneg,
        "Magnet on and Hall contact this long outside PICKUP means a disc is held: deliver it.",
        &A::held_confirm);

  // Drop-box semaphore client.
  t.add("semaphore.retry_interval_s", "s", pos,
        "A pending lease request is re-sent this often (its keep-alive).", &A::lease,
        &LC::retry_interval);
  t.add("semaphore.unreachable_after_s", "s", pos,
        "No answer from the semaphore server for this long: unreachable (the dropping zone).",
        &A::lease, &LC::unreachable_after);
  t.add("semaphore.safety_margin_s", "s", nonneg,
        "The lease counts as held until this long before the server's expiry (clock offset plus "
        "the time to stop).",
        &A::lease, &LC::safety_margin);

  // The trial's end.
  t.add("trial.duration_s", "s", pos,
        "From START the MAV is back on the ground at its launch point within this long.", &A::trial,
        &T::duration);
  t.add("trial.max_passes", "-", Range::between(0, 1000),
        "Passes over the region, then land at launch; 0: pass after pass while time lasts.",
        &A::trial, &T::max_passes);
  t.add("trial.return_margin_s", "s", nonneg,
        "Added to the estimated way home (distance / speed, descent, touchdown) when deciding to "
        "leave.",
        &A::trial, &T::return_margin);
  return t;
}

}  // namespace

const params::Table<AgentConfig>& agent_params() {
  static const params::Table<AgentConfig> table = build();
  return table;
}

AgentConfig load_agent_params(const std::filesystem::path& file, AgentConfig base) {
  return agent_params().load(file, std::move(base));
}

}  // namespace aerie
