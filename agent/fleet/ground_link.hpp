// The agent's side of the link to the ground station: missions and operator commands in (signed,
// verified, checked, acknowledged with a signed ack_t), the ground station's signed heartbeat
// watched (autonomous fallback after `fallback_after` of silence), and the relay's signed RTK
// corrections from both links passed once each (RtcmDedup) to the GNSS receiver.
//
// A node: it reacts to bus messages and one timer on the executor. What a mission or a command
// means is the agent's business: GroundLink asks `on_mission` / `on_command`, which answer with
// an empty string to accept or the reason to refuse; the answer goes back in the ack. A copy of
// a mission or command already answered (the ground station re-sends until it hears an ack) is
// acknowledged again with the first answer and not applied twice.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "agent/hal/hal.hpp"
#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/rtcm_dedup.hpp"
#include "protocol/signing.hpp"

namespace aerie::fleet {

struct GroundLinkOptions {
  Duration fallback_after = kLinkLossTimeout;              // ground-station silence [s]
  Duration check_period = std::chrono::milliseconds(100);  // heartbeat-age check
};

struct GroundLinkStats {
  std::uint64_t missions = 0, missions_refused = 0, commands = 0, commands_refused = 0;
  std::uint64_t duplicates = 0;  // re-sent missions/commands acknowledged again
  std::uint64_t not_for_us = 0;  // commands for other agents
  std::uint64_t rtcm_forwarded = 0;
  DropCounter drops;  // undecodable, invalid (message_checks.hpp) or unauthenticated messages
};

class GroundLink {
 public:
  // Answer to a mission or command: empty to accept, otherwise why it is refused.
  using MissionHandler = std::function<std::string(const aerie_msgs::mission_t&)>;
  using CommandHandler = std::function<std::string(std::int8_t kind)>;

  // @param agent_id 1..header_t::MAX_AGENT. @pre bus, executor, hal, signer and verifier outlive
  // the link. @throws std::invalid_argument for an id out of range.
  GroundLink(Bus& bus, Executor& executor, hal::Hal& hal, std::int32_t agent_id,
             const Signer& signer, Verifier& verifier, GroundLinkOptions options = {});
  GroundLink(const GroundLink&) = delete;
  GroundLink& operator=(const GroundLink&) = delete;

  MissionHandler on_mission;
  CommandHandler on_command;
  // Called when the autonomous fallback starts (true) or ends (false).
  std::function<void(bool fallback)> on_fallback;

  // A correction frame from either link (the LCM one is subscribed here; the UDP broadcast
  // link's receiver hands its decoded datagrams to this). Passed to the HAL if the ground
  // station signed it (else counted in stats().drops) and it is new.
  void rtcm(const aerie_msgs::rtcm_t& msg);

  // True while the ground station is silent for fallback_after (also before it was ever heard).
  bool fallback() const { return fallback_; }
  bool ever_heard() const { return last_heartbeat_.has_value(); }
  // [s] since the last ground-station heartbeat; negative if never heard.
  double heartbeat_age_s() const;
  const GroundLinkStats& stats() const { return stats_; }
  const RtcmDedupStats& rtcm_stats() const { return dedup_.stats(); }
  // [s] since the last correction frame passed to the receiver; negative if none.
  double correction_age_s() const;

 private:
  void mission(const aerie_msgs::mission_t& m);
  void command(const aerie_msgs::command_t& c);
  void ack(std::int8_t subject, std::int64_t ref, const std::string& reason);
  void check();

  Executor& executor_;
  hal::Hal& hal_;
  std::int32_t id_;
  GroundLinkOptions options_;
  Verifier& verifier_;
  Publisher<aerie_msgs::ack_t> ack_pub_;
  RtcmDedup dedup_;
  GroundLinkStats stats_;
  std::optional<Time> last_heartbeat_, last_rtcm_;
  bool fallback_ = true;
  std::map<std::int64_t, std::string> mission_answers_, command_answers_;
  Subscription mission_sub_, command_sub_, heartbeat_sub_, rtcm_sub_;
  TimerHandle check_timer_;
};

}  // namespace aerie::fleet
