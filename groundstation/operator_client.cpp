#include "groundstation/operator_client.hpp"

#include <algorithm>
#include <stdexcept>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "protocol/channels.hpp"

namespace aerie {

namespace {
constexpr std::int32_t kOperator = aerie_msgs::header_t::OPERATOR;
}  // namespace

std::int8_t operator_command_kind(const std::string& word) {
  using K = aerie_msgs::command_kind_t;
  if (word == "start") return K::START;
  if (word == "pause") return K::PAUSE;
  if (word == "resume") return K::RESUME;
  if (word == "abort") return K::ABORT;
  if (word == "land") return K::LAND;
  if (word == "return") return K::RETURN_TO_LAUNCH;
  throw std::invalid_argument("unknown command '" + word + "'");
}

OperatorClient::OperatorClient(Bus& bus, Executor& executor, const Signer& signer,
                               Verifier& verifier, OperatorClientOptions options)
    : executor_(executor),
      verifier_(verifier),
      options_(options),
      pub_(bus, executor, std::string(channels::kOperatorCommand), kOperator, &signer) {
  // The ground station's clock is not known before its first heartbeat: that one is checked for
  // signature, role and replay only.
  heartbeat_sub_ = subscribe<aerie_msgs::heartbeat_t>(
      bus, std::string(channels::kHeartbeat),
      [this](const aerie_msgs::heartbeat_t& hb, std::string_view channel) {
        if (hb.header.sender != aerie_msgs::header_t::GROUND_STATION) return;
        const Verification v = verifier_.verify(hb, channel, std::nullopt);
        if (!v.ok()) {
          ++drops_.unauthenticated;
          return;
        }
        const bool first = !gs_utime_;
        gs_utime_ = hb.header.utime;
        gs_heard_at_ = executor_.now();
        if (first)
          for (auto& [id, p] : pending_)
            if (!p.answered) send(p);
      });
  reply_sub_ = subscribe<aerie_msgs::operator_reply_t>(
      bus, std::string(channels::kOperatorReply),
      [this](const aerie_msgs::operator_reply_t& r, std::string_view channel) {
        const std::optional<Time> now = ground_clock();
        if (!now) return;  // nothing was asked yet
        const Verification v = verifier_.verify(r, channel, now);
        if (!v.ok()) {
          ++drops_.unauthenticated;
          return;
        }
        on_reply(r);
      },
      &drops_);
}

std::optional<Time> OperatorClient::ground_clock() const {
  if (!gs_utime_) return std::nullopt;
  return from_utime(*gs_utime_) + std::min(executor_.now() - gs_heard_at_, kClockExtrapolation);
}

void OperatorClient::send(Pending& p) {
  const std::optional<Time> at = ground_clock();
  if (!at) return;
  ++p.sends;
  pub_.publish_at(p.request, *at);
}

std::int64_t OperatorClient::request(std::int32_t target, std::int8_t kind,
                                     AnswerHandler on_answer) {
  // Unique per operator: one request per us of its clock.
  const std::int64_t id = std::max(last_id_ + 1, to_utime(executor_.now()));
  last_id_ = id;
  Pending& p = pending_[id];
  p.request.command_id = id;
  p.request.target = target;
  p.request.kind.value = kind;
  p.on_answer = std::move(on_answer);
  // Re-sent (freshly signed) until answered: the ground station executes a request once.
  p.resend = executor_.every(
      options_.resend_period, [this, id] { send(pending_.at(id)); }, Duration::zero());
  return id;
}

int OperatorClient::sends(std::int64_t request_id) const {
  auto it = pending_.find(request_id);
  return it == pending_.end() ? 0 : it->second.sends;
}

void OperatorClient::on_reply(const aerie_msgs::operator_reply_t& r) {
  if (r.header.sender != aerie_msgs::header_t::GROUND_STATION || r.operator_id != kOperator) return;
  auto it = pending_.find(r.request_id);
  if (it == pending_.end() || it->second.answered) return;
  Pending& p = it->second;
  p.answered = true;
  p.resend.reset();
  if (p.on_answer) p.on_answer(r);
}

}  // namespace aerie
