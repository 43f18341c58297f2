#include "groundstation/mission_manager.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/enum_names.hpp"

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

std::string command_name(std::int8_t kind) {
  return constant_name<aerie_msgs::command_kind_t>(kind);
}

std::string target_name(std::int32_t target) {
  return target == aerie_msgs::command_t::FLEET ? std::string("FLEET")
                                                : "agent " + std::to_string(target);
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

std::string_view name_of(MissionManager::Link link) {
  switch (link) {
    case MissionManager::Link::kNeverHeard:
      return "NEVER_HEARD";
    case MissionManager::Link::kUp:
      return "UP";
    case MissionManager::Link::kLost:
      return "LOST";
  }
  return "?";
}

MissionManager::MissionManager(Bus& bus, Executor& executor, const Signer& signer,
                               Verifier& verifier, coverage::Arena arena, FleetConfig fleet,
                               EventLog& log, MissionManagerOptions options)
    : bus_(bus),
      executor_(executor),
      signer_(signer),
      verifier_(verifier),
      arena_(std::move(arena)),
      fleet_(std::move(fleet)),
      log_(log),
      options_(options),
      arena_msg_(to_message(arena_)),
      command_pub_(bus, executor, std::string(channels::kCommand),
                   aerie_msgs::header_t::GROUND_STATION, &signer),
      reply_pub_(bus, executor, std::string(channels::kOperatorReply),
                 aerie_msgs::header_t::GROUND_STATION, &signer) {
  for (const coverage::AgentSpec& s : agent_specs(fleet_, arena_)) {
    AgentTrack t;
    t.spec = s;
    agents_.emplace(s.id, std::move(t));
    mission_pubs_.emplace(std::piecewise_construct, std::forward_as_tuple(s.id),
                          std::forward_as_tuple(bus, executor, channels::mission(s.id),
                                                aerie_msgs::header_t::GROUND_STATION, &signer));
  }
  heartbeat_sub_ = subscribe<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat),
      [this](const aerie_msgs::heartbeat_t& hb, std::string_view) {
        if (hb.role == aerie_msgs::heartbeat_t::ROLE_AGENT)
          heard(hb.header.sender, executor_.now());
      },
      &drops_);
  status_sub_ = subscribe<aerie_msgs::agent_status_t>(
      bus, std::string(channels::kAgentStatus),
      [this](const aerie_msgs::agent_status_t& s, std::string_view) {
        auto it = agents_.find(s.agent_id);
        if (it == agents_.end()) return;
        it->second.status = s;
        heard(s.agent_id, executor_.now());
      },
      &drops_);
  odometry_sub_ = subscribe<aerie_msgs::odometry_t>(
      bus, std::string(channels::kOdometry),
      [this](const aerie_msgs::odometry_t& o, std::string_view) {
        auto it = agents_.find(o.agent_id);
        if (it == agents_.end()) return;
        it->second.position = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
      },
      &drops_);
  ack_sub_ = subscribe<aerie_msgs::ack_t>(
      bus, std::string(channels::kAck),
      [this](const aerie_msgs::ack_t& a, std::string_view ch) { on_ack(a, ch); }, &drops_);
  command_sub_ = subscribe<aerie_msgs::command_t>(
      bus, std::string(channels::kCommand),
      [this](const aerie_msgs::command_t& c, std::string_view ch) { on_command_seen(c, ch); },
      &drops_);
  operator_sub_ = subscribe<aerie_msgs::command_t>(
      bus, std::string(channels::kOperatorCommand),
      [this](const aerie_msgs::command_t& c, std::string_view ch) { on_operator_request(c, ch); },
      &drops_);
  resend_timer_ = executor.every(options_.resend_period, [this] { resend(); });
  check_timer_ = executor.every(options_.check_period, [this] {
    check_lost();
    check_auto_start();
  });
}

void MissionManager::check_auto_start() {
  if (!options_.auto_start || auto_started_at_ || !plan_) return;
  for (const auto& [id, t] : agents_) {
    if (!t.mission_acked || !t.status ||
        t.status->estimator_health.value != aerie_msgs::estimator_health_t::OK)
      return;
  }
  auto_started_at_ = executor_.now();
  log(EventLevel::kInfo, 0, "every agent acknowledged its mission and is healthy: START");
  command(aerie_msgs::command_t::FLEET, aerie_msgs::command_kind_t::START);
}

void MissionManager::log(EventLevel level, int agent, std::string text) {
  log_.add(executor_.now(), level, agent, std::move(text));
}

std::int64_t MissionManager::next_id() {
  // Unique and increasing, also across restarts of the ground station (ids follow the clock).
  last_id_ = std::max(last_id_ + 1, to_utime(executor_.now()));
  return last_id_;
}

