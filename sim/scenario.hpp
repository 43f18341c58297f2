// Scenario of a simulated world, read from YAML (keys documented in README.md, "Simulator", and
// in deploy/scenarios/ch3.yaml). Every field has a default taken from ../shared/data/MBZIRC.md or
// the paper; a key nobody reads is refused (aerie::Config::reject_unknown).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "agent/hal/sim/camera_params.hpp"
#include "protocol/config.hpp"
#include "protocol/geodesy.hpp"
#include "protocol/params.hpp"

namespace aerie::sim {

// A time window in which a sensor delivers nothing (or, for GNSS, reports no fix).
struct Outage {
  double start_s = 0;     // [s] simulated time since the start of the run
  double duration_s = 0;  // [s]
  bool contains(double t) const { return t >= start_s && t < start_s + duration_s; }
};

struct MavModel {
  double mass_kg = 3.5;
  double roll_tau_s = 0.257, pitch_tau_s = 0.259;  // first-order attitude response
  double roll_gain = 0.75, pitch_gain = 0.78;      // steady-state angle / reference
  double yaw_rate_tau_s = 0.1;                     // first-order yaw-rate response
  double yaw_p_gain = 2.0;                         // [1/s] absolute yaw reference -> rate
  double yaw_rate_max = 1.5;                       // [rad/s]
  double drag = 0.01;                              // [1/s] linear drag on air-relative velocity
  double thrust_min = 5.0, thrust_max = 20.0;      // [m/s^2] mass-normalised, when armed
  double tilt_max_deg = 25.0;
  double crash_speed_mps = 2.0;     // impact speed above which a ground contact is a crash
  double collision_radius_m = 1.0;  // MAV-MAV centre distance below which they collide
  double leg_height_m = 0.35;       // body origin above the surface when standing on it
};

struct BatteryModel {
  int cells = 4;
  double capacity_ah = 10.0;
  double internal_resistance_ohm = 0.015;
  double idle_current_a = 1.0;                   // [A] armed at zero thrust (and avionics)
  double current_coeff = 0.15;                   // [A/N^1.5] current = idle + coeff * thrust_N^1.5
  double initial_charge = 1.0;                   // [-] state of charge at the start
  double cell_full_v = 4.2, cell_empty_v = 3.3;  // [V] open-circuit voltage at 100 % / 0 %
};

struct Wind {
  Eigen::Vector3d mean_mps = Eigen::Vector3d::Zero();  // [m/s] [enu]
  double gust_std_mps = 0.0;  // [m/s] standard deviation of each horizontal gust component
  double gust_tau_s = 2.0;    // [s] correlation time of the gusts (first-order filtered noise)
};

struct MavStart {
  int id = 1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu]
  double yaw_deg = 0;
};

struct Objects {
  int static_count = 10;  // red, green, blue in turn
  int moving_count = 6;   // yellow
  int large_count = 3;    // orange
  double moving_speed_max_mps = 5.0 / 3.6;
  double moving_speed_min_mps = 0.3;
  double small_diameter_m = hal::SceneSizes{}.small_diameter_m;
  double small_mass_kg = 0.5, large_mass_kg = 2.0;
  double margin_m = 3.0;  // placement keeps this far from the arena edge and the drop box
  Eigen::Vector2d dropbox = Eigen::Vector2d::Zero();         // [m] [enu] centre of the drop box
  double dropbox_size_m = hal::SceneSizes{}.dropbox_size_m;  // side of the square box opening
  // The dropping zone: a square of this side centred on the drop box (the arena's DZ keepout);
  // an object landing in it outside the box counts as dropped in the zone.
  double dropping_zone_size_m = 10.0;
  // The box's airspace: the box's footprint grown by this margin on every side, from the ground
  // up to this height. Two MAVs inside it at once is a violation (once per pair and occasion;
  // scored from the ground truth, sil/mission_score.hpp: dropbox_violations).
  double dropbox_airspace_margin_m = 1.0;  // [m]
  double dropbox_airspace_height_m = 4.0;  // [m] above the ground (below the fleet's 5-7 m)
  // The ferromagnetic plate on top of every object (what the EPM holds and the Hall sensors
  // see): a disc of this diameter, its centre off the object's centre by a seeded tolerance
  // (uniform in a disc of radius plate_tolerance_m, per object), under a paint layer of seeded
  // thickness (uniform in [paint_min_m, paint_max_m], per object): the air gap the magnet
  // works across (paper: "paint layers thicker than our test objects").
  double plate_diameter_m = 0.16;   // [m] small discs; a large object's whole top is steel
  double plate_tolerance_m = 0.01;  // [m]
  double paint_min_m = 0.00005;     // [m] 0.05 mm
  double paint_max_m = 0.0004;      // [m] 0.4 mm
  bool enabled = true;
};

