#include "sim/scenario.hpp"

#include "protocol/constants.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

namespace aerie::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

void read(const Config& c, std::string_view key, double& v) { v = c.get_or<double>(key, v); }
void read(const Config& c, std::string_view key, int& v) { v = c.get_or<int>(key, v); }
void read(const Config& c, std::string_view key, bool& v) { v = c.get_or<bool>(key, v); }

void positive(const Config& c, std::string_view key, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw c.error(key, "must be positive");
}

Eigen::Vector3d vec3(const Config& c, std::string_view key, Eigen::Vector3d fallback) {
  if (!c.has(key)) return fallback;
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 3) throw c.error(key, "expected 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d vec2(const Config& c, std::string_view key, Eigen::Vector2d fallback) {
  if (!c.has(key)) return fallback;
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 2) throw c.error(key, "expected 2 numbers [x, y]");
  return {v[0], v[1]};
}

Geodetic geodetic(const Config& c, Geodetic g) {
  g.latitude_deg = c.get_or<double>("latitude_deg", g.latitude_deg);
  g.longitude_deg = c.get_or<double>("longitude_deg", g.longitude_deg);
  g.height_m = c.get_or<double>("height_m", g.height_m);
  if (std::abs(g.latitude_deg) > 90 || std::abs(g.longitude_deg) > 180)
    throw c.error("", "latitude or longitude out of range");
  return g;
}

std::vector<Outage> outages(const Config& c) {
  std::vector<Outage> out;
  if (!c.has("outages")) return out;
  for (const Config& o : c.children("outages")) {
    Outage w{o.get<double>("start_s"), o.get<double>("duration_s")};
    if (w.duration_s < 0) throw o.error("duration_s", "must not be negative");
    out.push_back(w);
  }
  return out;
}

void rate(const Config& c, double& r) {
  read(c, "rate_hz", r);
  positive(c, "rate_hz", r);
}

}  // namespace

