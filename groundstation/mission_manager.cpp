#include "groundstation/mission_manager.hpp"

#include <fmt/format.h>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "protocol/channels.hpp"

namespace aerie {

std::vector<int> MissionManager::fleet_ids(const FleetConfig& fleet, const coverage::Arena& arena) {
  std::vector<int> ids;
  for (const coverage::AgentSpec& s : agent_specs(fleet, arena)) ids.push_back(s.id);
  return ids;
}

MissionManager::MissionManager(Bus& bus, Executor& executor, const Signer& signer,
                               Verifier& verifier, coverage::Arena arena, FleetConfig fleet,
                               EventLog& log, MissionManagerOptions options)
    : executor_(executor),
      verifier_(verifier),
      log_(log),
      options_(options),
      registry_(bus, executor, log, verifier, fleet_ids(fleet, arena),
                FleetRegistryOptions{options.lost_after, options.check_period}),
      ids_(executor),
      missions_(bus, executor, signer, registry_, std::move(arena), std::move(fleet), ids_, log,
                options.resend_period),
      commands_(bus, executor, signer, verifier, registry_, ids_, log,
                ReliableCommandsOptions{options.resend_period, options.command_max_sends}),
      gateway_(bus, executor, signer, verifier, registry_.fleet(), commands_, log),
      replanner_(executor, registry_, missions_, log, options.replan) {
  ack_sub_ = subscribe<aerie_msgs::ack_t>(
      bus, std::string(channels::kAck),
      [this](const aerie_msgs::ack_t& a, std::string_view ch) { on_ack(a, ch); }, &drops_);
  auto_start_timer_ = executor.every(options_.check_period, [this] { check_auto_start(); });
}

void MissionManager::log(EventLevel level, std::string text) {
  log_.add(executor_.now(), level, 0, std::move(text));
}

void MissionManager::check_auto_start() {
  if (!options_.auto_start || auto_started_at_ || !missions_.initial_plan()) return;
  for (const auto& [id, t] : missions_.missions()) {
    const TrackedMav* m = registry_.find(id);
    if (!t.mission_acked || m == nullptr || !m->status ||
        m->status->estimator_health.value != aerie_msgs::estimator_health_t::OK)
      return;
  }
  auto_started_at_ = executor_.now();
  log(EventLevel::kInfo, "every agent acknowledged its mission and is healthy: START");
  commands_.command(aerie_msgs::command_t::FLEET, aerie_msgs::command_kind_t::START);
}

void MissionManager::on_ack(const aerie_msgs::ack_t& ack, std::string_view channel) {
  const Verification v = verifier_.verify(ack, channel, executor_.now());
  if (!v.ok()) {
    ++refused_acks_;
    log(EventLevel::kWarning, "refused ack: " + v.reason);
    return;
  }
  if (missions_.missions().count(ack.agent_id) == 0) {
    ++refused_acks_;
    log(EventLevel::kWarning, fmt::format("refused ack from unknown agent {}", ack.agent_id));
    return;
  }
  if (ack.subject == aerie_msgs::ack_t::SUBJECT_MISSION) {
    missions_.on_ack(ack);
  } else if (ack.subject == aerie_msgs::ack_t::SUBJECT_COMMAND) {
    commands_.on_ack(ack);
  }
}

}  // namespace aerie
