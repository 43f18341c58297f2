#include "groundstation/mission_distribution.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <limits>
#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"

namespace aerie {

namespace {

aerie_msgs::polygon_t to_polygon(const coverage::Ring& ring) {
  aerie_msgs::polygon_t p{};
  p.num_points = static_cast<std::int32_t>(ring.size());
  for (const coverage::Point& q : ring) {
    p.east.push_back(q.x());
    p.north.push_back(q.y());
  }
  return p;
}

aerie_msgs::region_t to_region(const coverage::Ring& outer,
                               const std::vector<coverage::Ring>& holes = {}) {
  aerie_msgs::region_t r{};
  r.outer = to_polygon(outer);
  r.num_holes = static_cast<std::int32_t>(holes.size());
  for (const coverage::Ring& h : holes) r.holes.push_back(to_polygon(h));
  return r;
}

aerie_msgs::vec3_t vec3(double x, double y, double z) {
  aerie_msgs::vec3_t v{};
  v.x = x;
  v.y = y;
  v.z = z;
  return v;
}

}  // namespace

aerie_msgs::arena_t to_message(const coverage::Arena& arena) {
  aerie_msgs::arena_t a{};
  a.origin_latitude = arena.origin.latitude_deg;
  a.origin_longitude = arena.origin.longitude_deg;
  a.origin_height = arena.origin.height_m;
  a.boundary = to_region(arena.boundary.outer, arena.boundary.holes);
  a.num_keepouts = static_cast<std::int32_t>(arena.keepouts.size());
  for (const coverage::Keepout& k : arena.keepouts) {
    a.keepouts.push_back(to_polygon(k.ring));
    if (k.name == "DZ") a.dropping_zone = to_polygon(k.ring);
  }
  if (arena.dropbox) a.dropbox = vec3(arena.dropbox->x(), arena.dropbox->y(), 0);
  return a;
}

MissionDistribution::MissionDistribution(Bus& bus, Executor& executor, const Signer& signer,
                                         FleetRegistry& registry, coverage::Arena arena,
                                         FleetConfig fleet, IdClock& ids, EventLog& log,
                                         Duration resend_period)
    : executor_(executor),
      registry_(registry),
      arena_(std::move(arena)),
      fleet_(std::move(fleet)),
      ids_(ids),
      log_(log),
      arena_msg_(to_message(arena_)) {
  for (const coverage::AgentSpec& s : agent_specs(fleet_, arena_)) {
    MissionTrack t;
    t.spec = s;
    tracks_.emplace(s.id, std::move(t));
    pubs_.emplace(std::piecewise_construct, std::forward_as_tuple(s.id),
                  std::forward_as_tuple(bus, executor, channels::mission(s.id),
                                        aerie_msgs::header_t::GROUND_STATION, &signer));
  }
  registry.on_link_change([this](int id, LinkState from, LinkState to) {
    auto it = tracks_.find(id);
    if (it == tracks_.end() || from != LinkState::kLost || to != LinkState::kUp) return;
    this->log(EventLevel::kWarning, id,
              fmt::format("agent {} heard again after being lost; it keeps its old mission {}", id,
                          it->second.mission_id));
  });
  resend_timer_ = executor.every(resend_period, [this] { resend(); });
}

void MissionDistribution::log(EventLevel level, int agent, std::string text) {
  log_.add(executor_.now(), level, agent, std::move(text));
}

void MissionDistribution::start() {
  std::vector<coverage::AgentSpec> specs;
  for (const auto& [id, t] : tracks_) specs.push_back(t.spec);
  try {
    plan_ = coverage::plan_coverage(arena_, specs, fleet_.params);
  } catch (const std::exception& e) {
    log(EventLevel::kError, 0, fmt::format("planning refused: {}", e.what()));
    throw;
  }
  log(EventLevel::kInfo, 0,
      fmt::format(
          "planned {:.0f} m^2 among {} agents: makespan {:.0f} s, imbalance {:.3f}, {:.0f} ms",
          plan_->area.area_m2, plan_->agents.size(), plan_->makespan_s, plan_->imbalance,
          plan_->planning_ms));
  for (const std::string& w : plan_->warnings) log(EventLevel::kWarning, 0, "planner: " + w);
  for (const coverage::AgentPlan& p : plan_->agents) send(p);
}

void MissionDistribution::replace_plan(coverage::Arena arena, const coverage::PlanParams& params,
                                       coverage::Plan plan) {
  std::map<int, int> count;
  for (const coverage::AgentPlan& p : plan.agents) {
    if (tracks_.count(p.id) == 0)
      throw std::invalid_argument(fmt::format("MAV {} of the plan is not in the fleet", p.id));
    ++count[p.id];
  }
  for (const auto& [id, t] : tracks_) {
    if (count[id] != 1)
      throw std::invalid_argument(fmt::format(
          "the plan gives MAV {} of the fleet {} missions; each needs one", id, count[id]));
  }
  arena_ = std::move(arena);
  arena_msg_ = to_message(arena_);
  fleet_.params = params;
  for (const coverage::AgentPlan& p : plan.agents) {
    MissionTrack& t = tracks_.at(p.id);
    t.spec.altitude_m = p.altitude_m;
    t.spec.launch = p.launch;
    t.spec.start.reset();
    t.flown_before.clear();
  }
  plan_ = std::move(plan);
  log(EventLevel::kInfo, 0,
      fmt::format("new plan from the operator: {:.0f} m^2 among {} agents: makespan {:.0f} s, "
                  "imbalance {:.3f}",
                  plan_->area.area_m2, plan_->agents.size(), plan_->makespan_s, plan_->imbalance));
  for (const coverage::AgentPlan& p : plan_->agents) send(p);
}

void MissionDistribution::send(const coverage::AgentPlan& plan) {
  MissionTrack& t = tracks_.at(plan.id);
  aerie_msgs::mission_t m{};
  m.agent_id = t.spec.id;
  m.mission_id = ids_.next();
  m.arena = arena_msg_;
  m.num_regions = static_cast<std::int32_t>(plan.regions.size());
  for (const coverage::Ring& r : plan.regions) m.regions.push_back(to_region(r));
  m.launch = vec3(plan.launch.x(), plan.launch.y(), 0);
  m.altitude = plan.altitude_m;
  m.speed = fleet_.params.kinematics.speed;
  m.acceleration = fleet_.params.kinematics.acceleration;
  m.num_waypoints = static_cast<std::int32_t>(plan.path.size());
  for (const coverage::Point& p : plan.path) {
    aerie_msgs::waypoint_t w{};
    w.position = vec3(p.x(), p.y(), plan.altitude_m);
    w.yaw = std::numeric_limits<double>::quiet_NaN();
    w.speed = 0;
    m.waypoints.push_back(w);
  }
  m.start_index = 0;
  if (fleet_.platform_track) {
    m.task = aerie_msgs::mission_t::TASK_LAND_ON_PLATFORM;
    m.track_centre[0] = fleet_.platform_track->centre.x();
    m.track_centre[1] = fleet_.platform_track->centre.y();
    m.track_heading_deg = fleet_.platform_track->heading_deg;
  }
  t.plan = plan;
  t.mission = m;
  t.mission_id = m.mission_id;
  t.mission_acked = false;
  t.mission_refused = false;
  t.mission_sends = 1;
  pubs_.at(t.spec.id).publish(t.mission);
  log(EventLevel::kInfo, t.spec.id,
      fmt::format("mission {} sent to agent {}: {} regions, {} waypoints, {:.0f} m^2 at {:.1f} m",
                  m.mission_id, t.spec.id, m.num_regions, m.num_waypoints, plan.area_m2,
                  plan.altitude_m));
}

void MissionDistribution::resend() {
  for (auto& [id, t] : tracks_) {
    if (t.mission_id == 0 || t.mission_acked || t.mission_refused ||
        registry_.link(id) == LinkState::kLost)
      continue;
    ++t.mission_sends;
    pubs_.at(id).publish(t.mission);
    spdlog::debug("mission {} re-sent to agent {} (send {})", t.mission_id, id, t.mission_sends);
  }
}

void MissionDistribution::on_ack(const aerie_msgs::ack_t& ack) {
  auto it = tracks_.find(ack.agent_id);
  if (it == tracks_.end()) return;
  MissionTrack& t = it->second;
  if (ack.ref_id != t.mission_id || t.mission_acked || t.mission_refused) return;  // old or dup
  if (ack.accepted) {
    t.mission_acked = true;
    log(EventLevel::kInfo, t.spec.id,
        fmt::format("mission {} acknowledged by agent {} after {} send(s)", t.mission_id, t.spec.id,
                    t.mission_sends));
  } else {
    t.mission_refused = true;
    log(EventLevel::kError, t.spec.id,
        fmt::format("mission {} refused by agent {}: {}", t.mission_id, t.spec.id, ack.reason));
  }
}

const aerie_msgs::agent_status_t* MissionDistribution::progress(const MissionTrack& t) const {
  const TrackedMav* m = registry_.find(t.spec.id);
  if (m == nullptr || !m->status || m->status->mission_id != t.mission_id ||
      m->status->waypoint_index <= 0)
    return nullptr;
  return &*m->status;
}

std::vector<coverage::Swath> MissionDistribution::flown_of(int id) const {
  const MissionTrack& t = tracks_.at(id);
  if (!t.plan) return {};
  const aerie_msgs::agent_status_t* s = progress(t);
  const std::size_t upto = s != nullptr ? static_cast<std::size_t>(s->waypoint_index) : 0;
  return coverage::agent_swaths(*t.plan, upto);
}

std::vector<coverage::Swath> MissionDistribution::flown_swaths() const {
  std::vector<coverage::Swath> out;
  for (const auto& [id, t] : tracks_) {
    out.insert(out.end(), t.flown_before.begin(), t.flown_before.end());
    const auto now = flown_of(id);
    out.insert(out.end(), now.begin(), now.end());
  }
  return out;
}

std::optional<coverage::Point> MissionDistribution::reached_waypoint(int id) const {
  const MissionTrack& t = tracks_.at(id);
  const aerie_msgs::agent_status_t* s = progress(t);
  if (!t.plan || s == nullptr || static_cast<std::size_t>(s->waypoint_index) > t.plan->path.size())
    return std::nullopt;
  return t.plan->path[static_cast<std::size_t>(s->waypoint_index) - 1];
}

void MissionDistribution::retire(int id, bool drop_plan) {
  MissionTrack& t = tracks_.at(id);
  const auto f = flown_of(id);
  t.flown_before.insert(t.flown_before.end(), f.begin(), f.end());
  if (drop_plan) t.plan.reset();
}

}  // namespace aerie
