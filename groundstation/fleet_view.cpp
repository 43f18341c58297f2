#include "groundstation/fleet_view.hpp"

#include <fmt/format.h>

#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "groundstation/mission_manager.hpp"
#include "protocol/channels.hpp"
#include "protocol/enum_names.hpp"
#include "semaphore/lease_server.hpp"

namespace aerie {

const MavView* FleetSnapshot::mav(int id) const {
  for (const MavView& m : mavs)
    if (m.id == id) return &m;
  return nullptr;
}

std::string FleetSnapshot::summary() const {
  std::string s = fmt::format(
      "fleet: {} MAVs, {} up, {} lost, {} never heard, {} exploring; missions acked {}/{}; "
      "waypoints {}/{}; objects carried {} delivered {}; box {}; replans {}; refused {}",
      totals.mavs, totals.up, totals.lost, totals.never_heard, totals.exploring,
      totals.missions_acked, totals.mavs, totals.waypoints_done, totals.waypoints_total,
      totals.objects_carried, totals.objects_delivered,
      semaphore_holder ? std::to_string(*semaphore_holder) : "free", totals.replans,
      totals.refused_messages);
  if (rtk) {
    s += fmt::format("; rtk {} {:.1f} frames/s", name_of(rtk->source.state),
                     rtk->source.frames_per_s);
  }
  return s;
}

FleetView::FleetView(Bus& bus, Executor& executor, EventLog& log, const MissionManager* manager,
                     const LeaseServer* lease, RtkHealthFn rtk, FleetViewOptions options)
    : bus_(bus),
      executor_(executor),
      log_(log),
      manager_(manager),
      lease_(lease),
      rtk_(std::move(rtk)),
      options_(options),
      snapshot_(std::make_shared<const FleetSnapshot>()) {
  if (manager_ != nullptr) {
    for (const auto& [id, t] : manager_->agents()) mavs_[id];
  }
  status_sub_ = subscribe<aerie_msgs::agent_status_t>(
      bus, std::string(channels::kAgentStatus),
      [this](const aerie_msgs::agent_status_t& s, std::string_view) { on_status(s); }, &drops_);
  odometry_sub_ = subscribe<aerie_msgs::odometry_t>(
      bus, std::string(channels::kOdometry),
      [this](const aerie_msgs::odometry_t& o, std::string_view) {
        ++messages_;
        if (o.agent_id < 1 || o.agent_id > aerie_msgs::header_t::MAX_AGENT) return;
        Mav& m = mav(o.agent_id);
        m.position = {o.position.x, o.position.y, o.position.z};
        m.velocity = {o.velocity.x, o.velocity.y, o.velocity.z};
        m.odometry_at = m.heard_at = executor_.now();
      },
      &drops_);
  heartbeat_sub_ = subscribe<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat),
      [this](const aerie_msgs::heartbeat_t& hb, std::string_view) {
        ++messages_;
        if (hb.role != aerie_msgs::heartbeat_t::ROLE_AGENT) return;
        if (hb.header.sender < 1 || hb.header.sender > aerie_msgs::header_t::MAX_AGENT) return;
        mav(hb.header.sender).heard_at = executor_.now();
      },
      &drops_);
  timer_ = executor.every(options_.snapshot_period, [this] { rebuild(); });
}

FleetView::Mav& FleetView::mav(int id) {
  auto it = mavs_.find(id);
  if (it != mavs_.end()) return it->second;
  log_.add(executor_.now(), manager_ != nullptr ? EventLevel::kWarning : EventLevel::kInfo, id,
           fmt::format("agent {} appeared{}", id,
                       manager_ != nullptr ? " (not in the fleet file)" : ""));
  return mavs_[id];
}

void FleetView::on_status(const aerie_msgs::agent_status_t& s) {
  ++messages_;
  if (s.agent_id < 1 || s.agent_id > aerie_msgs::header_t::MAX_AGENT) return;
  Mav& m = mav(s.agent_id);
  const Time now = executor_.now();
  const int id = s.agent_id;
  if (!m.status || m.status->mission_state.value != s.mission_state.value) {
    log_.add(now, EventLevel::kInfo, id,
             fmt::format("agent {} state {} -> {}", id,
                         m.status ? name_of(m.status->mission_state) : std::string("(none)"),
                         name_of(s.mission_state)));
  }
  if ((!m.status && s.estimator_health.value != aerie_msgs::estimator_health_t::OK &&
       s.estimator_health.value != aerie_msgs::estimator_health_t::INITIALIZING) ||
      (m.status && m.status->estimator_health.value != s.estimator_health.value)) {
    const bool bad = s.estimator_health.value == aerie_msgs::estimator_health_t::DEGRADED ||
                     s.estimator_health.value == aerie_msgs::estimator_health_t::FAILED;
    log_.add(now, bad ? EventLevel::kWarning : EventLevel::kInfo, id,
             fmt::format("agent {} estimator {}", id, name_of(s.estimator_health)));
  }
  if (!s.detail.empty() && (!m.status || m.status->detail != s.detail)) {
    log_.add(now, EventLevel::kWarning, id, fmt::format("agent {} fault: {}", id, s.detail));
  }
  if (s.autonomous_fallback && (!m.status || !m.status->autonomous_fallback)) {
    log_.add(now, EventLevel::kWarning, id,
             fmt::format("agent {} flies on its own (no ground-station heartbeat)", id));
  }
  m.status = s;
  m.status_at = m.heard_at = now;
}