void MissionManager::start() {
  std::vector<coverage::AgentSpec> specs;
  for (const auto& [id, t] : agents_) specs.push_back(t.spec);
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
  for (const coverage::AgentPlan& p : plan_->agents) send_mission(agents_.at(p.id), p);
}

void MissionManager::send_mission(AgentTrack& t, const coverage::AgentPlan& plan) {
  aerie_msgs::mission_t m{};
  m.agent_id = t.spec.id;
  m.mission_id = next_id();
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
  t.plan = plan;
  t.mission = m;
  t.mission_id = m.mission_id;
  t.mission_acked = false;
  t.mission_refused = false;
  t.mission_sends = 1;
  mission_pubs_.at(t.spec.id).publish(t.mission);
  log(EventLevel::kInfo, t.spec.id,
      fmt::format("mission {} sent to agent {}: {} regions, {} waypoints, {:.0f} m^2 at {:.1f} m",
                  m.mission_id, t.spec.id, m.num_regions, m.num_waypoints, plan.area_m2,
                  plan.altitude_m));
}

void MissionManager::resend() {
  for (auto& [id, t] : agents_) {
    if (t.mission_id == 0 || t.mission_acked || t.mission_refused || t.link == Link::kLost)
      continue;
    ++t.mission_sends;
    mission_pubs_.at(id).publish(t.mission);
    spdlog::debug("mission {} re-sent to agent {} (send {})", t.mission_id, id, t.mission_sends);
  }
  for (auto it = commands_.begin(); it != commands_.end();) {
    PendingCommand& c = it->second;
    if (c.sends >= options_.command_max_sends) {
      std::string who;
      for (int a : c.waiting) who += (who.empty() ? "" : ", ") + std::to_string(a);
      log(EventLevel::kError, 0,
          fmt::format("command {} ({} to {}) given up after {} sends; no ack from agent(s) {}",
                      it->first, command_name(c.command.kind.value), target_name(c.command.target),
                      c.sends, who));
      it = commands_.erase(it);
      continue;
    }
    ++c.sends;
    command_pub_.publish(c.command);
    ++it;
  }
}

std::int64_t MissionManager::command(std::int32_t target, std::int8_t kind) {
  PendingCommand c;
  if (target == aerie_msgs::command_t::FLEET) {
    for (const auto& [id, t] : agents_)
      if (t.link != Link::kLost) c.waiting.insert(id);
  } else if (auto it = agents_.find(target); it != agents_.end()) {
    c.waiting.insert(target);
  }
  if (c.waiting.empty()) {
    log(EventLevel::kWarning, target > 0 ? target : 0,
        fmt::format("command {} to {} not sent: no such agent or none live", command_name(kind),
                    target_name(target)));
    return 0;
  }
  c.command.target = target;
  c.command.command_id = next_id();
  c.command.kind.value = kind;
  c.sends = 1;
  command_pub_.publish(c.command);
  const std::int64_t id = c.command.command_id;
  log(EventLevel::kInfo, target > 0 ? target : 0,
      fmt::format("command {} sent: {} to {}", id, command_name(kind), target_name(target)));
  commands_.emplace(id, std::move(c));
  return id;
}

void MissionManager::set_replan(bool enabled) {
  if (options_.replan == enabled) return;
  options_.replan = enabled;
  log(EventLevel::kInfo, 0,
      enabled ? "re-planning of lost agents enabled by the operator"
              : "re-planning of lost agents disabled by the operator");
}

void MissionManager::heard(int id, Time now) {
  auto it = agents_.find(id);
  if (it == agents_.end()) return;
  AgentTrack& t = it->second;
  if (t.link == Link::kLost) {
    log(EventLevel::kWarning, id,
        fmt::format("agent {} heard again after being lost; it keeps its old mission {}", id,
                    t.mission_id));
  } else if (t.link == Link::kNeverHeard) {
    log(EventLevel::kInfo, id, fmt::format("agent {} link up", id));
  }
  t.link = Link::kUp;
  t.last_heard = now;
}

void MissionManager::check_lost() {
  const Time now = executor_.now();
  std::vector<int> newly_lost;
  for (auto& [id, t] : agents_) {
    if (t.link != Link::kUp || !t.last_heard) continue;
    if (now - *t.last_heard < options_.lost_after) continue;
    t.link = Link::kLost;
    newly_lost.push_back(id);
    const std::string state =
        t.status ? name_of(t.status->mission_state) : std::string("no status");
    log(EventLevel::kWarning, id,
        fmt::format("agent {} lost: nothing heard for {:.1f} s (last state {})", id,
                    to_seconds(now - *t.last_heard), state));
    for (auto& [cid, c] : commands_) c.waiting.erase(id);
  }
  std::erase_if(commands_, [](const auto& kv) { return kv.second.waiting.empty(); });
  for (int id : newly_lost) {
    const AgentTrack& t = agents_.at(id);
    const bool exploring =
        t.status && t.status->mission_state.value == aerie_msgs::mission_state_t::EXPLORE;
    if (!exploring) {
      log(EventLevel::kInfo, id, fmt::format("agent {} was not exploring: no re-plan", id));
    } else if (!options_.replan) {
      log(EventLevel::kInfo, id,
          fmt::format("agent {} was exploring; re-planning is disabled: its remainder stays "
                      "unassigned",
                      id));
    } else {
      replan_after_loss(id);
    }
  }
}

