#include "web/fleet_json.hpp"

#include <algorithm>

#include "protocol/enum_names.hpp"

namespace aerie::web {

namespace {

using nlohmann::json;

json point_json(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

json ring_json(const coverage::Ring& ring) {
  json out = json::array();
  for (const auto& p : ring) out.push_back(point_json(p));
  return out;
}

json optional_age(const std::optional<Duration>& age) {
  return age ? json(to_seconds(*age)) : json(nullptr);
}

json link_json(const RtcmLinkHealth& l) {
  return {{"enabled", l.enabled},
          {"bytes_per_s", l.bytes_per_s},
          {"frames_per_s", l.frames_per_s},
          {"last_frame_age_s", optional_age(l.last_frame_age)},
          {"bytes", l.bytes},
          {"frames", l.frames},
          {"send_failures", l.send_failures}};
}

json rtk_json(const RtcmRelayHealth& h) {
  const RtcmSourceHealth& s = h.source;
  return {{"source",
           {{"url", s.url},
            {"state", name_of(s.state)},
            {"last_error", s.last_error},
            {"bytes_per_s", s.bytes_per_s},
            {"frames_per_s", s.frames_per_s},
            {"last_frame_age_s", optional_age(s.last_frame_age)},
            {"bytes", s.bytes},
            {"frames", s.frames},
            {"crc_errors", s.crc_errors},
            {"skipped_bytes", s.skipped_bytes},
            {"reconnects", s.reconnects}}},
          {"links", {{"lcm", link_json(h.lcm)}, {"udp", link_json(h.udp)}}},
          {"last_relay_seq", h.last_relay_seq}};
}

json mav_json(const MavView& m) {
  return {{"id", m.id},
          {"link", name_of(m.link)},
          {"link_age_s", m.link_age_s ? json(*m.link_age_s) : json(nullptr)},
          {"mission_state", m.mission_state},
          {"mission_id", m.mission_id},
          {"mission_sent", m.mission_sent},
          {"mission_acked", m.mission_acked},
          {"position", {m.position.x(), m.position.y(), m.position.z()}},
          {"velocity", {m.velocity.x(), m.velocity.y(), m.velocity.z()}},
          {"has_odometry", m.has_odometry},
          {"odometry_age_s", m.odometry_age_s ? json(*m.odometry_age_s) : json(nullptr)},
          {"battery_voltage", m.battery_voltage},
          {"battery_remaining", m.battery_remaining},
          {"rtk_fix", m.rtk_fix},
          {"rtk_satellites", m.rtk_satellites},
          {"rtk_correction_age_s",
           m.rtk_correction_age_s < 0 ? json(nullptr) : json(m.rtk_correction_age_s)},
          {"estimator_health", m.estimator_health},
          {"waypoint_index", m.waypoint_index},
          {"waypoint_count", m.waypoint_count},
          {"objects_carried", m.objects_carried},
          {"objects_delivered", m.objects_delivered},
          {"autonomous_fallback", m.autonomous_fallback},
          {"semaphore_holder", m.semaphore_holder},
          {"detail", m.detail},
          {"score",
           {{"delivered", m.score_delivered},
            {"points", m.score_points},
            {"reported_delivered", m.reported_delivered},
            {"reported_points", m.reported_points}}}};
}

json score_json(const ScoreView& s) {
  return {{"source", s.source},
          {"delivered", s.delivered},
          {"points", s.points},
          {"in_box", s.in_box},
          {"in_zone", s.in_zone},
          {"by_colour", s.by_colour},
          {"reported_delivered", s.reported_delivered},
          {"reported_points", s.reported_points}};
}

json figures_json(const coverage::Plan& plan) {
  return {{"makespan_s", plan.makespan_s},
          {"imbalance", plan.imbalance},
          {"total_length_m", plan.total_length_m},
          {"area_m2", plan.area.area_m2},
          {"sweep_makespan_s", plan.sweep_makespan_s},
          {"total_sweep_length_m", plan.total_sweep_length_m},
          {"planning_ms", plan.planning_ms},
          {"strategy", plan.strategy},
          {"decomposition", plan.decomposition},
          {"warnings", plan.warnings}};
}

}  // namespace

json event_json(const Event& e) {
  return {{"seq", e.seq},
          {"t", static_cast<double>(to_utime(e.at)) * 1e-6},
          {"level", name_of(e.level)},
          {"agent", e.agent},
          {"text", e.text}};
}

json fleet_state_json(const FleetSnapshot& s, std::size_t max_events) {
  json mavs = json::array();
  for (const MavView& m : s.mavs) mavs.push_back(mav_json(m));
  const FleetTotals& t = s.totals;
  json events = json::array();
  const std::size_t first = s.events.size() > max_events ? s.events.size() - max_events : 0;
  for (std::size_t i = first; i < s.events.size(); ++i) events.push_back(event_json(s.events[i]));
  return {{"t", static_cast<double>(to_utime(s.at)) * 1e-6},
          {"version", s.version},
          {"mavs", std::move(mavs)},
          {"totals",
           {{"mavs", t.mavs},
            {"up", t.up},
            {"lost", t.lost},
            {"never_heard", t.never_heard},
            {"exploring", t.exploring},
            {"missions_acked", t.missions_acked},
            {"objects_carried", t.objects_carried},
            {"objects_delivered", t.objects_delivered},
            {"waypoints_done", t.waypoints_done},
            {"waypoints_total", t.waypoints_total},
            {"replans", t.replans},
            {"refused_messages", t.refused_messages}}},
          {"semaphore_holder", s.semaphore_holder ? json(*s.semaphore_holder) : json(nullptr)},
          {"rtk", s.rtk ? rtk_json(*s.rtk) : json(nullptr)},
          {"score", s.score ? score_json(*s.score) : json(nullptr)},
          {"replan_enabled", s.replan_enabled},
          {"events", std::move(events)},
          {"events_total", s.events_total}};
}

json arena_json(const coverage::Arena& a) {
  json holes = json::array();
  for (const auto& h : a.boundary.holes) holes.push_back(ring_json(h));
  json keepouts = json::array();
  for (const auto& k : a.keepouts)
    keepouts.push_back({{"name", k.name}, {"ring", ring_json(k.ring)}});
  json launches = json::object();
  for (const auto& [id, p] : a.launches) launches[std::to_string(id)] = point_json(p);
  return {{"boundary", ring_json(a.boundary.outer)},
          {"holes", std::move(holes)},
          {"keepouts", std::move(keepouts)},
          {"dropbox", a.dropbox ? point_json(*a.dropbox) : json(nullptr)},
          {"launches", std::move(launches)},
          {"origin",
           {{"latitude_deg", a.origin.latitude_deg},
            {"longitude_deg", a.origin.longitude_deg},
            {"height_m", a.origin.height_m}}}};
}

json planned_json(const coverage::Plan& plan) {
  json missions = json::array();
  for (const coverage::AgentPlan& p : plan.agents) {
    json regions = json::array();
    for (const auto& r : p.regions) regions.push_back(ring_json(r));
    missions.push_back({{"id", p.id},
                        {"altitude_m", p.altitude_m},
                        {"swath_m", p.swath_m},
                        {"regions", std::move(regions)},
                        {"path", ring_json(p.path)},
                        {"launch", point_json(p.launch)},
                        {"area_m2", p.area_m2},
                        {"length_m", p.length_m},
                        {"time_s", p.time_s}});
  }
  return {{"figures", figures_json(plan)}, {"missions", std::move(missions)}};
}

json plan_json(const MissionManager* manager) {
  if (manager == nullptr) return nullptr;
  json missions = json::array();
  for (const auto& [id, track] : manager->missions()) {
    json m = {{"id", id}, {"mission_id", track.mission_id}, {"acked", track.mission_acked}};
    if (track.plan) {
      json regions = json::array();
      for (const auto& r : track.plan->regions) regions.push_back(ring_json(r));
      m["altitude_m"] = track.plan->altitude_m;
      m["swath_m"] = track.plan->swath_m;
      m["regions"] = std::move(regions);
      m["path"] = ring_json(track.plan->path);
      m["launch"] = point_json(track.plan->launch);
    }
    missions.push_back(std::move(m));
  }
  json plan = {{"arena", arena_json(manager->arena())},
               {"missions", std::move(missions)},
               {"replans", manager->replans()}};
  if (const auto& p = manager->initial_plan()) {
    plan["figures"] = figures_json(*p);
  }
  return plan;
}

json plan_json(const std::optional<LoggedPlan>& plan) {
  if (!plan) return nullptr;
  json missions = json::array();
  for (const auto& [id, m] : plan->missions) {
    json regions = json::array();
    for (const auto& r : m.regions) regions.push_back(ring_json(r));
    missions.push_back({{"id", id},
                        {"mission_id", m.mission_id},
                        {"acked", m.acked},
                        {"altitude_m", m.altitude_m},
                        {"swath_m", nullptr},
                        {"regions", std::move(regions)},
                        {"path", ring_json(m.path)},
                        {"launch", point_json(m.launch)}});
  }
  return {{"arena", arena_json(plan->arena)},
          {"missions", std::move(missions)},
          {"replans", plan->replans}};
}

std::uint64_t plan_signature(const MissionManager* manager) {
  if (manager == nullptr) return 0;
  // Mission ids are unique per mission (IdClock): any new mission, or a plan dropped, changes
  // this hash of them.
  std::uint64_t hash = 1;
  for (const auto& [id, track] : manager->missions())
    hash = hash * 1000003u + static_cast<std::uint64_t>(track.mission_id) + (track.plan ? 1u : 0u);
  return hash;
}

json events_since_json(const FleetSnapshot& s, std::uint64_t since) {
  json events = json::array();
  for (const Event& e : s.events)
    if (e.seq > since) events.push_back(event_json(e));
  return {{"events", std::move(events)},
          {"total", s.events_total},
          {"oldest", s.events.empty() ? 0 : s.events.front().seq}};
}

}  // namespace aerie::web
