#include "semaphore/lease_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "protocol/channels.hpp"

namespace aerie {

using aerie_msgs::dropbox_deny_t;

LeaseServerOptions LeaseServerOptions::from_config(const Config& c) {
  LeaseServerOptions o;
  o.database = c.get<std::string>("database");
  const double lease_s = c.get_or<double>("lease_s", to_seconds(o.lease));
  if (!(lease_s > 0)) throw c.error("lease_s", "must be positive");
  o.lease = from_seconds(lease_s);
  const double queue_s = c.get_or<double>("queue_timeout_s", to_seconds(o.queue_timeout));
  if (!(queue_s > 0)) throw c.error("queue_timeout_s", "must be positive");
  o.queue_timeout = from_seconds(queue_s);
  return o;
}

namespace {
const LeaseServerOptions& checked(const LeaseServerOptions& o) {
  if (o.lease <= Duration::zero()) throw std::invalid_argument("LeaseServer: lease must be > 0");
  if (o.queue_timeout <= Duration::zero()) {
    throw std::invalid_argument("LeaseServer: queue_timeout must be > 0");
  }
  return o;
}
}  // namespace

LeaseServer::LeaseServer(Bus& bus, Executor& executor, const Signer& signer, Verifier& verifier,
                         LeaseServerOptions options)
    : executor_(executor),
      options_(checked(std::move(options))),
      store_(options_.database),
      grant_pub_(bus, executor, std::string(channels::kDropboxGrant), signer.node_id(), &signer),
      deny_pub_(bus, executor, std::string(channels::kDropboxDeny), signer.node_id(), &signer) {
  holder_ = store_.open_lease();
  for (const QueuedRequest& q : store_.queue()) queue_.push_back(Waiting{q, executor_.now()});
  last_request_ = store_.last_request_ids();
  last_granted_ = store_.last_granted_request_ids();
  if (holder_) {
    spdlog::info("semaphore: restored lease {} of agent {} (expires in {:.1f} s), {} waiting",
                 holder_->token, holder_->agent_id, to_seconds(holder_->expiry - executor_.now()),
                 queue_.size());
    expiry_timer_ = executor_.after(holder_->expiry - executor_.now(), [this] {
      expire_if_due();
      grant_next();
    });
  }
  // Not in the constructor's stack: an expired restored lease ends, the next one is granted.
  start_timer_ = executor_.after(Duration::zero(), [this] {
    expire_if_due();
    grant_next();
  });
  request_sub_ = subscribe_signed<aerie_msgs::dropbox_request_t>(
      bus, std::string(channels::kDropboxRequest), verifier, executor,
      [this](const aerie_msgs::dropbox_request_t& r, std::string_view) { on_request(r); },
      &stats_.drops);
  release_sub_ = subscribe_signed<aerie_msgs::dropbox_release_t>(
      bus, std::string(channels::kDropboxRelease), verifier, executor,
      [this](const aerie_msgs::dropbox_release_t& r, std::string_view) { on_release(r); },
      &stats_.drops);
}

std::vector<QueuedRequest> LeaseServer::queue() const {
  std::vector<QueuedRequest> out;
  for (const Waiting& w : queue_) out.push_back(w.request);
  return out;
}

std::deque<LeaseServer::Waiting>::iterator LeaseServer::find_waiting(std::int32_t agent) {
  return std::find_if(queue_.begin(), queue_.end(),
                      [agent](const Waiting& w) { return w.request.agent_id == agent; });
}

// The Verifier let through only requests and releases signed by the agent they name.
void LeaseServer::on_request(const aerie_msgs::dropbox_request_t& r) {
  ++stats_.requests;
  const std::int32_t agent = r.agent_id;
  const Time now = executor_.now();
  expire_if_due();
  auto last = last_request_.find(agent);
  if (last != last_request_.end() && r.request_id < last->second) {
    ++stats_.ignored;
    spdlog::warn("semaphore: agent {} request {} is older than its request {}: ignored", agent,
                 r.request_id, last->second);
    return;
  }
  if (holder_ && holder_->agent_id == agent) {
    if (holder_->request_id == r.request_id) {
      ++stats_.regrants;
      send_grant(*holder_);
      return;
    }
    spdlog::info("semaphore: holder {} asks again (request {}): lease {} ends", agent, r.request_id,
                 holder_->token);
    end_lease("superseded");
  }
  auto it = find_waiting(agent);
  if (it != queue_.end()) {
    it->last_heard = now;
    if (it->request.request_id != r.request_id) {
      it->request.request_id = r.request_id;
      store_.enqueue(it->request);  // keeps its place
      last_request_[agent] = r.request_id;
    }
  } else {
    auto served = last_granted_.find(agent);
    if (served != last_granted_.end() && served->second == r.request_id) {
      ++stats_.ignored;
      spdlog::info("semaphore: agent {} request {} was already served: ignored", agent,
                   r.request_id);
      return;
    }
    QueuedRequest q{agent, r.request_id, now};
    store_.enqueue(q);
    last_request_[agent] = r.request_id;
    queue_.push_back(Waiting{q, now});
  }
  grant_next();
  if (holder_ && holder_->agent_id == agent) return;  // its turn came: the grant is out
  it = find_waiting(agent);
  if (it == queue_.end()) return;
  const auto position = static_cast<std::int32_t>(it - queue_.begin()) + 1;
  send_deny(agent, r.request_id, 0, dropbox_deny_t::QUEUED, position,
            "waiting behind " + std::to_string(position - 1) + " and holder " +
                (holder_ ? std::to_string(holder_->agent_id) : std::string("none")));
}

void LeaseServer::on_release(const aerie_msgs::dropbox_release_t& r) {
  const std::int32_t agent = r.agent_id;
  if (r.fencing_token == 0) {
    auto it = find_waiting(agent);
    if (it != queue_.end()) {
      spdlog::info("semaphore: agent {} withdraws request {}", agent, it->request.request_id);
      store_.dequeue(agent);
      queue_.erase(it);
    }
    return;
  }
  expire_if_due();
  if (holder_ && holder_->token == r.fencing_token && holder_->agent_id == agent) {
    ++stats_.releases;
    end_lease("released");
    grant_next();
    return;
  }
  ++stats_.refused;
  const std::optional<GrantRecord> g = store_.grant(r.fencing_token);
  if (g && g->lease.agent_id == agent) {
    const std::string detail =
        "lease " + std::to_string(r.fencing_token) + " already ended (" + g->end_reason + ")";
    spdlog::warn("semaphore: late release from agent {}: {}: refused", agent, detail);
    send_deny(agent, g->lease.request_id, r.fencing_token, dropbox_deny_t::STALE_TOKEN, 0, detail);
  } else {
    const std::string detail = "agent never held lease " + std::to_string(r.fencing_token);
    spdlog::warn("semaphore: release from agent {}: {}: refused", agent, detail);
    send_deny(agent, 0, r.fencing_token, dropbox_deny_t::NOT_HOLDER, 0, detail);
  }
}

bool LeaseServer::check_fence(std::int32_t agent_id, std::int64_t token) {
  expire_if_due();
  if (holder_ && holder_->agent_id == agent_id && holder_->token == token) return true;
  ++stats_.refused;
  spdlog::warn("semaphore: drop by agent {} under token {} refused (current: {})", agent_id, token,
               holder_ ? "agent " + std::to_string(holder_->agent_id) + " token " +
                             std::to_string(holder_->token)
                       : std::string("none"));
  return false;
}

void LeaseServer::expire_if_due() {
  if (!holder_ || executor_.now() < holder_->expiry) return;
  ++stats_.expiries;
  spdlog::warn("semaphore: lease {} of agent {} expired unreleased", holder_->token,
               holder_->agent_id);
  end_lease("expired");
}

void LeaseServer::end_lease(std::string_view reason) {
  store_.end(holder_->token, executor_.now(), reason);
  holder_.reset();
  expiry_timer_.reset();
}

void LeaseServer::grant_next() {
  expire_if_due();
  if (holder_) return;
  const Time now = executor_.now();
  while (!queue_.empty()) {
    const Waiting head = queue_.front();
    if (now - head.last_heard > options_.queue_timeout) {
      ++stats_.skipped;
      spdlog::warn("semaphore: agent {} silent for {:.1f} s while waiting: dropped from the queue",
                   head.request.agent_id, to_seconds(now - head.last_heard));
      store_.dequeue(head.request.agent_id);
      queue_.pop_front();
      continue;
    }
    holder_ = store_.grant(head.request, now, options_.lease);  // durable before it is sent
    queue_.pop_front();
    last_granted_[head.request.agent_id] = head.request.request_id;
    ++stats_.grants;
    expiry_timer_ = executor_.after(options_.lease, [this] {
      expire_if_due();
      grant_next();
    });
    spdlog::info("semaphore: lease {} to agent {} (request {}), {} waiting", holder_->token,
                 holder_->agent_id, holder_->request_id, queue_.size());
    send_grant(*holder_);
    return;
  }
}

void LeaseServer::send_grant(const Lease& lease) {
  aerie_msgs::dropbox_grant_t g{};
  g.agent_id = lease.agent_id;
  g.request_id = lease.request_id;
  g.fencing_token = lease.token;
  g.lease_expiry_utime = to_utime(lease.expiry);
  grant_pub_.publish(g);
}

void LeaseServer::send_deny(std::int32_t agent, std::int64_t request_id, std::int64_t token,
                            std::int8_t reason, std::int32_t position, std::string detail) {
  dropbox_deny_t d{};
  d.agent_id = agent;
  d.request_id = request_id;
  d.fencing_token = token;
  d.reason = reason;
  d.queue_position = position;
  d.detail = std::move(detail);
  deny_pub_.publish(d);
}

}  // namespace aerie