std::vector<coverage::Swath> MissionManager::flown_of(const AgentTrack& t) const {
  if (!t.plan) return {};
  std::size_t upto = 0;
  if (t.status && t.status->mission_id == t.mission_id && t.status->waypoint_index > 0) {
    upto = static_cast<std::size_t>(t.status->waypoint_index);
  }
  return coverage::agent_swaths(*t.plan, upto);
}

std::vector<coverage::Swath> MissionManager::flown_swaths() const {
  std::vector<coverage::Swath> out;
  for (const auto& [id, t] : agents_) {
    out.insert(out.end(), t.flown_before.begin(), t.flown_before.end());
    const auto now = flown_of(t);
    out.insert(out.end(), now.begin(), now.end());
  }
  return out;
}

void MissionManager::replan_after_loss(int lost_id) {
  const std::vector<coverage::Swath> flown = flown_swaths();
  std::vector<coverage::AgentSpec> alive;
  for (const auto& [id, t] : agents_) {
    if (t.link != Link::kUp) continue;
    coverage::AgentSpec s = t.spec;
    if (t.position) {
      s.start = coverage::Point(t.position->x(), t.position->y());
    } else if (t.plan && t.status && t.status->mission_id == t.mission_id &&
               t.status->waypoint_index > 0 &&
               static_cast<std::size_t>(t.status->waypoint_index) <= t.plan->path.size()) {
      s.start = t.plan->path[static_cast<std::size_t>(t.status->waypoint_index) - 1];
    }
    alive.push_back(s);
  }
  if (alive.empty()) {
    log(EventLevel::kError, lost_id,
        fmt::format("agent {} lost while exploring and no live agent can take over", lost_id));
    return;
  }
  coverage::Plan again;
  try {
    again = coverage::replan_remaining(arena_, flown, alive, fleet_.params);
  } catch (const std::exception& e) {
    log(EventLevel::kError, lost_id,
        fmt::format("re-plan after losing agent {} refused: {}", lost_id, e.what()));
    return;
  }
  ++replans_;
  std::string who;
  for (const auto& s : alive) who += (who.empty() ? "" : ", ") + std::to_string(s.id);
  log(EventLevel::kWarning, lost_id,
      fmt::format("re-planned after losing agent {}: {:.0f} m^2 left among agents {} "
                  "(makespan {:.0f} s, {:.0f} ms)",
                  lost_id, again.area.area_m2, who, again.makespan_s, again.planning_ms));
  // What every agent flew of the mission it is leaving stays flown.
  for (auto& [id, t] : agents_) {
    const bool replaced = id == lost_id || std::any_of(again.agents.begin(), again.agents.end(),
                                                       [id = id](const coverage::AgentPlan& p) {
                                                         return p.id == id;
                                                       });
    if (!replaced) continue;
    const auto f = flown_of(t);
    t.flown_before.insert(t.flown_before.end(), f.begin(), f.end());
    if (id == lost_id) t.plan.reset();
  }
  for (const coverage::AgentPlan& p : again.agents) send_mission(agents_.at(p.id), p);
}

void MissionManager::on_ack(const aerie_msgs::ack_t& ack, std::string_view channel) {
  const Verification v = verifier_.verify(ack, channel, executor_.now());
  if (!v.ok()) {
    ++refused_;
    log(EventLevel::kWarning, 0, "refused ack: " + v.reason);
    return;
  }
  if (ack.header.sender != ack.agent_id) {
    ++refused_;
    log(EventLevel::kWarning, 0,
        fmt::format("refused ack: sender {} acknowledges for agent {}", ack.header.sender,
                    ack.agent_id));
    return;
  }
  auto it = agents_.find(ack.agent_id);
  if (it == agents_.end()) {
    ++refused_;
    log(EventLevel::kWarning, 0, fmt::format("refused ack from unknown agent {}", ack.agent_id));
    return;
  }
  AgentTrack& t = it->second;
  if (ack.subject == aerie_msgs::ack_t::SUBJECT_MISSION) {
    if (ack.ref_id != t.mission_id || t.mission_acked || t.mission_refused) return;  // old/dup
    if (ack.accepted) {
      t.mission_acked = true;
      log(EventLevel::kInfo, t.spec.id,
          fmt::format("mission {} acknowledged by agent {} after {} send(s)", t.mission_id,
                      t.spec.id, t.mission_sends));
    } else {
      t.mission_refused = true;
      log(EventLevel::kError, t.spec.id,
          fmt::format("mission {} refused by agent {}: {}", t.mission_id, t.spec.id, ack.reason));
    }
  } else if (ack.subject == aerie_msgs::ack_t::SUBJECT_COMMAND) {
    auto c = commands_.find(ack.ref_id);
    if (c == commands_.end() || c->second.waiting.erase(ack.agent_id) == 0) return;  // dup
    log(ack.accepted ? EventLevel::kInfo : EventLevel::kWarning, ack.agent_id,
        fmt::format("command {} ({}) {} by agent {}{}", ack.ref_id,
                    command_name(c->second.command.kind.value),
                    ack.accepted ? "acknowledged" : "refused", ack.agent_id,
                    ack.accepted ? "" : ": " + ack.reason));
    if (c->second.waiting.empty()) commands_.erase(c);
  }
}

