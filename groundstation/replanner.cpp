#include "groundstation/replanner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <exception>

#include "aerie_msgs/mission_state_t.hpp"

namespace aerie {

Replanner::Replanner(Executor& executor, FleetRegistry& registry, MissionDistribution& missions,
                     EventLog& log, bool enabled)
    : executor_(executor), registry_(registry), missions_(missions), log_(log), enabled_(enabled) {
  registry.on_link_change([this](int id, LinkState, LinkState to) {
    if (to == LinkState::kLost && missions_.missions().count(id) != 0) on_lost(id);
  });
}

void Replanner::log(EventLevel level, int agent, std::string text) {
  log_.add(executor_.now(), level, agent, std::move(text));
}

void Replanner::set_enabled(bool enabled) {
  if (enabled_ == enabled) return;
  enabled_ = enabled;
  log(EventLevel::kInfo, 0,
      enabled ? "re-planning of lost agents enabled by the operator"
              : "re-planning of lost agents disabled by the operator");
}

void Replanner::on_lost(int id) {
  const TrackedMav* m = registry_.find(id);
  const bool exploring = m != nullptr && m->status &&
                         m->status->mission_state.value == aerie_msgs::mission_state_t::EXPLORE;
  if (!exploring) {
    log(EventLevel::kInfo, id, fmt::format("agent {} was not exploring: no re-plan", id));
  } else if (!enabled_) {
    log(EventLevel::kInfo, id,
        fmt::format("agent {} was exploring; re-planning is disabled: its remainder stays "
                    "unassigned",
                    id));
  } else {
    replan_after_loss(id);
  }
}

std::string Replanner::unusable_start(const coverage::Point& p) const {
  if (!p.allFinite()) return fmt::format("({}, {}) is not finite", p.x(), p.y());
  const coverage::Ring& outer = missions_.arena().boundary.outer;
  if (outer.empty()) return "the arena has no outer ring";
  const coverage::Box box = coverage::box_of(outer);
  if (!box.near(p, kStartMargin)) {
    return fmt::format("({:.1f}, {:.1f}) m lies more than {:.0f} m outside the arena", p.x(), p.y(),
                       kStartMargin);
  }
  return "";
}

void Replanner::replan_after_loss(int lost_id) {
  const std::vector<coverage::Swath> flown = missions_.flown_swaths();
  std::vector<coverage::AgentSpec> alive;
  for (const auto& [id, t] : missions_.missions()) {
    const TrackedMav* m = registry_.find(id);
    if (m == nullptr || m->link != LinkState::kUp) continue;
    coverage::AgentSpec s = t.spec;
    if (m->odometry_at) {
      const coverage::Point at(m->position.x(), m->position.y());
      if (const std::string why = unusable_start(at); why.empty()) {
        s.start = at;
      } else {
        log(EventLevel::kWarning, id,
            fmt::format("agent {}'s odometry is not used as its re-plan start: {}", id, why));
      }
    }
    if (!s.start) {
      if (auto reached = missions_.reached_waypoint(id)) s.start = *reached;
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
    again = coverage::replan_remaining(missions_.arena(), flown, alive, missions_.fleet().params);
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
  std::vector<int> replaced;
  for (const auto& [id, t] : missions_.missions()) {
    if (id == lost_id ||
        std::any_of(again.agents.begin(), again.agents.end(),
                    [id = id](const coverage::AgentPlan& p) { return p.id == id; }))
      replaced.push_back(id);
  }
  for (int id : replaced) missions_.retire(id, id == lost_id);
  for (const coverage::AgentPlan& p : again.agents) missions_.send(p);
}

}  // namespace aerie
