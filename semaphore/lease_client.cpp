#include "semaphore/lease_client.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"

namespace aerie {

using aerie_msgs::dropbox_deny_t;

namespace {
std::int32_t checked(std::int32_t agent_id, const LeaseClientOptions& o) {
  if (agent_id < 1 || agent_id > aerie_msgs::header_t::MAX_AGENT) {
    throw std::invalid_argument("LeaseClient: agent id " + std::to_string(agent_id) +
                                " is outside 1.." +
                                std::to_string(aerie_msgs::header_t::MAX_AGENT));
  }
  if (o.retry_interval <= Duration::zero() || o.unreachable_after <= Duration::zero() ||
      o.safety_margin < Duration::zero()) {
    throw std::invalid_argument(
        "LeaseClient: retry_interval and unreachable_after must be > 0, safety_margin >= 0");
  }
  return agent_id;
}
}  // namespace

LeaseClient::LeaseClient(Bus& bus, Executor& executor, std::int32_t agent_id, const Signer& signer,
                         Verifier& verifier, LeaseClientOptions options)
    : executor_(executor),
      agent_id_(checked(agent_id, options)),
      options_(options),
      request_pub_(bus, executor, std::string(channels::kDropboxRequest), agent_id, &signer),
      release_pub_(bus, executor, std::string(channels::kDropboxRelease), agent_id, &signer) {
  grant_sub_ = subscribe_signed<aerie_msgs::dropbox_grant_t>(
      bus, std::string(channels::kDropboxGrant), verifier, executor,
      [this](const aerie_msgs::dropbox_grant_t& g, std::string_view) { on_grant(g); }, &drops_);
  deny_sub_ = subscribe_signed<aerie_msgs::dropbox_deny_t>(
      bus, std::string(channels::kDropboxDeny), verifier, executor,
      [this](const aerie_msgs::dropbox_deny_t& d, std::string_view) { on_deny(d); }, &drops_);
}

bool LeaseClient::holding() const {
  return state_ == LeaseState::kHolding && executor_.now() < holding_until_;
}

bool LeaseClient::request() {
  if (state_ != LeaseState::kIdle && state_ != LeaseState::kUnreachable) return false;
  start_request();
  return true;
}

void LeaseClient::start_request() {
  // Unique per agent across restarts as long as the agent's clock does not step back.
  request_id_ = std::max(request_id_ + 1, to_utime(executor_.now()));
  last_answer_ = executor_.now();
  position_ = 0;
  send_request();
  retry_timer_ = executor_.every(options_.retry_interval, [this] { retry_tick(); });
  set_state(LeaseState::kRequesting);
}

void LeaseClient::release() {
  if (state_ == LeaseState::kHolding) {
    expiry_timer_.reset();
    send_release(token_);
    set_state(LeaseState::kIdle);
  } else if (pending()) {
    retry_timer_.reset();
    send_release(0);  // withdraw
    set_state(LeaseState::kIdle);
  }
}

void LeaseClient::retry_tick() {
  if (!pending()) {
    retry_timer_.reset();
    return;
  }
  if (executor_.now() - last_answer_ >= options_.unreachable_after) {
    spdlog::warn("semaphore client {}: no answer from the server for {:.1f} s: unreachable",
                 agent_id_, to_seconds(executor_.now() - last_answer_));
    retry_timer_.reset();
    send_release(0);  // best effort: do not leave a request behind that nobody waits for
    set_state(LeaseState::kUnreachable);
    return;
  }
  send_request();
}

void LeaseClient::send_request() {
  aerie_msgs::dropbox_request_t r{};
  r.agent_id = agent_id_;
  r.request_id = request_id_;
  request_pub_.publish(r);
}

void LeaseClient::send_release(std::int64_t token) {
  aerie_msgs::dropbox_release_t r{};
  r.agent_id = agent_id_;
  r.fencing_token = token;
  release_pub_.publish(r);
}

void LeaseClient::on_grant(const aerie_msgs::dropbox_grant_t& g) {
  if (g.agent_id != agent_id_) return;
  if (g.fencing_token <= highest_token_) return;  // a re-sent or older grant
  highest_token_ = g.fencing_token;
  if (!pending() || g.request_id != request_id_) {
    spdlog::info("semaphore client {}: unsolicited grant {} (request {}): releasing it", agent_id_,
                 g.fencing_token, g.request_id);
    send_release(g.fencing_token);
    return;
  }
  const Time until = from_utime(g.lease_expiry_utime) - options_.safety_margin;
  if (until <= executor_.now()) {
    spdlog::warn("semaphore client {}: grant {} arrived within the safety margin: asking again",
                 agent_id_, g.fencing_token);
    send_release(g.fencing_token);
    retry_timer_.reset();
    start_request();
    return;
  }
  retry_timer_.reset();
  token_ = g.fencing_token;
  holding_until_ = until;
  expiry_timer_ = executor_.after(until - executor_.now(), [this] {
    spdlog::warn("semaphore client {}: lease {} ran out before release", agent_id_, token_);
    set_state(LeaseState::kIdle);
  });
  set_state(LeaseState::kHolding);
}

void LeaseClient::on_deny(const aerie_msgs::dropbox_deny_t& d) {
  if (d.agent_id != agent_id_) return;
  if (d.reason == dropbox_deny_t::QUEUED) {
    if (!pending() || d.request_id != request_id_) return;
    last_answer_ = executor_.now();
    position_ = d.queue_position;
    if (state_ != LeaseState::kQueued) set_state(LeaseState::kQueued);
    return;
  }
  spdlog::info("semaphore client {}: server refused (reason {}): {}", agent_id_,
               static_cast<int>(d.reason), d.detail);
}

void LeaseClient::set_state(LeaseState s) {
  state_ = s;
  if (handler_) handler_(s);
}

}  // namespace aerie
