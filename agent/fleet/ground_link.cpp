#include "agent/fleet/ground_link.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"

namespace aerie::fleet {

namespace {
// Answers kept per kind: far more than the ground station has in flight at once.
constexpr std::size_t kAnswersKept = 256;

void remember(std::map<std::int64_t, std::string>& answers, std::int64_t id, std::string answer) {
  answers[id] = std::move(answer);
  while (answers.size() > kAnswersKept) answers.erase(answers.begin());
}
}  // namespace

GroundLink::GroundLink(Bus& bus, Executor& executor, hal::Hal& hal, std::int32_t agent_id,
                       const Signer& signer, Verifier& verifier, GroundLinkOptions options)
    : executor_(executor),
      hal_(hal),
      id_(agent_id),
      options_(options),
      verifier_(verifier),
      ack_pub_(bus, executor, std::string(channels::kAck), agent_id, &signer) {
  if (agent_id < 1 || agent_id > aerie_msgs::header_t::MAX_AGENT)
    throw std::invalid_argument("agent id " + std::to_string(agent_id) + " is not in 1.." +
                                std::to_string(aerie_msgs::header_t::MAX_AGENT));
  mission_sub_ = subscribe_signed<aerie_msgs::mission_t>(
      bus, channels::mission(agent_id), verifier, executor,
      [this](const aerie_msgs::mission_t& m, std::string_view) { mission(m); }, &stats_.drops);
  command_sub_ = subscribe_signed<aerie_msgs::command_t>(
      bus, std::string(channels::kCommand), verifier, executor,
      [this](const aerie_msgs::command_t& c, std::string_view) { command(c); }, &stats_.drops);
  // Only the ground station's heartbeat matters here: the others are not worth a verification.
  heartbeat_sub_ = subscribe<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat),
      [this](const aerie_msgs::heartbeat_t& hb, std::string_view channel) {
        if (hb.header.sender != aerie_msgs::header_t::GROUND_STATION) return;
        const Verification v = verifier_.verify(hb, channel, executor_.now());
        if (!v.ok()) {
          ++stats_.drops.unauthenticated;
          spdlog::warn("rejected {}", v.reason);
          return;
        }
        last_heartbeat_ = executor_.now();
        if (fallback_) {
          fallback_ = false;
          spdlog::info("agent {}: ground station heard, link up", id_);
          if (on_fallback) on_fallback(false);
        }
      },
      &stats_.drops);
  rtcm_sub_ = subscribe<aerie_msgs::rtcm_t>(
      bus, std::string(channels::kRtcm),
      [this](const aerie_msgs::rtcm_t& m, std::string_view) { rtcm(m); }, &stats_.drops);
  check_timer_ = executor_.every(options_.check_period, [this] { check(); });
}

void GroundLink::check() {
  if (fallback_ || !last_heartbeat_) return;
  if (executor_.now() - *last_heartbeat_ < options_.fallback_after) return;
  fallback_ = true;
  spdlog::warn("agent {}: no ground-station heartbeat for {:.1f} s, flying on its own", id_,
               heartbeat_age_s());
  if (on_fallback) on_fallback(true);
}

double GroundLink::heartbeat_age_s() const {
  return last_heartbeat_ ? to_seconds(executor_.now() - *last_heartbeat_) : -1.0;
}

double GroundLink::correction_age_s() const {
  return last_rtcm_ ? to_seconds(executor_.now() - *last_rtcm_) : -1.0;
}

void GroundLink::rtcm(const aerie_msgs::rtcm_t& msg) {
  // Both links carry the same signed message; the policy leaves the copies to the de-duplicator.
  const Verification v = verifier_.verify(msg, channels::kRtcm, executor_.now());
  if (!v.ok()) {
    ++stats_.drops.unauthenticated;
    spdlog::warn("rejected {}", v.reason);
    return;
  }
  if (!dedup_.accept(msg)) return;
  hal_.send_rtcm(std::span<const std::uint8_t>(msg.frame.data(), msg.frame.size()));
  last_rtcm_ = executor_.now();
  ++stats_.rtcm_forwarded;
}

void GroundLink::mission(const aerie_msgs::mission_t& m) {
  if (auto known = mission_answers_.find(m.mission_id); known != mission_answers_.end()) {
    ++stats_.duplicates;
    ack(aerie_msgs::ack_t::SUBJECT_MISSION, m.mission_id, known->second);
    return;
  }
  std::string answer;
  if (m.agent_id != id_)
    answer =
        "mission " + std::to_string(m.mission_id) + " is for agent " + std::to_string(m.agent_id);
  else if (!on_mission)
    answer = "agent not ready for missions";
  else
    answer = on_mission(m);
  ++(answer.empty() ? stats_.missions : stats_.missions_refused);
  if (answer.empty())
    spdlog::info("agent {}: mission {} accepted ({} waypoints from {})", id_, m.mission_id,
                 m.num_waypoints, m.start_index);
  else
    spdlog::warn("agent {}: mission {} refused: {}", id_, m.mission_id, answer);
  remember(mission_answers_, m.mission_id, answer);
  ack(aerie_msgs::ack_t::SUBJECT_MISSION, m.mission_id, answer);
}

void GroundLink::command(const aerie_msgs::command_t& c) {
  if (c.target != id_ && c.target != aerie_msgs::command_t::FLEET) {
    ++stats_.not_for_us;
    return;
  }
  if (auto known = command_answers_.find(c.command_id); known != command_answers_.end()) {
    ++stats_.duplicates;
    ack(aerie_msgs::ack_t::SUBJECT_COMMAND, c.command_id, known->second);
    return;
  }
  std::string answer = on_command ? on_command(c.kind.value) : "agent not ready for commands";
  ++(answer.empty() ? stats_.commands : stats_.commands_refused);
  if (!answer.empty()) spdlog::warn("agent {}: command {} refused: {}", id_, c.command_id, answer);
  remember(command_answers_, c.command_id, answer);
  ack(aerie_msgs::ack_t::SUBJECT_COMMAND, c.command_id, answer);
}

void GroundLink::ack(std::int8_t subject, std::int64_t ref, const std::string& reason) {
  aerie_msgs::ack_t a{};
  a.agent_id = id_;
  a.subject = subject;
  a.ref_id = ref;
  a.accepted = reason.empty();
  a.reason = reason;
  ack_pub_.publish(a);
}

}  // namespace aerie::fleet
