#include "console/console_model.hpp"

#include <fmt/format.h>

#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/message_io.hpp"

namespace aerie::console {

namespace {

Ring ring_of(const aerie_msgs::polygon_t& p) {
  Ring out;
  out.reserve(static_cast<std::size_t>(p.num_points));
  for (int i = 0; i < p.num_points; ++i) out.emplace_back(p.east[i], p.north[i]);
  return out;
}

ArenaView arena_of(const aerie_msgs::arena_t& a) {
  ArenaView v;
  v.boundary = ring_of(a.boundary.outer);
  for (const auto& h : a.boundary.holes) v.holes.push_back(ring_of(h));
  for (const auto& k : a.keepouts) v.keepouts.push_back(ring_of(k));
  v.dropbox = {a.dropbox.x, a.dropbox.y};
  v.dropping_zone = ring_of(a.dropping_zone);
  return v;
}

std::optional<Duration> aged(std::optional<Duration> age, Duration since) {
  if (!age) return age;
  return *age + since;
}

}  // namespace

ConsoleModel::ConsoleModel(Bus& bus, Executor& executor, const Roster& roster,
                           ConsoleModelOptions options)
    : executor_(executor),
      options_(std::move(options)),
      registry_verifier_(roster),
      own_verifier_(roster),
      view_(
          bus, executor, log_, registry_verifier_, nullptr, nullptr, nullptr,
          [this] { return rtk_now(); },
          [this] {
            FleetViewOptions v = options_.view;
            v.fleet = options_.fleet;
            return v;
          }()) {
  mission_sub_ = subscribe_signed<aerie_msgs::mission_t>(
      bus, std::string(channels::kMissionPrefix) + "[0-9]+", own_verifier_, executor,
      [this](const aerie_msgs::mission_t& m, std::string_view) { on_mission(m); }, &drops_);
  object_sub_ = subscribe_signed<aerie_msgs::object_report_t>(
      bus, std::string(channels::kObjectReport), own_verifier_, executor,
      [this](const aerie_msgs::object_report_t& r, std::string_view) { on_object(r); }, &drops_);
  // The relay's health is not signed (it drives no decision): shown as received.
  rtk_sub_ = subscribe<aerie_msgs::rtcm_relay_health_t>(
      bus, std::string(channels::kRtcmHealth),
      [this](const aerie_msgs::rtcm_relay_health_t& h, std::string_view) { on_rtk(h); }, &drops_);
  heartbeat_sub_ = subscribe_signed<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat), own_verifier_, executor,
      [this](const aerie_msgs::heartbeat_t& h, std::string_view) {
        if (h.header.sender != aerie_msgs::header_t::GROUND_STATION) return;
        if (!gs_heard_ || gs_lost_logged_)
          log_.add(executor_.now(), EventLevel::kInfo, 0, "ground station heard");
        gs_heard_ = executor_.now();
        gs_lost_logged_ = false;
      },
      &drops_);
  trail_timer_ = executor.every(options_.view.snapshot_period, [this] { follow_trails(); });
}

void ConsoleModel::on_mission(const aerie_msgs::mission_t& m) {
  auto it = missions_.find(m.agent_id);
  if (it != missions_.end() && it->second.mission_id == m.mission_id) return;  // a re-send
  MissionView v;
  v.mission_id = m.mission_id;
  v.altitude = m.altitude;
  for (const auto& r : m.regions) v.regions.push_back(ring_of(r.outer));
  v.path.reserve(m.waypoints.size());
  for (const auto& w : m.waypoints) v.path.emplace_back(w.position.x, w.position.y);
  v.launch = {m.launch.x, m.launch.y};
  v.received = executor_.now();
  log_.add(v.received, EventLevel::kInfo, m.agent_id,
           fmt::format("mission {} for MAV {}: {} waypoints, {} region(s)", m.mission_id,
                       m.agent_id, m.waypoints.size(), m.regions.size()));
  missions_[m.agent_id] = std::move(v);
  arena_ = arena_of(m.arena);
}

void ConsoleModel::on_object(const aerie_msgs::object_report_t& r) {
  ObjectView v;
  v.agent = r.agent_id;
  v.track = r.track_id;
  v.event = r.event;
  v.colour = r.color.value;
  v.position = {r.position.x, r.position.y};
  v.at = executor_.now();
  auto [it, fresh] = objects_.try_emplace({r.agent_id, r.track_id}, v);
  if (fresh || it->second.event != r.event) {
    log_.add(v.at, EventLevel::kInfo, r.agent_id,
             fmt::format("MAV {} object {}: {} {} at ({:.1f}, {:.1f})", r.agent_id, r.track_id,
                         constant_name<aerie_msgs::object_report_t>(r.event), name_of(r.color),
                         r.position.x, r.position.y));
  }
  it->second = v;
}

void ConsoleModel::on_rtk(const aerie_msgs::rtcm_relay_health_t& h) {
  if (!rtk_) log_.add(executor_.now(), EventLevel::kInfo, 0, "RTK relay health heard");
  rtk_ = h;
  rtk_at_ = executor_.now();
}

RtcmRelayHealth ConsoleModel::rtk_now() const {
  if (!rtk_) return {};
  RtcmRelayHealth h = from_message(*rtk_);
  const Duration since = executor_.now() - rtk_at_;
  h.source.last_frame_age = aged(h.source.last_frame_age, since);
  h.lcm.last_frame_age = aged(h.lcm.last_frame_age, since);
  h.udp.last_frame_age = aged(h.udp.last_frame_age, since);
  return h;
}

void ConsoleModel::follow_trails() {
  const auto snap = view_.snapshot();
  for (const MavView& m : snap->mavs) {
    if (!m.has_odometry) continue;
    auto& trail = trails_[m.id];
    const Eigen::Vector2d p = m.position.head<2>();
    if (!trail.empty() && (trail.back() - p).norm() < options_.trail_spacing_m) continue;
    trail.push_back(p);
    while (trail.size() > options_.trail_length) trail.pop_front();
  }
  if (gs_heard_ && !gs_lost_logged_ &&
      executor_.now() - *gs_heard_ > options_.ground_station_lost_after) {
    log_.add(executor_.now(), EventLevel::kWarning, 0, "ground station lost");
    gs_lost_logged_ = true;
  }
}

std::optional<double> ConsoleModel::ground_station_age_s() const {
  if (!gs_heard_) return std::nullopt;
  return to_seconds(executor_.now() - *gs_heard_);
}

std::optional<double> ConsoleModel::rtk_health_age_s() const {
  if (!rtk_) return std::nullopt;
  return to_seconds(executor_.now() - rtk_at_);
}

std::uint64_t ConsoleModel::refused() const {
  return drops_.undecodable + drops_.invalid + drops_.unauthenticated;
}

}  // namespace aerie::console
