// A small flight log written by the real Recorder from real encoded messages on the in-process
// bus, on the lockstep executor (times exact): for the logged fleet's and the replay's tests.
//
// From kFlightStart, over 20 s: agents 1 and 2 send a heartbeat, a status and an odometry every
// 200 ms, MAV k at east = k + t [m] (t seconds into the flight), north = 2k, up 5; agent 2 falls
// silent at 10 s. The ground station sends agent k's mission (mission id 100 + k, two
// waypoints) at 0.5 s, agent 1 acknowledges at 1 s and agent 3 (mission 103) never answers; the
// drop box is granted to agent 1 at 4 s for 5 s and released at 6 s, granted to agent 2 at 8 s
// for 3 s (it expires at 11 s); one forged odometry for agent 1 signed as sent by agent 2 at 3 s.
// One ground-station event a second ("tick N", level INFO; WARNING at N = 7).
#pragma once

#include <chrono>
#include <filesystem>
#include <string>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/dropbox_grant_t.hpp"
#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"

namespace aerie::test {

inline const Time kFlightStart = from_utime(1'700'000'000'000'000);
inline constexpr double kFlightSeconds = 20;

inline aerie_msgs::header_t header_of(std::int32_t sender, Time at) {
  aerie_msgs::header_t h{};
  h.sender = sender;
  h.utime = to_utime(at);
  return h;
}

inline aerie_msgs::mission_t synthetic_mission(int agent) {
  aerie_msgs::mission_t m{};
  m.agent_id = agent;
  m.mission_id = 100 + agent;
  auto square = [](double x0, double y0, double x1, double y1) {
    aerie_msgs::polygon_t p{};
    p.num_points = 4;
    p.east = {x0, x1, x1, x0};
    p.north = {y0, y0, y1, y1};
    return p;
  };
  m.arena.boundary.outer = square(-30, -30, 30, 30);
  m.arena.num_keepouts = 1;
  m.arena.keepouts.push_back(square(-5, -5, 5, 5));
  m.arena.dropping_zone = m.arena.keepouts.back();
  m.arena.dropbox.x = 10;
  m.arena.dropbox.y = 12;
  m.num_regions = 1;
  aerie_msgs::region_t r{};
  r.outer = square(-30, -30 + 20 * (agent - 1), 30, -10 + 20 * (agent - 1));
  m.regions.push_back(r);
  m.launch.x = agent;
  m.launch.y = -25;
  m.altitude = 4 + agent;
  m.speed = 2;
  m.acceleration = 1;
  m.num_waypoints = 2;
  m.waypoints.resize(2);
  m.waypoints[0].position.x = -20;
  m.waypoints[0].position.y = 10.0 * agent;
  m.waypoints[0].position.z = m.altitude;
  m.waypoints[1].position.x = 20;
  m.waypoints[1].position.y = 10.0 * agent;
  m.waypoints[1].position.z = m.altitude;
  return m;
}

// Writes the flight into `file` (replaced).
inline void write_synthetic_flight(const std::filesystem::path& file) {
  using namespace std::chrono_literals;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(file.string() + suffix);
  LockstepExecutor ex(kFlightStart);
  InProcessBus bus(ex);
  RecorderOptions ro;
  ro.database = file;
  ro.flight_name = "synthetic";
  ro.checkpoint_pages = 0;
  {
    Recorder recorder(bus, ex, ro);
    const auto pub = [&](std::string_view channel, const auto& msg) {
      bus.publish(std::string(channel), encode(msg));
    };
    using H = aerie_msgs::header_t;
    std::vector<TimerHandle> timers;
    for (int step = 0; step <= 100; ++step) {
      const Duration at = step * 200ms;
      timers.push_back(ex.after(at, [&, at, step] {
        const Time now = ex.now();
        const double t = to_seconds(at);
        for (int k = 1; k <= 2; ++k) {
          if (k == 2 && t >= 10) continue;
          aerie_msgs::heartbeat_t hb{};
          hb.header = header_of(k, now);
          hb.role = aerie_msgs::heartbeat_t::ROLE_AGENT;
          pub(channels::kHeartbeat, hb);
          aerie_msgs::agent_status_t s{};
          s.header = header_of(k, now);
          s.agent_id = k;
          s.mission_state.value =
              t < 2 ? aerie_msgs::mission_state_t::IDLE : aerie_msgs::mission_state_t::EXPLORE;
          s.mission_id = t < 1 ? 0 : 100 + k;
          s.battery_voltage = 16.0;
          s.battery_remaining = 1.0 - 0.01 * t;
          s.rtk_satellites = 12;
          s.rtk_correction_age = 0.5;
          s.waypoint_index = t < 5 ? 0 : 1;
          s.waypoint_count = 2;
          pub(channels::kAgentStatus, s);
          aerie_msgs::odometry_t o{};
          o.header = header_of(k, now);
          o.agent_id = k;
          o.position.x = k + t;
          o.position.y = 2.0 * k;
          o.position.z = 5;
          o.velocity.x = 1;
          o.orientation[0] = 1;
          pub(channels::kOdometry, o);
        }
        if (step % 5 == 0)
          recorder.record_event(0, step == 35 ? "WARNING" : "INFO",
                                "tick " + std::to_string(step / 5));
      }));
    }
    timers.push_back(ex.after(500ms, [&] {
      for (int k = 1; k <= 3; ++k) {
        aerie_msgs::mission_t m = synthetic_mission(k);
        m.header = header_of(H::GROUND_STATION, ex.now());
        pub(channels::mission(k), m);
      }
    }));
    timers.push_back(ex.after(1s, [&] {
      aerie_msgs::ack_t a{};
      a.header = header_of(1, ex.now());
      a.agent_id = 1;
      a.subject = aerie_msgs::ack_t::SUBJECT_MISSION;
      a.ref_id = 101;
      a.accepted = true;
      pub(channels::kAck, a);
    }));
    timers.push_back(ex.after(3s + 100ms, [&] {
      aerie_msgs::odometry_t o{};
      o.header = header_of(2, ex.now());
      o.agent_id = 1;
      o.position.x = -99;
      o.orientation[0] = 1;
      pub(channels::kOdometry, o);
    }));
    const auto grant = [&](Duration at, int agent, std::int64_t token, Duration lease) {
      timers.push_back(ex.after(at, [&, agent, token, lease] {
        aerie_msgs::dropbox_grant_t g{};
        g.header = header_of(H::GROUND_STATION, ex.now());
        g.agent_id = agent;
        g.request_id = token;
        g.fencing_token = token;
        g.lease_expiry_utime = to_utime(ex.now() + lease);
        pub(channels::kDropboxGrant, g);
      }));
    };
    grant(4s, 1, 1, 5s);
    timers.push_back(ex.after(6s, [&] {
      aerie_msgs::dropbox_release_t r{};
      r.header = header_of(1, ex.now());
      r.agent_id = 1;
      r.fencing_token = 1;
      pub(channels::kDropboxRelease, r);
    }));
    grant(8s, 2, 2, 3s);
    // The recorder's commit timer never ends: run to just after the last row.
    while (ex.now() <= kFlightStart + 20s && ex.step()) {
    }
    recorder.flush();
  }
}

}  // namespace aerie::test