void MissionManager::on_command_seen(const aerie_msgs::command_t& cmd, std::string_view channel) {
  // Our own commands come back here too; anything on the command channel that fails
  // verification is someone else's and is reported.
  const Verification v = verifier_.verify(cmd, channel, executor_.now());
  if (!v.ok()) {
    ++refused_;
    log(EventLevel::kWarning, 0, "refused command on the bus: " + v.reason);
    return;
  }
  if (cmd.header.sender != aerie_msgs::header_t::GROUND_STATION) {
    log(EventLevel::kInfo, 0,
        fmt::format("command {} ({} to {}) from sender {} seen on the bus", cmd.command_id,
                    command_name(cmd.kind.value), target_name(cmd.target), cmd.header.sender));
  }
}

aerie_msgs::operator_reply_t MissionManager::reply(const aerie_msgs::command_t& req, bool accepted,
                                                   std::int64_t command_id, std::string reason) {
  aerie_msgs::operator_reply_t r{};
  r.operator_id = req.header.sender;
  r.request_id = req.command_id;
  r.accepted = accepted;
  r.command_id = command_id;
  r.reason = std::move(reason);
  reply_pub_.publish(r);
  return r;
}

void MissionManager::on_operator_request(const aerie_msgs::command_t& req,
                                         std::string_view channel) {
  const auto refuse = [&](const std::string& why) {
    ++refused_;
    log(EventLevel::kWarning, 0, "refused operator command: " + why);
    reply(req, false, 0, why);
  };
  const Verification v = verifier_.verify(req, channel, executor_.now());
  if (!v.ok()) {
    refuse(v.reason);
    return;
  }
  constexpr std::int32_t kOperator = aerie_msgs::header_t::OPERATOR;
  if (req.header.sender != kOperator) {
    refuse(fmt::format("request {} from sender {}: only the operator ({}) sends these",
                       req.command_id, req.header.sender, kOperator));
    return;
  }
  if (verifier_.has_key(kOperator) && req.signature.key_id != kOperator) {
    refuse(fmt::format("request {} signed with key {}, not the operator's key {}", req.command_id,
                       req.signature.key_id, kOperator));
    return;
  }
  const auto key = std::make_pair(req.header.sender, req.command_id);
  if (auto it = answered_.find(key); it != answered_.end()) {
    aerie_msgs::operator_reply_t again = it->second;
    reply_pub_.publish(again);  // the operator did not hear the first answer
    return;
  }
  ++operator_requests_;
  std::int64_t id = 0;
  std::string reason;
  const std::string kind = command_name(req.kind.value);
  if (req.kind.value < aerie_msgs::command_kind_t::START ||
      req.kind.value > aerie_msgs::command_kind_t::RETURN_TO_LAUNCH) {
    reason = fmt::format("request {}: {} is not a command", req.command_id, kind);
  } else if (req.target != aerie_msgs::command_t::FLEET && agents_.count(req.target) == 0) {
    reason = fmt::format("request {}: {} to {}: no such agent in the fleet", req.command_id, kind,
                         target_name(req.target));
  } else {
    id = command(req.target, req.kind.value);
    reason = id != 0 ? fmt::format("command {}: {} to {}", id, kind, target_name(req.target))
                     : fmt::format("request {}: {} to {}: no live agent", req.command_id, kind,
                                   target_name(req.target));
  }
  if (id != 0) {
    log(EventLevel::kInfo, 0,
        fmt::format("operator request {} accepted: {}", req.command_id, reason));
  } else {
    ++refused_;
    log(EventLevel::kWarning, 0, "refused operator command: " + reason);
  }
  answered_.emplace(key, reply(req, id != 0, id, reason));
  answered_order_.push_back(key);
  if (answered_order_.size() > kOperatorMemory) {
    answered_.erase(answered_order_.front());
    answered_order_.pop_front();
  }
}

}  // namespace aerie
