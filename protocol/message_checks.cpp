#include "protocol/message_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

namespace aerie {
namespace limits = message_limits;
namespace {

using Header = aerie_msgs::header_t;

// Collects the first problem of a message. Field names are a stack of (name, index) kept as
// views of literals, so a message that passes costs no allocation; the dotted name is only
// formatted for the problem reported.
class Checker {
 public:
  // Enters field `name` (element `index` of it when index >= 0) until the Scope ends.
  class Scope {
   public:
    Scope(Checker& c, std::string_view name, long index = -1) : c_(c) {
      c_.path_.push_back({name, index});
    }
    ~Scope() { c_.path_.pop_back(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Checker& c_;
  };

  bool ok() const { return problem_.empty(); }
  std::string result() { return std::move(problem_); }

  void fail(std::string_view field, const std::string& what) {
    if (!ok()) return;
    std::string name;
    for (const auto& [n, i] : path_) {
      if (!name.empty()) name += '.';
      name += n;
      if (i >= 0) name += fmt::format("[{}]", i);
    }
    if (!field.empty()) {
      if (!name.empty()) name += '.';
      name += field;
    }
    problem_ = name + " " + what;
  }

  // Finite, within [lo, hi].
  void real(std::string_view field, double v, double lo, double hi) {
    if (!ok()) return;
    if (!std::isfinite(v)) {
      fail(field, fmt::format("= {:g} is not finite", v));
    } else if (v < lo || v > hi) {
      fail(field, fmt::format("= {:g} is outside [{:g}, {:g}]", v, lo, hi));
    }
  }
  void finite(std::string_view field, double v) {
    real(field, v, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  }
  void integer(std::string_view field, std::int64_t v, std::int64_t lo, std::int64_t hi) {
    if (ok() && (v < lo || v > hi)) fail(field, fmt::format("= {} is outside {}..{}", v, lo, hi));
  }
  void agent(std::string_view field, std::int32_t id) { integer(field, id, 1, Header::MAX_AGENT); }
  void position(std::string_view field, const aerie_msgs::vec3_t& p) {
    Scope s(*this, field);
    for (const auto& [axis, v] : {std::pair{"x", p.x}, {"y", p.y}, {"z", p.z}}) {
      real(axis, v, -limits::kMaxOffsetFromOrigin, limits::kMaxOffsetFromOrigin);
    }
  }
  void vector(std::string_view field, const aerie_msgs::vec3_t& v, double max_norm) {
    if (!ok()) return;
    Scope s(*this, field);
    for (const auto& [axis, x] : {std::pair{"x", v.x}, {"y", v.y}, {"z", v.z}}) finite(axis, x);
    const double n = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (ok() && n > max_norm) fail("", fmt::format("has norm {:g} above {:g}", n, max_norm));
  }
  void quaternion(std::string_view field, const double (&q)[4]) {
    if (!ok()) return;
    for (int i = 0; i < 4; ++i) {
      Scope s(*this, field, i);
      finite("", q[i]);
    }
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (ok() && std::abs(n - 1) > limits::kQuaternionNormTolerance)
      fail(field, fmt::format("has norm {:g}, not 1", n));
  }
  // A row-major N x N covariance: finite, its diagonal not negative.
  template <std::size_t NN>
  void covariance(std::string_view field, const double (&c)[NN], std::size_t n) {
    for (std::size_t i = 0; i < NN && ok(); ++i) {
      Scope s(*this, field, static_cast<long>(i));
      finite("", c[i]);
      if (ok() && i % (n + 1) == 0 && c[i] < 0) fail("", fmt::format("= {:g} is negative", c[i]));
    }
  }
  // A length field and the array it sizes.
  void count(std::string_view field, std::int64_t n, std::size_t size, std::int64_t max) {
    integer(field, n, 0, max);
    if (ok() && static_cast<std::size_t>(n) != size)
      fail(field, fmt::format("= {} but {} elements are held", n, size));
  }
  void polygon(std::string_view field, const aerie_msgs::polygon_t& p, long index = -1) {
    if (!ok()) return;
    Scope s(*this, field, index);
    count("num_points", p.num_points, p.east.size(), limits::kMaxPolygonVertices);
    if (ok() && p.north.size() != p.east.size())
      fail("north", fmt::format("holds {} elements, east {}", p.north.size(), p.east.size()));
    for (std::size_t i = 0; i < p.east.size() && ok(); ++i) {
      const double b = limits::kMaxOffsetFromOrigin;
      {
        Scope e(*this, "east", static_cast<long>(i));
        real("", p.east[i], -b, b);
      }
      Scope n(*this, "north", static_cast<long>(i));
      real("", p.north[i], -b, b);
    }
  }
  void region(std::string_view field, const aerie_msgs::region_t& r, long index = -1) {
    if (!ok()) return;
    Scope s(*this, field, index);
    polygon("outer", r.outer);
    count("num_holes", r.num_holes, r.holes.size(), limits::kMaxHoles);
    for (std::size_t i = 0; i < r.holes.size() && ok(); ++i)
      polygon("holes", r.holes[i], static_cast<long>(i));
  }
  void arena(std::string_view field, const aerie_msgs::arena_t& a) {
    if (!ok()) return;
    Scope s(*this, field);
    real("origin_latitude", a.origin_latitude, -90, 90);
    real("origin_longitude", a.origin_longitude, -180, 180);
    real("origin_height", a.origin_height, -limits::kMaxHeight, limits::kMaxHeight);
    region("boundary", a.boundary);
    count("num_keepouts", a.num_keepouts, a.keepouts.size(), limits::kMaxKeepouts);
    for (std::size_t i = 0; i < a.keepouts.size() && ok(); ++i)
      polygon("keepouts", a.keepouts[i], static_cast<long>(i));
    position("dropbox", a.dropbox);
    if (!a.dropping_zone.east.empty() || a.dropping_zone.num_points != 0)
      polygon("dropping_zone", a.dropping_zone);
  }
  void probability(std::string_view field, double v) { real(field, v, 0, 1); }

 private:
  std::vector<std::pair<std::string_view, long>> path_;
  std::string problem_;
};

}  // namespace

std::string check_enu_position(double x, double y, double z, const std::string& what) {
  Checker c;
  c.position(what, aerie_msgs::vec3_t{x, y, z});
  return c.result();
}

std::string check_message(const aerie_msgs::ack_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("subject", m.subject, aerie_msgs::ack_t::SUBJECT_MISSION,
            aerie_msgs::ack_t::SUBJECT_COMMAND);
  return c.result();
}

std::string check_message(const aerie_msgs::agent_status_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("mission_state", m.mission_state.value, 0, aerie_msgs::mission_state_t::PLATFORM_LAND);
  c.integer("mission_id", m.mission_id, 0, INT64_MAX);
  c.real("battery_voltage", m.battery_voltage, 0, limits::kMaxBatteryVoltage);
  c.probability("battery_remaining", m.battery_remaining);
  c.integer("rtk_fix", m.rtk_fix.value, 0, aerie_msgs::rtk_fix_t::FIXED);
  c.integer("rtk_satellites", m.rtk_satellites, 0, 1'000);
  c.finite("rtk_correction_age", m.rtk_correction_age);
  c.integer("estimator_health", m.estimator_health.value, 0,
            aerie_msgs::estimator_health_t::FAILED);
  c.integer("waypoint_count", m.waypoint_count, 0, limits::kMaxWaypoints);
  // Not bounded by waypoint_count: a status sent while a new mission replaces the old one may
  // still carry the old mission's index.
  c.integer("waypoint_index", m.waypoint_index, 0, limits::kMaxWaypoints);
  c.integer("objects_carried", m.objects_carried, 0, INT16_MAX);
  c.integer("objects_delivered", m.objects_delivered, 0, INT16_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::command_t& m) {
  Checker c;
  if (m.target != aerie_msgs::command_t::FLEET) c.agent("target", m.target);
  c.integer("command_id", m.command_id, 0, INT64_MAX);
  c.integer("kind", m.kind.value, 0, aerie_msgs::command_kind_t::RETURN_TO_LAUNCH);
  return c.result();
}

std::string check_message(const aerie_msgs::dropbox_deny_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("request_id", m.request_id, 0, INT64_MAX);
  c.integer("fencing_token", m.fencing_token, 0, INT64_MAX);
  c.integer("reason", m.reason, 0, aerie_msgs::dropbox_deny_t::BAD_SIGNATURE);
  c.integer("queue_position", m.queue_position, 0, INT32_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::dropbox_grant_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("request_id", m.request_id, 0, INT64_MAX);
  c.integer("fencing_token", m.fencing_token, 1, INT64_MAX);
  c.integer("lease_expiry_utime", m.lease_expiry_utime, 0, INT64_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::dropbox_release_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("fencing_token", m.fencing_token, 0, INT64_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::dropbox_request_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("request_id", m.request_id, 0, INT64_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::heartbeat_t& m) {
  Checker c;
  c.integer("role", m.role, 0, aerie_msgs::heartbeat_t::ROLE_OPERATOR);
  c.real("uptime", m.uptime, 0, std::numeric_limits<double>::max());
  return c.result();
}

std::string check_message(const aerie_msgs::mission_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("mission_id", m.mission_id, 1, INT64_MAX);
  c.arena("arena", m.arena);
  c.count("num_regions", m.num_regions, m.regions.size(), limits::kMaxRegions);
  for (std::size_t i = 0; i < m.regions.size() && c.ok(); ++i)
    c.region("regions", m.regions[i], static_cast<long>(i));
  c.position("launch", m.launch);
  if (c.ok() && !(m.altitude > 0))
    c.fail("altitude", fmt::format("= {} is not positive", m.altitude));
  c.real("altitude", m.altitude, 0, limits::kMaxAltitude);
  if (c.ok() && !(m.speed > 0)) c.fail("speed", fmt::format("= {} is not positive", m.speed));
  c.real("speed", m.speed, 0, limits::kMaxMissionSpeed);
  if (c.ok() && !(m.acceleration > 0))
    c.fail("acceleration", fmt::format("= {} is not positive", m.acceleration));
  c.real("acceleration", m.acceleration, 0, limits::kMaxMissionAcceleration);
  c.count("num_waypoints", m.num_waypoints, m.waypoints.size(), limits::kMaxWaypoints);
  for (std::size_t i = 0; i < m.waypoints.size() && c.ok(); ++i) {
    Checker::Scope s(c, "waypoints", static_cast<long>(i));
    const aerie_msgs::waypoint_t& w = m.waypoints[i];
    c.position("position", w.position);
    if (!std::isnan(w.yaw)) c.finite("yaw", w.yaw);
    c.real("speed", w.speed, 0, limits::kMaxMissionSpeed);
  }
  c.integer("start_index", m.start_index, 0, std::max(m.num_waypoints, 0));
  c.integer("task", m.task, aerie_msgs::mission_t::TASK_EXPLORE_AND_PICK,
            aerie_msgs::mission_t::TASK_LAND_ON_PLATFORM);
  c.real("track_centre[0]", m.track_centre[0], -limits::kMaxOffsetFromOrigin,
         limits::kMaxOffsetFromOrigin);
  c.real("track_centre[1]", m.track_centre[1], -limits::kMaxOffsetFromOrigin,
         limits::kMaxOffsetFromOrigin);
  c.real("track_heading_deg", m.track_heading_deg, -360, 360);
  return c.result();
}

std::string check_message(const aerie_msgs::object_report_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.integer("event", m.event, 0, aerie_msgs::object_report_t::DROPPED_IN_ZONE);
  c.integer("color", m.color.value, 0, aerie_msgs::object_color_t::ORANGE);
  c.position("position", m.position);
  c.real("position_variance", m.position_variance, 0, std::numeric_limits<double>::max());
  c.probability("confidence", m.confidence);
  return c.result();
}

std::string check_message(const aerie_msgs::odometry_t& m) {
  Checker c;
  c.agent("agent_id", m.agent_id);
  c.position("position", m.position);
  c.quaternion("orientation", m.orientation);
  c.vector("velocity", m.velocity, limits::kMaxSpeed);
  c.vector("angular_velocity", m.angular_velocity, limits::kMaxAngularRate);
  c.covariance("pose_covariance", m.pose_covariance, 6);
  c.covariance("twist_covariance", m.twist_covariance, 6);
  return c.result();
}

std::string check_message(const aerie_msgs::operator_reply_t& m) {
  Checker c;
  c.integer("request_id", m.request_id, 0, INT64_MAX);
  c.integer("command_id", m.command_id, 0, INT64_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::rtcm_relay_health_t& m) {
  Checker c;
  c.integer("source_state", m.source_state, 0, aerie_msgs::rtcm_relay_health_t::FINISHED);
  c.real("bytes_per_s", m.bytes_per_s, 0, std::numeric_limits<double>::max());
  c.real("frames_per_s", m.frames_per_s, 0, std::numeric_limits<double>::max());
  c.finite("last_frame_age", m.last_frame_age);
  for (const auto& [name, l] : {std::pair{"lcm", &m.lcm}, {"udp", &m.udp}}) {
    Checker::Scope s(c, name);
    c.real("bytes_per_s", l->bytes_per_s, 0, std::numeric_limits<double>::max());
    c.real("frames_per_s", l->frames_per_s, 0, std::numeric_limits<double>::max());
    c.finite("last_frame_age", l->last_frame_age);
  }
  return c.result();
}

std::string check_message(const aerie_msgs::rtcm_t& m) {
  Checker c;
  c.integer("relay_seq", m.relay_seq, 1, INT64_MAX);
  c.integer("link", m.link, aerie_msgs::rtcm_t::LINK_LCM, aerie_msgs::rtcm_t::LINK_UDP_BROADCAST);
  c.integer("length", m.length, limits::kMinRtcmFrame, limits::kMaxRtcmFrame);
  if (c.ok() && m.frame.size() != static_cast<std::size_t>(m.length))
    c.fail("length", fmt::format("= {} but {} bytes are held", m.length, m.frame.size()));
  if (c.ok() && m.frame[0] != 0xD3)
    c.fail("frame", fmt::format("starts with 0x{:02X}, not the RTCM 3 preamble 0xD3", m.frame[0]));
  if (c.ok()) {
    const int payload = ((m.frame[1] & 0x03) << 8) | m.frame[2];
    if (payload + 6 != m.length)
      c.fail("frame", fmt::format("declares {} payload bytes, {} are held", payload, m.length - 6));
  }
  return c.result();
}

std::string check_message(const aerie_msgs::sim_actuator_t& m) {
  using A = aerie_msgs::sim_actuator_t;
  Checker c;
  c.agent("mav_id", m.mav_id);
  // After KIND_RTCM: 4, the camera driver's progress (sim_actuator_t.lcm).
  c.integer("kind", m.kind, A::KIND_ATTITUDE, A::KIND_RTCM + 1);
  if (m.kind == A::KIND_ATTITUDE) {
    c.finite("roll", m.roll);
    c.finite("pitch", m.pitch);
    if (m.yaw_absolute) c.finite("yaw", m.yaw);
    if (!m.yaw_absolute)
      c.real("yaw_rate", m.yaw_rate, -limits::kMaxAngularRate, limits::kMaxAngularRate);
    c.real("thrust", m.thrust, -limits::kMaxAcceleration, limits::kMaxAcceleration);
  }
  c.count("rtcm_length", m.rtcm_length, m.rtcm.size(), 64 * limits::kMaxRtcmFrame);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_autopilot_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  c.integer("applied_seq", m.applied_seq, 0, INT64_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_battery_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  c.real("voltage", m.voltage, 0, limits::kMaxBatteryVoltage);
  c.real("current", m.current, -limits::kMaxBatteryCurrent, limits::kMaxBatteryCurrent);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_clock_t& m) {
  Checker c;
  c.integer("sim_utime", m.sim_utime, 0, INT64_MAX);
  c.real("rate", m.rate, 0, limits::kMaxClockRate);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_event_t& m) {
  Checker c;
  c.finite("t_s", m.t_s);
  c.integer("kind", m.kind.value, 0, aerie_msgs::sim_event_kind_t::FIX);
  c.finite("value", m.value);
  c.integer("kind_count", m.kind_count, 0, INT32_MAX);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_gnss_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  c.integer("fix", m.fix.value, 0, aerie_msgs::rtk_fix_t::FIXED);
  c.integer("satellites", m.satellites, 0, 1'000);
  if (m.fix.value != aerie_msgs::rtk_fix_t::NONE) {
    c.real("latitude", m.latitude, -90, 90);
    c.real("longitude", m.longitude, -180, 180);
    c.real("height", m.height, -limits::kMaxHeight, limits::kMaxHeight);
    c.covariance("covariance", m.covariance, 3);
  }
  return c.result();
}

std::string check_message(const aerie_msgs::sim_gripper_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_ground_truth_t& m) {
  Checker c;
  c.integer("start_utime", m.start_utime, 0, INT64_MAX);
  c.count("num_bodies", m.num_bodies, m.bodies.size(), limits::kMaxBodies);
  for (std::size_t i = 0; i < m.bodies.size() && c.ok(); ++i) {
    Checker::Scope s(c, "bodies", static_cast<long>(i));
    const aerie_msgs::body_state_t& b = m.bodies[i];
    c.integer("kind", b.kind, aerie_msgs::body_state_t::KIND_MAV,
              aerie_msgs::body_state_t::KIND_PLATFORM);
    c.position("position", b.position);
    c.quaternion("orientation", b.orientation);
    c.vector("velocity", b.velocity, limits::kMaxSpeed);
    c.integer("color", b.color.value, 0, aerie_msgs::object_color_t::ORANGE);
  }
  return c.result();
}

std::string check_message(const aerie_msgs::sim_imu_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  c.count("num_samples", m.num_samples, m.samples.size(), limits::kMaxImuSamples);
  for (std::size_t i = 0; i < m.samples.size() && c.ok(); ++i) {
    Checker::Scope s(c, "samples", static_cast<long>(i));
    c.integer("utime", m.samples[i].utime, 0, INT64_MAX);
    c.vector("accel", m.samples[i].accel, limits::kMaxAcceleration);
    c.vector("gyro", m.samples[i].gyro, limits::kMaxAngularRate);
  }
  return c.result();
}

std::string check_message(const aerie_msgs::sim_range_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  if (m.valid) c.real("range", m.range, 0, limits::kMaxOffsetFromOrigin);
  return c.result();
}

std::string check_message(const aerie_msgs::sim_vio_t& m) {
  Checker c;
  c.agent("mav_id", m.mav_id);
  c.position("position", m.position);
  c.quaternion("orientation", m.orientation);
  c.vector("velocity", m.velocity, limits::kMaxSpeed);
  c.covariance("pose_covariance", m.pose_covariance, 6);
  c.covariance("velocity_covariance", m.velocity_covariance, 3);
  return c.result();
}

}  // namespace aerie