struct SpeedStep {
  double until_s = 0;  // [s] this speed holds until this time
  double speed_mps = 0;
};

struct Platform {
  bool enabled = false;
  double radius_m = 20.0;
  double centre_distance_m = 55.0;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // [m] [enu] where the straights cross
  double heading_deg = 0;  // [deg] line through the circle centres, from east
  double deck_height_m = 1.5;
  double size_m = hal::SceneSizes{}.deck_size_m;
  // [m] arc length along the track at t = 0 (`start_s: random`: drawn uniformly over the lap
  // from the seed, so seeded runs meet the platform at different places).
  double start_s = 0;
  bool random_start = false;
  std::vector<SpeedStep> schedule{{360, 15 / 3.6}, {720, 10 / 3.6}, {1200, 5 / 3.6}};
};

struct ImuParams {
  double rate_hz = 200;
  double accel_noise_std = 0.02;   // [m/s^2] per sample
  double gyro_noise_std = 0.002;   // [rad/s] per sample
  double accel_bias_std = 0.05;    // [m/s^2] initial bias, per axis
  double gyro_bias_std = 0.005;    // [rad/s] initial bias, per axis
  double accel_bias_walk = 0.001;  // [m/s^2/sqrt(s)] bias random walk
  double gyro_bias_walk = 0.0001;  // [rad/s/sqrt(s)]
  std::vector<Outage> outages;
};

struct VioParams {
  double rate_hz = 30;
  double position_noise_std = 0.01;  // [m] per sample
  double velocity_noise_std = 0.02;  // [m/s]
  double yaw_noise_std = 0.002;      // [rad]
  double position_drift = 0.01;      // [m/sqrt(s)] random walk of the odom origin
  double yaw_drift = 0.0005;         // [rad/sqrt(s)] random walk of the odom yaw
  std::vector<Outage> outages;
};

struct GnssParams {
  double rate_hz = 10;
  double fixed_h_std = 0.02, fixed_v_std = 0.10;  // [m] RTK fixed
  double float_h_std = 0.3, float_v_std = 0.6;    // [m] RTK float
  double single_h_std = 1.5, single_v_std = 3.0;  // [m] no corrections
  double bias_tau_s = 60;        // [s] the float/single error is a slowly varying bias
  double fix_acquire_s = 3.0;    // [s] of fresh corrections before FIXED (float meanwhile)
  double float_after_s = 5.0;    // [s] corrections older than this: FIXED degrades to FLOAT
  double single_after_s = 30.0;  // [s] corrections older than this: SINGLE
  int satellites = 16;
  std::vector<Outage> outages;  // no fix at all (kNone)
};

struct LidarParams {
  double rate_hz = 100, noise_std = 0.02, max_range_m = 40, dropout_prob = 0.0;
  std::vector<Outage> outages;
};

struct BatterySensorParams {
  double rate_hz = 10, noise_std = 0.02;
};