Scenario Scenario::from_config(const Config& cfg) {
  Scenario s;
  // The camera keys and the sizes the camera draws: read as an agent process reads them.
  hal::ScenarioCameras cams = hal::read_scenario_cameras(cfg);
  s.camera = std::move(cams.camera);
  s.mav_cameras = std::move(cams.mav_cameras);
  s.objects.small_diameter_m = cams.sizes.small_diameter_m;
  s.objects.dropbox_size_m = cams.sizes.dropbox_size_m;
  s.platform.size_m = cams.sizes.deck_size_m;
  s.name = cfg.get_or<std::string>("name", s.name);
  s.seed = static_cast<std::uint64_t>(cfg.get_or<std::int64_t>("seed", 1));
  if (auto o = cfg.child_if("origin")) s.origin = geodetic(*o, s.origin);
  if (auto a = cfg.child_if("arena")) {
    s.arena_size_m = vec2(*a, "size_m", s.arena_size_m);
    for (double v : {s.arena_size_m.x(), s.arena_size_m.y()}) {
      if (!std::isfinite(v) || !(v > 0) || v > kMaxArenaExtent) {
        throw a->error("size_m", "each side must be positive and at most " +
                                     std::to_string(static_cast<int>(kMaxArenaExtent)) +
                                     " m, got " + std::to_string(v));
      }
    }
  }
  if (auto p = cfg.child_if("physics")) {
    read(*p, "rate_hz", s.physics_rate_hz);
    positive(*p, "rate_hz", s.physics_rate_hz);
    read(*p, "truth_rate_hz", s.truth_rate_hz);
    positive(*p, "truth_rate_hz", s.truth_rate_hz);
    read(*p, "clock_rate_hz", s.clock_rate_hz);
    positive(*p, "clock_rate_hz", s.clock_rate_hz);
  }
  if (auto m = cfg.child_if("mav_model")) {
    MavModel& v = s.mav;
    read(*m, "mass_kg", v.mass_kg);
    positive(*m, "mass_kg", v.mass_kg);
    read(*m, "roll_tau_s", v.roll_tau_s);
    positive(*m, "roll_tau_s", v.roll_tau_s);
    read(*m, "pitch_tau_s", v.pitch_tau_s);
    positive(*m, "pitch_tau_s", v.pitch_tau_s);
    read(*m, "roll_gain", v.roll_gain);
    read(*m, "pitch_gain", v.pitch_gain);
    read(*m, "yaw_rate_tau_s", v.yaw_rate_tau_s);
    positive(*m, "yaw_rate_tau_s", v.yaw_rate_tau_s);
    read(*m, "yaw_p_gain", v.yaw_p_gain);
    read(*m, "yaw_rate_max", v.yaw_rate_max);
    read(*m, "drag", v.drag);
    read(*m, "thrust_min", v.thrust_min);
    read(*m, "thrust_max", v.thrust_max);
    if (v.thrust_max < v.thrust_min) throw m->error("thrust_max", "must be >= thrust_min");
    read(*m, "tilt_max_deg", v.tilt_max_deg);
    positive(*m, "tilt_max_deg", v.tilt_max_deg);
    read(*m, "crash_speed_mps", v.crash_speed_mps);
    read(*m, "collision_radius_m", v.collision_radius_m);
    read(*m, "leg_height_m", v.leg_height_m);
  }
  if (auto b = cfg.child_if("battery")) {
    BatteryModel& v = s.battery;
    read(*b, "cells", v.cells);
    read(*b, "capacity_ah", v.capacity_ah);
    positive(*b, "capacity_ah", v.capacity_ah);
    read(*b, "internal_resistance_ohm", v.internal_resistance_ohm);
    read(*b, "idle_current_a", v.idle_current_a);
    read(*b, "current_coeff", v.current_coeff);
    read(*b, "initial_charge", v.initial_charge);
    read(*b, "cell_full_v", v.cell_full_v);
    read(*b, "cell_empty_v", v.cell_empty_v);
  }
  if (auto w = cfg.child_if("wind")) {
    s.wind.mean_mps = vec3(*w, "mean_mps", s.wind.mean_mps);
    read(*w, "gust_std_mps", s.wind.gust_std_mps);
    read(*w, "gust_tau_s", s.wind.gust_tau_s);
    positive(*w, "gust_tau_s", s.wind.gust_tau_s);
  }
  if (cfg.has("mavs")) {
    s.mavs.clear();
    for (const Config& m : cfg.children("mavs")) {
      MavStart st;
      st.id = m.get<int>("id");
      if (st.id < 1 || st.id > 999) throw m.error("id", "must be 1..999");
      for (const MavStart& other : s.mavs)
        if (other.id == st.id) throw m.error("id", "duplicate MAV id");
      st.position = vec3(m, "position", st.position);
      st.yaw_deg = m.get_or<double>("yaw_deg", 0);
      s.mavs.push_back(st);
    }
  }
  if (auto o = cfg.child_if("objects")) {
    Objects& v = s.objects;
    read(*o, "enabled", v.enabled);
    read(*o, "static_count", v.static_count);
    read(*o, "moving_count", v.moving_count);
    read(*o, "large_count", v.large_count);
    read(*o, "moving_speed_max_mps", v.moving_speed_max_mps);
    read(*o, "moving_speed_min_mps", v.moving_speed_min_mps);
    read(*o, "small_mass_kg", v.small_mass_kg);
    read(*o, "large_mass_kg", v.large_mass_kg);
    read(*o, "margin_m", v.margin_m);
    v.dropbox = vec2(*o, "dropbox", v.dropbox);
    read(*o, "dropping_zone_size_m", v.dropping_zone_size_m);
    read(*o, "dropbox_airspace_margin_m", v.dropbox_airspace_margin_m);
    read(*o, "dropbox_airspace_height_m", v.dropbox_airspace_height_m);
    read(*o, "plate_diameter_m", v.plate_diameter_m);
    positive(*o, "plate_diameter_m", v.plate_diameter_m);
    read(*o, "plate_tolerance_m", v.plate_tolerance_m);
    read(*o, "paint_min_m", v.paint_min_m);
    read(*o, "paint_max_m", v.paint_max_m);
    if (!(v.plate_tolerance_m >= 0)) throw o->error("plate_tolerance_m", "must not be negative");
    if (!(v.paint_min_m >= 0)) throw o->error("paint_min_m", "must not be negative");
    if (!(v.paint_max_m >= v.paint_min_m) || !std::isfinite(v.paint_max_m))
      throw o->error("paint_max_m", "must be finite and >= paint_min_m");
    positive(*o, "dropbox_size_m", v.dropbox_size_m);
    if (!(v.dropping_zone_size_m >= v.dropbox_size_m) || !std::isfinite(v.dropping_zone_size_m))
      throw o->error("dropping_zone_size_m", "must be finite and >= dropbox_size_m");
    if (!(v.dropbox_airspace_margin_m >= 0) || !std::isfinite(v.dropbox_airspace_margin_m))
      throw o->error("dropbox_airspace_margin_m", "must be finite and >= 0");
    positive(*o, "dropbox_airspace_height_m", v.dropbox_airspace_height_m);
    if (v.static_count < 0 || v.moving_count < 0 || v.large_count < 0)
      throw o->error("", "object counts must not be negative");
  } else {
    s.objects.enabled = true;
  }
  if (auto p = cfg.child_if("platform")) {
    Platform& v = s.platform;
    v.enabled = p->get_or<bool>("enabled", true);
    read(*p, "radius_m", v.radius_m);
    read(*p, "centre_distance_m", v.centre_distance_m);
    if (v.centre_distance_m <= v.radius_m)
      throw p->error("centre_distance_m", "must exceed radius_m");
    v.centre_m = vec2(*p, "centre_m", v.centre_m);
    read(*p, "heading_deg", v.heading_deg);
    read(*p, "deck_height_m", v.deck_height_m);
    if (p->has("start_s")) {
      if (p->get<std::string>("start_s") == "random") {
        v.random_start = true;
      } else {
        v.start_s = p->get<double>("start_s");
        if (!std::isfinite(v.start_s))
          throw p->error("start_s", "must be a finite arc length [m] or 'random'");
      }
    }
    if (p->has("schedule")) {
      v.schedule.clear();
      for (const Config& st : p->children("schedule"))
        v.schedule.push_back({st.get<double>("until_s"), st.get<double>("speed_kmh") / 3.6});
    }
  }
  if (auto sc = cfg.child_if("sensors")) {
    if (auto c = sc->child_if("imu")) {
      ImuParams& v = s.imu;
      rate(*c, v.rate_hz);
      read(*c, "accel_noise_std", v.accel_noise_std);
      read(*c, "gyro_noise_std", v.gyro_noise_std);
      read(*c, "accel_bias_std", v.accel_bias_std);
      read(*c, "gyro_bias_std", v.gyro_bias_std);
      read(*c, "accel_bias_walk", v.accel_bias_walk);
      read(*c, "gyro_bias_walk", v.gyro_bias_walk);
      v.outages = outages(*c);
    }
    if (auto c = sc->child_if("vio")) {
      VioParams& v = s.vio;
      rate(*c, v.rate_hz);
      read(*c, "position_noise_std", v.position_noise_std);
      read(*c, "velocity_noise_std", v.velocity_noise_std);
      read(*c, "yaw_noise_std", v.yaw_noise_std);
      read(*c, "position_drift", v.position_drift);
      read(*c, "yaw_drift", v.yaw_drift);
      v.outages = outages(*c);
    }
    if (auto c = sc->child_if("gnss")) {
      GnssParams& v = s.gnss;
      rate(*c, v.rate_hz);
      read(*c, "fixed_h_std", v.fixed_h_std);
      read(*c, "fixed_v_std", v.fixed_v_std);
      read(*c, "float_h_std", v.float_h_std);
      read(*c, "float_v_std", v.float_v_std);
      read(*c, "single_h_std", v.single_h_std);
      read(*c, "single_v_std", v.single_v_std);
      read(*c, "bias_tau_s", v.bias_tau_s);
      positive(*c, "bias_tau_s", v.bias_tau_s);
      read(*c, "fix_acquire_s", v.fix_acquire_s);
      read(*c, "float_after_s", v.float_after_s);
      read(*c, "single_after_s", v.single_after_s);
      if (v.single_after_s < v.float_after_s)
        throw c->error("single_after_s", "must be >= float_after_s");
      read(*c, "satellites", v.satellites);
      v.outages = outages(*c);
    }
    if (auto c = sc->child_if("lidar")) {
      LidarParams& v = s.lidar;
      rate(*c, v.rate_hz);
      read(*c, "noise_std", v.noise_std);
      read(*c, "max_range_m", v.max_range_m);
      read(*c, "dropout_prob", v.dropout_prob);
      v.outages = outages(*c);
    }
    if (auto c = sc->child_if("battery")) {
      rate(*c, s.battery_sensor.rate_hz);
      read(*c, "noise_std", s.battery_sensor.noise_std);
    }
    if (auto c = sc->child_if("gripper")) {
      GripperParams& v = s.gripper;
      rate(*c, v.rate_hz);
      read(*c, "pad_offset_m", v.pad_offset_m);
      for (auto [key, value] :
           {std::pair<const char*, double*>{"shaft_stroke_m", &v.shaft_stroke_m},
            {"shaft_stiffness_npm", &v.shaft_stiffness_npm},
            {"magnet_diameter_m", &v.magnet_diameter_m},
            {"holding_force_n", &v.holding_force_n},
            {"gap_decay_m", &v.gap_decay_m},
            {"max_offset_m", &v.max_offset_m},
            {"max_slip_speed_mps", &v.max_slip_speed_mps},
            {"max_tilt_deg", &v.max_tilt_deg},
            {"max_contact_force_n", &v.max_contact_force_n},
            {"hall_range_m", &v.hall_range_m},
            {"hall_max_offset_m", &v.hall_max_offset_m}}) {
        read(*c, key, *value);
        positive(*c, key, *value);
      }
    }
  }
  if (auto b = cfg.child_if("base")) {
    if (auto p = b->child_if("position")) {
      s.base.position = geodetic(*p, s.origin);
      s.base.position_set = true;
    }
    read(*b, "station_id", s.base.station_id);
    if (s.base.station_id < 0 || s.base.station_id > 4095)
      throw b->error("station_id", "must be 0..4095");
    read(*b, "arp_period_s", s.base.arp_period_s);
    positive(*b, "arp_period_s", s.base.arp_period_s);
    read(*b, "observation_period_s", s.base.observation_period_s);
    positive(*b, "observation_period_s", s.base.observation_period_s);
  }
  if (!s.base.position_set) s.base.position = s.origin;
  cfg.reject_unknown();
  return s;
}

hal::ScenarioCameras Scenario::cameras() const {
  hal::ScenarioCameras c;
  c.camera = camera;
  c.mav_cameras = mav_cameras;
  c.sizes = scene_sizes();
  return c;
}

hal::SceneSizes Scenario::scene_sizes() const {
  hal::SceneSizes z;
  z.small_diameter_m = objects.small_diameter_m;
  z.dropbox_size_m = objects.dropbox_size_m;
  z.deck_size_m = platform.size_m;
  return z;
}

}  // namespace aerie::sim
