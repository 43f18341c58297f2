#include "groundstation/fleet_view.hpp"

#include <fmt/format.h>

#include "aerie_msgs/mission_state_t.hpp"
#include "groundstation/mission_manager.hpp"
#include "groundstation/trial_score.hpp"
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
  if (score) s += fmt::format("; score {} points, {} objects", score->points, score->delivered);
  return s;
}

void set_status(MavView& row, const aerie_msgs::agent_status_t& s) {
  row.mission_state = name_of(s.mission_state);
  row.mission_id = s.mission_id;
  row.battery_voltage = s.battery_voltage;
  row.battery_remaining = s.battery_remaining;
  row.rtk_fix = name_of(s.rtk_fix);
  row.rtk_satellites = s.rtk_satellites;
  row.rtk_correction_age_s = s.rtk_correction_age;
  row.estimator_health = name_of(s.estimator_health);
  row.waypoint_index = s.waypoint_index;
  row.waypoint_count = s.waypoint_count;
  row.objects_carried = s.objects_carried;
  row.objects_delivered = s.objects_delivered;
  row.autonomous_fallback = s.autonomous_fallback;
  row.detail = s.detail;
}

void set_score(MavView& row, const TrialScore& score) {
  const auto it = score.mavs().find(row.id);
  if (it == score.mavs().end()) return;
  row.score_delivered = score.of(it->second).delivered;
  row.score_points = score.of(it->second).points;
  row.reported_delivered = it->second.reported.delivered;
  row.reported_points = it->second.reported.points;
}

ScoreView score_view(const TrialScore& score) {
  ScoreView sv;
  const DeliveryCount& t = score.total();
  sv.source = score.box_sensing() ? "box" : "reports";
  sv.delivered = t.delivered;
  sv.points = t.points;
  sv.in_box = t.in_box;
  sv.in_zone = t.in_zone;
  for (std::size_t c = 0; c < t.by_colour.size(); ++c)
    if (t.by_colour[c] > 0)
      sv.by_colour[PointsTable::key(static_cast<std::int8_t>(c))] = t.by_colour[c];
  sv.reported_delivered = score.reported().delivered;
  sv.reported_points = score.reported().points;
  return sv;
}

void add_to_totals(FleetTotals& tot, const MavView& v) {
  static const std::string explore =
      name_of(aerie_msgs::mission_state_t{aerie_msgs::mission_state_t::EXPLORE});
  ++tot.mavs;
  switch (v.link) {
    case LinkState::kUp:
      ++tot.up;
      break;
    case LinkState::kLost:
      ++tot.lost;
      break;
    case LinkState::kNeverHeard:
      ++tot.never_heard;
      break;
  }
  if (v.mission_state == explore) ++tot.exploring;
  if (v.mission_acked) ++tot.missions_acked;
  tot.objects_carried += v.objects_carried;
  tot.objects_delivered += v.objects_delivered;
  tot.waypoints_done += v.waypoint_index;
  tot.waypoints_total += v.waypoint_count;
}

FleetView::FleetView(Bus& bus, Executor& executor, EventLog& log, Verifier& verifier,
                     const MissionManager* manager, const LeaseServer* lease,
                     const TrialScore* score, RtkHealthFn rtk, FleetViewOptions options)
    : executor_(executor),
      log_(log),
      manager_(manager),
      lease_(lease),
      score_(score),
      rtk_(std::move(rtk)),
      options_(options),
      registry_(manager != nullptr
                    ? &manager->registry()
                    : &own_registry_.emplace(bus, executor, log, verifier, options.fleet,
                                             FleetRegistryOptions{options.lost_after})),
      snapshot_(std::make_shared<const FleetSnapshot>()) {
  timer_ = executor.every(options_.snapshot_period, [this] { rebuild(); });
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
  snap->mavs.reserve(registry_->mavs().size());
  FleetTotals& tot = snap->totals;
  for (const auto& [id, m] : registry_->mavs()) {
    MavView v;
    v.id = id;
    if (manager_ != nullptr) {
      auto it = manager_->missions().find(id);
      if (it != manager_->missions().end()) {
        v.mission_sent = it->second.mission_id;
        v.mission_acked = it->second.mission_acked;
      }
    }
    v.link = m.link;
    if (m.last_message) v.link_age_s = to_seconds(now - *m.last_message);
    if (m.odometry_at) {
      v.has_odometry = true;
      v.odometry_age_s = to_seconds(now - *m.odometry_at);
      v.position = m.position;
      v.velocity = m.velocity;
    }
    if (m.status) set_status(v, *m.status);
    v.semaphore_holder = snap->semaphore_holder == id;
    if (score_ != nullptr) set_score(v, *score_);
    add_to_totals(tot, v);
    snap->mavs.push_back(std::move(v));
  }
  const DropCounter& drops = registry_->drops();
  if (drops.undecodable > undecodable_logged_) {
    log_.add(now, EventLevel::kWarning, 0,
             fmt::format("{} undecodable status/odometry/heartbeat message(s) refused",
                         drops.undecodable - undecodable_logged_));
    undecodable_logged_ = drops.undecodable;
  }
  tot.refused_messages = drops.undecodable + drops.unauthenticated;
  if (manager_ != nullptr) {
    tot.replans = manager_->replans();
    tot.refused_messages += manager_->refused_messages();
    snap->replan_enabled = manager_->replan_enabled();
  }
  if (rtk_) snap->rtk = rtk_();
  if (score_ != nullptr) snap->score = score_view(*score_);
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
