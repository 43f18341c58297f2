#include "groundstation/rtcm_relay.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <stdexcept>
#include <utility>

namespace aerie {
namespace asio = boost::asio;
using boost::system::error_code;

namespace {
RtcmRelayCoreOptions core_options(const RtcmRelayOptions& o, RtcmFrameObserver on_frame) {
  RtcmRelayCoreOptions c;
  c.source_name = o.source.url();
  c.rate_window = o.rate_window;
  c.on_frame = std::move(on_frame);
  return c;
}
}  // namespace

RtcmRelay::RtcmRelay(Bus& bus, RealtimeExecutor& executor, const Signer& signer,
                     RtcmRelayOptions options, const Executor* stamps)
    : executor_(executor),
      options_(std::move(options)),
      udp_out_(executor.io_context()),
      core_(bus, executor, signer,
            core_options(options_,
                         [this](std::span<const std::uint8_t> f) {
                           if (caster_) caster_->send(f);
                         }),
            options_.udp_enabled
                ? RtcmDatagramSink([this](std::span<const std::uint8_t> d) { return send_udp(d); })
                : RtcmDatagramSink{},
            stamps),
      backoff_(options_.backoff_initial) {
  if (options_.stall_timeout <= Duration::zero() || options_.backoff_initial <= Duration::zero() ||
      options_.backoff_max <= Duration::zero() || options_.file_tick <= Duration::zero() ||
      options_.rate_window <= Duration::zero()) {
    throw std::invalid_argument(
        "rtcm relay: stall_timeout, backoff_initial, backoff_max, file_tick and rate_window must "
        "be positive");
  }
  const RtcmSource& src = options_.source;

  if (options_.udp_enabled) {
    error_code ec;
    const auto ip = asio::ip::make_address_v4(options_.udp_address, ec);
    if (ec) {
      throw std::invalid_argument("rtcm relay: UDP link address '" + options_.udp_address +
                                  "' is not an IPv4 address");
    }
    udp_out_endpoint_ = asio::ip::udp::endpoint(ip, options_.udp_port);
    udp_out_.open(asio::ip::udp::v4(), ec);
    if (!ec) udp_out_.set_option(asio::socket_base::broadcast(true), ec);
    if (!ec) udp_out_.non_blocking(true, ec);
    if (ec) {
      throw std::runtime_error("rtcm relay: cannot open the UDP link socket for " +
                               options_.udp_address + ": " + ec.message());
    }
  }

  if (options_.serve) {
    caster_ = std::make_unique<NtripCaster>(executor_, *options_.serve);
    spdlog::info("rtcm relay: serving the corrections as NTRIP caster {} (port {})",
                 options_.serve->url(), caster_->port());
  }
  transport_ = make_rtcm_transport(executor_, src, options_.file_tick);
  open();
  // A udp://, serial:// or file:// source that cannot be set up on the first try is a
  // configuration error (a TCP server that is not up yet is not: it is retried).
  if (state_ == RtcmSourceState::kWaitingToReconnect && src.kind != RtcmSource::Kind::kTcpClient &&
      src.kind != RtcmSource::Kind::kNtrip) {
    const std::string why = last_error_;
    reopen_timer_.reset();
    close();
    throw std::runtime_error("rtcm source " + src.url() + ": " + why);
  }

  const Duration check = std::clamp<Duration>(
      options_.stall_timeout / 10, std::chrono::milliseconds(10), std::chrono::seconds(1));
  watchdog_timer_ = executor_.every(check, [this] { watchdog(); });
}

RtcmRelay::~RtcmRelay() { close(); }

void RtcmRelay::open() {
  if (opens_++ > 0) spdlog::info("rtcm relay: reopening {}", options_.source.url());
  state_ = RtcmSourceState::kConnecting;
  last_rx_ = executor_.now();
  RtcmTransportHandlers h;
  h.connected = [this] { on_connected(); };
  h.bytes = [this](std::span<const std::uint8_t> b) { on_bytes(b); };
  h.failed = [this](const std::string& reason) { fail(reason); };
  h.finished = [this] { on_finished(); };
  transport_->open(std::move(h));
}

void RtcmRelay::on_connected() {
  state_ = RtcmSourceState::kConnected;
  last_rx_ = executor_.now();
  udp_in_port_ = transport_->local_port();
  if (options_.source.kind == RtcmSource::Kind::kTcpClient ||
      options_.source.kind == RtcmSource::Kind::kNtrip)
    spdlog::info("rtcm relay: connected to {}", options_.source.url());
}

void RtcmRelay::on_bytes(std::span<const std::uint8_t> bytes) {
  last_rx_ = executor_.now();
  if (core_.feed(bytes) > 0) backoff_ = options_.backoff_initial;
}

void RtcmRelay::on_finished() {
  core_.finish();
  close();
  state_ = RtcmSourceState::kFinished;
  spdlog::info("rtcm relay: end of {}", options_.source.path);
}

bool RtcmRelay::send_udp(std::span<const std::uint8_t> datagram) {
  error_code ec;
  udp_out_.send_to(asio::buffer(datagram.data(), datagram.size()), udp_out_endpoint_, 0, ec);
  if (ec) {
    if (udp_failures_++ == 0 || udp_failures_ % 1000 == 0) {
      spdlog::warn("rtcm relay: UDP send to {}:{} failed ({} so far): {}", options_.udp_address,
                   options_.udp_port, udp_failures_, ec.message());
    }
    return false;
  }
  return true;
}

void RtcmRelay::close() {
  if (transport_) transport_->close();
  core_.discard_pending();  // the rest of a cut frame will not come
}

void RtcmRelay::fail(const std::string& reason) {
  close();
  last_error_ = reason;
  state_ = RtcmSourceState::kWaitingToReconnect;
  spdlog::warn("rtcm relay: {}; reopening in {:.1f} s", reason, to_seconds(backoff_));
  const Duration wait = backoff_;
  backoff_ = std::min(backoff_ * 2, options_.backoff_max);
  reopen_timer_ = executor_.after(wait, [this] { open(); });
}

void RtcmRelay::watchdog() {
  if (state_ != RtcmSourceState::kConnecting && state_ != RtcmSourceState::kConnected) return;
  if (!transport_->can_stall()) return;
  const Duration silent = executor_.now() - last_rx_;
  if (silent >= options_.stall_timeout) {
    fail(std::string(state_ == RtcmSourceState::kConnecting ? "connecting" : "no data") + " for " +
         std::to_string(to_seconds(silent)).substr(0, 4) + " s");
  }
}

RtcmRelayHealth RtcmRelay::health() const {
  RtcmRelayHealth h = core_.health();
  h.source.url = options_.source.url();
  h.source.state = state_;
  h.source.last_error = last_error_;
  h.source.reconnects = opens_ > 0 ? opens_ - 1 : 0;
  return h;
}

}  // namespace aerie