void FleetView::rebuild() {
  const Time now = executor_.now();
  auto snap = std::make_shared<FleetSnapshot>();
  snap->at = now;
  snap->version = ++version_;
  if (lease_ != nullptr && lease_->holder()) {
    // The lease may have expired without a release; the server ends it on its own timer.
    snap->semaphore_holder = lease_->holder()->agent_id;
  }
  snap->mavs.reserve(mavs_.size());
  FleetTotals& tot = snap->totals;
  for (const auto& [id, m] : mavs_) {
    MavView v;
    v.id = id;
    const MissionManager::AgentTrack* track = nullptr;
    if (manager_ != nullptr) {
      auto it = manager_->agents().find(id);
      if (it != manager_->agents().end()) track = &it->second;
    }
    if (m.heard_at) v.link_age_s = to_seconds(now - *m.heard_at);
    if (track != nullptr) {
      v.link = std::string(name_of(track->link));
      v.mission_sent = track->mission_id;
      v.mission_acked = track->mission_acked;
    } else if (!m.heard_at) {
      v.link = "NEVER_HEARD";
    } else {
      v.link = now - *m.heard_at >= options_.lost_after ? "LOST" : "UP";
    }
    if (m.odometry_at) {
      v.has_odometry = true;
      v.odometry_age_s = to_seconds(now - *m.odometry_at);
      v.position = m.position;
      v.velocity = m.velocity;
    }
    if (m.status) {
      const aerie_msgs::agent_status_t& s = *m.status;
      v.mission_state = name_of(s.mission_state);
      v.mission_id = s.mission_id;
      v.battery_voltage = s.battery_voltage;
      v.battery_remaining = s.battery_remaining;
      v.rtk_fix = name_of(s.rtk_fix);
      v.rtk_satellites = s.rtk_satellites;
      v.rtk_correction_age_s = s.rtk_correction_age;
      v.estimator_health = name_of(s.estimator_health);
      v.waypoint_index = s.waypoint_index;
      v.waypoint_count = s.waypoint_count;
      v.objects_carried = s.objects_carried;
      v.objects_delivered = s.objects_delivered;
      v.autonomous_fallback = s.autonomous_fallback;
      v.detail = s.detail;
      if (s.mission_state.value == aerie_msgs::mission_state_t::EXPLORE) ++tot.exploring;
    }
    v.semaphore_holder = snap->semaphore_holder == id;
    ++tot.mavs;
    if (v.link == "UP") ++tot.up;
    if (v.link == "LOST") ++tot.lost;
    if (v.link == "NEVER_HEARD") ++tot.never_heard;
    if (v.mission_acked) ++tot.missions_acked;
    tot.objects_carried += v.objects_carried;
    tot.objects_delivered += v.objects_delivered;
    tot.waypoints_done += v.waypoint_index;
    tot.waypoints_total += v.waypoint_count;
    snap->mavs.push_back(std::move(v));
  }
  if (drops_.undecodable > undecodable_logged_) {
    log_.add(now, EventLevel::kWarning, 0,
             fmt::format("{} undecodable status/odometry/heartbeat message(s) refused",
                         drops_.undecodable - undecodable_logged_));
    undecodable_logged_ = drops_.undecodable;
  }
  tot.refused_messages = drops_.undecodable + drops_.unauthenticated;
  if (manager_ != nullptr) {
    tot.replans = manager_->replans();
    tot.refused_messages += manager_->refused_messages();
    snap->replan_enabled = manager_->replan_enabled();
  }
  if (rtk_) snap->rtk = rtk_();
  const auto& ev = log_.events();
  const std::size_t n = std::min(ev.size(), options_.event_capacity);
  snap->events.assign(ev.end() - static_cast<std::ptrdiff_t>(n), ev.end());
  snap->events_total = log_.total();
  std::shared_ptr<const FleetSnapshot> done = std::move(snap);
  std::lock_guard lock(mutex_);
  snapshot_ = std::move(done);
}

std::shared_ptr<const FleetSnapshot> FleetView::snapshot() const {
  std::lock_guard lock(mutex_);
  return snapshot_;
}

}  // namespace aerie