// The electro-permanent magnet (EPM) gripper on its compliant, passively retractable shaft with
// four Hall sensors around the magnet (paper, "Gripper"). No probability anywhere: a pick-up,
// a missed contact and a disc lost in flight follow from the geometry and forces below.
//
// Geometry: the shaft's mount (the pad) is pad_offset_m below the body origin along body -z; at
// rest the shaft holds the magnet face shaft_stroke_m lower and retracts by up to that much
// when pressed (0.3 + 0.05 m: the face is level with the leg tips, 0.35 m). A held object hangs
// with its top at the pad, where it let go of the magnet's axis.
//
// Contact: the face reaches an object's top while over it (a small disc within its radius, a
// large object within its footprint). At that step the contact force is
//   F = v_down * sqrt(shaft_stiffness * m) + max(0, m g - T_z)
// (the MAV of mass m meeting the spring at the relative downward speed v_down, plus the weight
// the thrust does not carry). With the magnet on (at the touch, or switched on while touching)
// the EPM latches only if every threshold holds, checked in this order, else the contact is a
// touch without a hold (PICKUP_FAILED with the failed condition as its detail):
//   too_hard    F > max_contact_force_n: the pad bounces off before the EPM latches
//   offset      the magnet's axis more than max_offset_m from the plate's centre
//   slip        relative horizontal speed pad-object > max_slip_speed_mps (it shears off)
//   tilt        the pad's tilt (body z from vertical) > max_tilt_deg (the ball joint's range)
//   too_heavy   the holding force below the object's weight
// Holding force: holding_force_n * exp(-paint / gap_decay_m) * (part of the magnet's face over
// the plate) * cos(tilt). Held, the object is lost (LOST, "overload") in any step where the
// force it needs, mass * |a + g| (a: the MAV's acceleration), exceeds the holding force.
//
// Hall sensors: contact is reported while the plate is within hall_range_m of the face (paint
// included) and its centre within hall_max_offset_m of the magnet's axis, whether the object
// is held or not; so a touch at the disc's edge is not seen, and a disc held off-centre is not
// seen either.
//
// With the defaults, a contact within 0.05 m of the disc's centre, below 0.3 m/s downwards and
// 0.2 m/s sideways, tilted less than 10 deg, holds every disc (plate tolerance and paint
// included) and the Hall sensors see it; large objects are never lifted (2 kg: 19.6 N against
// at most 18 N).
struct GripperParams {
  double rate_hz = 50;
  double pad_offset_m = 0.3;         // [m] shaft mount below the body origin
  double shaft_stroke_m = 0.05;      // [m] face below the mount at rest; retraction range
  double shaft_stiffness_npm = 300;  // [N/m] of the retracting shaft
  double magnet_diameter_m = 0.04;   // [m] the EPM's face
  double holding_force_n = 18;       // [N] on the objects' plates at zero gap, centred
  double gap_decay_m = 0.001;        // [m] the force falls as exp(-gap / gap_decay_m)
  double max_offset_m = 0.07;        // [m] magnet axis to plate centre, at the latch
  double max_slip_speed_mps = 0.35;  // [m/s] relative horizontal speed at the latch
  double max_tilt_deg = 15;          // [deg] pad tilt at the latch
  double max_contact_force_n = 20;   // [N] contact force at the touch
  double hall_range_m = 0.005;       // [m] face-to-plate distance the Hall sensors see
  double hall_max_offset_m = 0.065;  // [m] plate centre to magnet axis they see
};

struct BaseStation {
  Geodetic position{};  // antenna reference point; defaults to the origin
  bool position_set = false;
  int station_id = 0;
  double arp_period_s = 5.0;          // 1005
  double observation_period_s = 1.0;  // 1077 + 1087 + 1097 MSM7
};

struct Scenario {
  std::string name = "unnamed";
  std::uint64_t seed = 1;
  Geodetic origin{24.4672, 54.6031, 0};
  Eigen::Vector2d arena_size_m{90, 60};  // [m] east x north, centred on the origin
  double physics_rate_hz = 400;
  double truth_rate_hz = 50;  // sim_ground_truth_t on the bus
  double clock_rate_hz = 10;  // sim_clock_t on the bus
  MavModel mav;
  BatteryModel battery;
  Wind wind;
  std::vector<MavStart> mavs{MavStart{}};
  Objects objects;
  Platform platform;
  ImuParams imu;
  VioParams vio;
  GnssParams gnss;
  LidarParams lidar;
  BatterySensorParams battery_sensor;
  GripperParams gripper;
  BaseStation base;
  // Every MAV's camera unless its MavStart has its own. Default: the ch1() preset when the
  // platform is enabled, ch3() otherwise (YAML key `camera`, see deploy/scenarios/ch3.yaml; read
  // by hal::read_scenario_cameras, as an agent process reads it).
  hal::CameraParams camera = hal::CameraParams::ch3();
  // Cameras of MAVs that differ from `camera` (YAML: `camera` in a `mavs` item), by MAV id.
  std::map<int, hal::CameraParams> mav_cameras;

  // The camera of MAV `mav_id` (the scenario's for an id without its own, or not in the list).
  const hal::CameraParams& camera_for(int mav_id) const {
    const auto it = mav_cameras.find(mav_id);
    return it != mav_cameras.end() ? it->second : camera;
  }
  // What the camera needs of the scenario besides the world's poses: the cameras and the sizes
  // of the bodies it draws (equal to hal::load_scenario_cameras of the file this came from).
  hal::ScenarioCameras cameras() const;
  // The sizes the camera draws the bodies with (objects, drop box, platform deck).
  hal::SceneSizes scene_sizes() const;

  // @throws ConfigError naming file, line, column and key for a bad or unknown key.
  static Scenario from_config(const Config& cfg);
  static Scenario load(const std::filesystem::path& file) {
    return from_config(Config::load(file));
  }
};

}  // namespace aerie::sim
