#include "groundstation/rtcm_relay_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "protocol/channels.hpp"
#include "protocol/codec.hpp"

namespace aerie {

RtcmRelayCore::RtcmRelayCore(Bus& bus, Executor& executor, const Signer& signer,
                             RtcmRelayCoreOptions options, RtcmDatagramSink second_link,
                             const Executor* stamps)
    : executor_(executor),
      signer_(signer),
      options_(std::move(options)),
      sink_(std::move(second_link)),
      publisher_(bus, stamps != nullptr ? *stamps : executor, std::string(channels::kRtcm),
                 signer.node_id(), &signer) {
  if (options_.rate_window <= Duration::zero()) {
    throw std::invalid_argument("rtcm relay: rate_window must be positive");
  }
  frame_handler_ = [this](std::span<const std::uint8_t> f) { on_frame(f); };
  sample_timer_ = executor_.every(
      options_.rate_window / 5, [this] { sample(); }, Duration::zero());
}

std::size_t RtcmRelayCore::feed(std::span<const std::uint8_t> bytes) {
  source_.bytes += bytes.size();
  finished_ = false;
  return framer_.feed(bytes, frame_handler_);
}

std::size_t RtcmRelayCore::finish() {
  const std::size_t n = framer_.finish(frame_handler_);
  finished_ = true;
  return n;
}

void RtcmRelayCore::discard_pending() { framer_.discard_pending(); }

void RtcmRelayCore::on_frame(std::span<const std::uint8_t> frame) {
  const Time now = executor_.now();
  ++source_.frames;
  last_frame_ = now;

  msg_.relay_seq = ++relay_seq_;
  msg_.link = aerie_msgs::rtcm_t::LINK_LCM;
  msg_.length = static_cast<std::int32_t>(frame.size());
  msg_.frame.assign(frame.begin(), frame.end());
  bool ok = false;
  try {
    ok = publisher_.publish(msg_);
  } catch (const std::exception& e) {
    spdlog::warn("rtcm relay: LCM publish of relay_seq {} failed: {}", relay_seq_, e.what());
  }
  if (ok) {
    ++lcm_.frames;
    lcm_.bytes += frame.size();
    last_lcm_ = now;
  } else {
    ++lcm_failures_;
  }

  if (options_.on_frame) options_.on_frame(frame);
  if (!sink_) return;
  msg_.link = aerie_msgs::rtcm_t::LINK_UDP_BROADCAST;  // header as stamped for LCM
  signer_.sign(msg_);
  datagram_.resize(static_cast<std::size_t>(msg_.getEncodedSize()));
  msg_.encode(datagram_.data(), 0, static_cast<int>(datagram_.size()));
  bool sent = false;
  try {
    sent = sink_(datagram_);
  } catch (const std::exception& e) {
    spdlog::warn("rtcm relay: second link refused relay_seq {}: {}", relay_seq_, e.what());
  }
  if (!sent) {
    ++udp_failures_;
    return;
  }
  ++udp_.frames;
  udp_.bytes += frame.size();
  last_udp_ = now;
}

void RtcmRelayCore::sample() {
  samples_.push_back({executor_.now(), source_, lcm_, udp_});
  while (samples_.size() > 6) samples_.pop_front();
}

RtcmRelayHealth RtcmRelayCore::health() const {
  const Time now = executor_.now();
  RtcmRelayHealth h;
  const Sample* base = samples_.empty() ? nullptr : &samples_.front();
  const double span = base != nullptr ? to_seconds(now - base->t) : 0.0;
  const auto rate = [&](std::uint64_t cur, std::uint64_t old) {
    return span > 0 ? static_cast<double>(cur - old) / span : 0.0;
  };
  const auto age = [&](const std::optional<Time>& t) -> std::optional<Duration> {
    if (!t) return std::nullopt;
    return now - *t;
  };

  const rtcm3::FramerStats& fs = framer_.stats();
  h.source.url = options_.source_name;
  h.source.state = finished_ ? RtcmSourceState::kFinished : RtcmSourceState::kConnected;
  h.source.bytes = source_.bytes;
  h.source.frames = source_.frames;
  h.source.crc_errors = fs.crc_errors;
  h.source.skipped_bytes = fs.skipped_bytes;
  h.source.last_frame_age = age(last_frame_);

  h.lcm.bytes = lcm_.bytes;
  h.lcm.frames = lcm_.frames;
  h.lcm.send_failures = lcm_failures_;
  h.lcm.last_frame_age = age(last_lcm_);

  h.udp.enabled = static_cast<bool>(sink_);
  h.udp.bytes = udp_.bytes;
  h.udp.frames = udp_.frames;
  h.udp.send_failures = udp_failures_;
  h.udp.last_frame_age = age(last_udp_);
  if (base != nullptr) {
    h.source.bytes_per_s = rate(source_.bytes, base->source.bytes);
    h.source.frames_per_s = rate(source_.frames, base->source.frames);
    h.lcm.bytes_per_s = rate(lcm_.bytes, base->lcm.bytes);
    h.lcm.frames_per_s = rate(lcm_.frames, base->lcm.frames);
    h.udp.bytes_per_s = rate(udp_.bytes, base->udp.bytes);
    h.udp.frames_per_s = rate(udp_.frames, base->udp.frames);
  }
  h.last_relay_seq = relay_seq_;
  return h;
}

namespace {
aerie_msgs::rtcm_link_health_t to_link(const RtcmLinkHealth& l) {
  aerie_msgs::rtcm_link_health_t m{};
  m.enabled = l.enabled;
  m.bytes_per_s = l.bytes_per_s;
  m.frames_per_s = l.frames_per_s;
  m.last_frame_age = l.last_frame_age ? to_seconds(*l.last_frame_age) : -1.0;
  m.bytes = static_cast<std::int64_t>(l.bytes);
  m.frames = static_cast<std::int64_t>(l.frames);
  m.send_failures = static_cast<std::int64_t>(l.send_failures);
  return m;
}

std::optional<Duration> age_from(double seconds) {
  if (!(seconds >= 0)) return std::nullopt;
  return from_seconds(seconds);
}

std::uint64_t count_from(std::int64_t n) { return n > 0 ? static_cast<std::uint64_t>(n) : 0; }

RtcmLinkHealth from_link(const aerie_msgs::rtcm_link_health_t& m) {
  RtcmLinkHealth l;
  l.enabled = m.enabled;
  l.bytes_per_s = m.bytes_per_s;
  l.frames_per_s = m.frames_per_s;
  l.last_frame_age = age_from(m.last_frame_age);
  l.bytes = count_from(m.bytes);
  l.frames = count_from(m.frames);
  l.send_failures = count_from(m.send_failures);
  return l;
}
}  // namespace

aerie_msgs::rtcm_relay_health_t to_message(const RtcmRelayHealth& h) {
  using M = aerie_msgs::rtcm_relay_health_t;
  aerie_msgs::rtcm_relay_health_t m{};
  m.source_url = h.source.url;
  // The message's constants carry the same names as RtcmSourceState.
  m.source_state =
      static_cast<std::int8_t>(constant_value<M>(name_of(h.source.state)).value_or(M::CONNECTING));
  m.last_error = h.source.last_error;
  m.bytes_per_s = h.source.bytes_per_s;
  m.frames_per_s = h.source.frames_per_s;
  m.last_frame_age = h.source.last_frame_age ? to_seconds(*h.source.last_frame_age) : -1.0;
  m.bytes = static_cast<std::int64_t>(h.source.bytes);
  m.frames = static_cast<std::int64_t>(h.source.frames);
  m.crc_errors = static_cast<std::int64_t>(h.source.crc_errors);
  m.skipped_bytes = static_cast<std::int64_t>(h.source.skipped_bytes);
  m.reconnects = static_cast<std::int64_t>(h.source.reconnects);
  m.lcm = to_link(h.lcm);
  m.udp = to_link(h.udp);
  m.last_relay_seq = h.last_relay_seq;
  return m;
}

RtcmRelayHealth from_message(const aerie_msgs::rtcm_relay_health_t& m) {
  using M = aerie_msgs::rtcm_relay_health_t;
  RtcmRelayHealth h;
  h.source.url = m.source_url;
  h.source.state = enum_from_name<RtcmSourceState>(constant_name<M>(m.source_state))
                       .value_or(RtcmSourceState::kConnecting);
  h.source.last_error = m.last_error;
  h.source.bytes_per_s = m.bytes_per_s;
  h.source.frames_per_s = m.frames_per_s;
  h.source.last_frame_age = age_from(m.last_frame_age);
  h.source.bytes = count_from(m.bytes);
  h.source.frames = count_from(m.frames);
  h.source.crc_errors = count_from(m.crc_errors);
  h.source.skipped_bytes = count_from(m.skipped_bytes);
  h.source.reconnects = count_from(m.reconnects);
  h.lcm = from_link(m.lcm);
  h.udp = from_link(m.udp);
  h.last_relay_seq = m.last_relay_seq;
  return h;
}

RtcmHealthPublisher::RtcmHealthPublisher(Bus& bus, Executor& executor, HealthFn health,
                                         Duration period, std::int32_t sender)
    : health_(std::move(health)),
      publisher_(bus, executor, std::string(channels::kRtcmHealth), sender) {
  if (period <= Duration::zero()) {
    throw std::invalid_argument("rtcm health publisher: period must be positive");
  }
  if (!health_) throw std::invalid_argument("rtcm health publisher: no health function");
  timer_ = executor.every(period, [this] {
    aerie_msgs::rtcm_relay_health_t m = to_message(health_());
    if (publisher_.publish(m)) ++published_;
  });
}

}  // namespace aerie
