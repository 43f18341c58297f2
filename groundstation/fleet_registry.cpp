#include "groundstation/fleet_registry.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "protocol/channels.hpp"

namespace aerie {

namespace {
bool valid_agent(int id) { return id >= 1 && id <= aerie_msgs::header_t::MAX_AGENT; }
}  // namespace

FleetRegistry::FleetRegistry(Bus& bus, Executor& executor, EventLog& log, Verifier& verifier,
                             std::vector<int> fleet, FleetRegistryOptions options)
    : executor_(executor), log_(log), fleet_(std::move(fleet)), options_(options) {
  for (int id : fleet_) {
    TrackedMav& m = mavs_[id];
    m.id = id;
    m.in_fleet = true;
  }
  heartbeat_sub_ = subscribe_signed<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat), verifier, executor,
      [this](const aerie_msgs::heartbeat_t& hb, std::string_view) {
        ++messages_;
        if (hb.role != aerie_msgs::heartbeat_t::ROLE_AGENT || !valid_agent(hb.header.sender))
          return;
        if (TrackedMav* m = track(hb.header.sender)) heard(*m, executor_.now());
      },
      &drops_);
  status_sub_ = subscribe_signed<aerie_msgs::agent_status_t>(
      bus, std::string(channels::kAgentStatus), verifier, executor,
      [this](const aerie_msgs::agent_status_t& s, std::string_view) { on_status(s); }, &drops_);
  odometry_sub_ = subscribe_signed<aerie_msgs::odometry_t>(
      bus, std::string(channels::kOdometry), verifier, executor,
      [this](const aerie_msgs::odometry_t& o, std::string_view) {
        ++messages_;
        if (!valid_agent(o.agent_id)) return;
        TrackedMav* m = track(o.agent_id);
        if (m == nullptr) return;
        m->position = {o.position.x, o.position.y, o.position.z};
        m->velocity = {o.velocity.x, o.velocity.y, o.velocity.z};
        m->odometry_at = m->last_message = executor_.now();
      },
      &drops_);
  check_timer_ = executor.every(options_.check_period, [this] { check(); });
}

const TrackedMav* FleetRegistry::find(int id) const {
  auto it = mavs_.find(id);
  return it == mavs_.end() ? nullptr : &it->second;
}

LinkState FleetRegistry::link(int id) const {
  const TrackedMav* m = find(id);
  return m != nullptr ? m->link : LinkState::kNeverHeard;
}

void FleetRegistry::on_link_change(LinkListener listener) {
  listeners_.push_back(std::move(listener));
}

TrackedMav* FleetRegistry::track(int id) {
  auto it = mavs_.find(id);
  if (it != mavs_.end()) return &it->second;
  const Time now = executor_.now();
  if (!fleet_.empty()) {
    ++ignored_;
    ++ignored_unlogged_;
    if (!ignored_logged_at_ || now - *ignored_logged_at_ >= std::chrono::seconds(1)) {
      log_.add(now, EventLevel::kWarning, id,
               fmt::format("agent {} is not in the fleet file: ignored ({} message{} of agents "
                           "outside the fleet ignored since the last warning)",
                           id, ignored_unlogged_, ignored_unlogged_ == 1 ? "" : "s"));
      ignored_logged_at_ = now;
      ignored_unlogged_ = 0;
    }
    return nullptr;
  }
  log_.add(now, EventLevel::kInfo, id, fmt::format("agent {} appeared", id));
  TrackedMav& m = mavs_[id];
  m.id = id;
  return &m;
}

void FleetRegistry::heard(TrackedMav& m, Time now) {
  const LinkState before = m.link;
  if (before == LinkState::kNeverHeard)
    log_.add(now, EventLevel::kInfo, m.id, fmt::format("agent {} link up", m.id));
  m.link = LinkState::kUp;
  m.last_heard = m.last_message = now;
  if (before != LinkState::kUp) changed(m.id, before, LinkState::kUp);
}

void FleetRegistry::on_status(const aerie_msgs::agent_status_t& s) {
  ++messages_;
  if (!valid_agent(s.agent_id)) return;
  TrackedMav* tracked = track(s.agent_id);
  if (tracked == nullptr) return;
  TrackedMav& m = *tracked;
  const Time now = executor_.now();
  const int id = s.agent_id;
  heard(m, now);
  if (!m.status || m.status->mission_state.value != s.mission_state.value) {
    log_.add(now, EventLevel::kInfo, id,
             fmt::format("agent {} state {} -> {}", id,
                         m.status ? name_of(m.status->mission_state) : std::string("(none)"),
                         name_of(s.mission_state)));
  }
  using Health = aerie_msgs::estimator_health_t;
  if ((!m.status && s.estimator_health.value != Health::OK &&
       s.estimator_health.value != Health::INITIALIZING) ||
      (m.status && m.status->estimator_health.value != s.estimator_health.value)) {
    const bool bad =
        s.estimator_health.value == Health::DEGRADED || s.estimator_health.value == Health::FAILED;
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
  m.status_at = now;
}

void FleetRegistry::check() {
  const Time now = executor_.now();
  std::vector<int> newly_lost;
  for (auto& [id, m] : mavs_) {
    if (m.link != LinkState::kUp || !m.last_heard) continue;
    if (now - *m.last_heard < options_.lost_after) continue;
    m.link = LinkState::kLost;
    newly_lost.push_back(id);
    const std::string state =
        m.status ? name_of(m.status->mission_state) : std::string("no status");
    log_.add(now, EventLevel::kWarning, id,
             fmt::format("agent {} lost: nothing heard for {:.1f} s (last state {})", id,
                         to_seconds(now - *m.last_heard), state));
  }
  for (int id : newly_lost) changed(id, LinkState::kUp, LinkState::kLost);
}

void FleetRegistry::changed(int id, LinkState from, LinkState to) {
  for (const LinkListener& l : listeners_) l(id, from, to);
}

}  // namespace aerie
