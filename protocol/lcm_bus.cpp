#include "protocol/lcm_bus.hpp"

#include <lcm/lcm.h>
#include <poll.h>
#include <spdlog/spdlog.h>

#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <climits>
#include <regex>
#include <stdexcept>
#include <utility>

#include "protocol/realtime_executor.hpp"

namespace aerie {

struct LcmBus::Sub {
  LcmBus* bus;
  Handler handler;
  lcm_subscription_t* lcm_sub = nullptr;
  bool dead = false;
};

struct LcmBus::Watch {
  explicit Watch(boost::asio::io_context& io, int fd) : sd(io, fd), more(io) {}
  ~Watch() {
    // The descriptor belongs to LCM: stop watching without closing it.
    sd.cancel();
    sd.release();
    more.cancel();
  }
  boost::asio::posix::stream_descriptor sd;
  // Expires at once when a wake-up left messages waiting: they are dispatched after what else is
  // ready on the executor.
  boost::asio::steady_timer more;
};

namespace {

std::string with_receive_buffer(const std::string& url) {
  if (!url.starts_with("udpm://") || url.find("recv_buf_size=") != std::string::npos) return url;
  return url + (url.find('?') == std::string::npos ? "?" : "&") +
         "recv_buf_size=" + std::to_string(LcmBus::kDefaultRecvBufBytes);
}

}  // namespace

LcmBus::LcmBus(const std::string& url) : url_(url) {
  lcm_ = lcm_create(with_receive_buffer(url).c_str());
  if (lcm_ == nullptr) {
    throw std::runtime_error("cannot open LCM at '" + url +
                             "' (bad URL, or for udpm:// no multicast route: see README, "
                             "'Multicast on this machine')");
  }
}

LcmBus::~LcmBus() {
  watch_.reset();
  for (auto& [id, sub] : subs_) {
    if (sub->lcm_sub != nullptr) lcm_unsubscribe(lcm_, sub->lcm_sub);
  }
  subs_.clear();
  lcm_destroy(lcm_);
}

bool LcmBus::publish(std::string_view channel, std::span<const std::uint8_t> data) {
  const std::string ch(channel);
  if (lcm_publish(lcm_, ch.c_str(), data.data(), static_cast<unsigned int>(data.size())) != 0) {
    spdlog::warn("LCM {} refused a {}-byte message on {}", url_, data.size(), ch);
    return false;
  }
  return true;
}

void LcmBus::dispatch(const void* rbuf_ptr, const char* channel, void* user) {
  auto* sub = static_cast<Sub*>(user);
  if (sub->dead) return;
  const auto* rbuf = static_cast<const lcm_recv_buf_t*>(rbuf_ptr);
  try {
    sub->handler(
        BusMessage{channel, std::span<const std::uint8_t>(
                                static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size)});
  } catch (const std::exception& e) {
    ++sub->bus->handler_errors_;
    spdlog::error("bus handler on {} threw: {}", channel, e.what());
  } catch (...) {
    ++sub->bus->handler_errors_;
    spdlog::error("bus handler on {} threw a non-exception", channel);
  }
}

Subscription LcmBus::subscribe(std::string pattern, Handler handler) {
  try {
    std::regex check(pattern, std::regex::extended);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("bad channel pattern '" + pattern + "': " + e.what());
  }
  const std::uint64_t id = next_id_++;
  auto sub = std::make_unique<Sub>(Sub{this, std::move(handler)});
  sub->lcm_sub = lcm_subscribe(
      lcm_, pattern.c_str(),
      [](const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
        dispatch(rbuf, channel, user);
      },
      sub.get());
  if (sub->lcm_sub == nullptr) {
    throw std::invalid_argument("LCM refused the channel pattern '" + pattern + "'");
  }
  lcm_subscription_set_queue_capacity(sub->lcm_sub, kDefaultQueueCapacity);
  subs_.emplace(id, std::move(sub));
  return Subscription(this, id);
}

void LcmBus::unsubscribe(std::uint64_t id) {
  auto it = subs_.find(id);
  if (it == subs_.end()) return;
  it->second->dead = true;
  if (dispatching_ > 0) {
    dead_.push_back(id);
    return;
  }
  lcm_unsubscribe(lcm_, it->second->lcm_sub);
  subs_.erase(it);
}

void LcmBus::collect_dead() {
  if (dispatching_ > 0) return;
  for (std::uint64_t id : dead_) {
    auto it = subs_.find(id);
    if (it == subs_.end()) continue;
    lcm_unsubscribe(lcm_, it->second->lcm_sub);
    subs_.erase(it);
  }
  dead_.clear();
}

int LcmBus::drain(int limit) {
  int n = 0;
  ++dispatching_;
  while (n < limit && lcm_handle_timeout(lcm_, 0) > 0) ++n;
  --dispatching_;
  collect_dead();
  return n;
}

int LcmBus::handle(Duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int n = drain(INT_MAX);
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd pfd{lcm_get_fileno(lcm_), POLLIN, 0};
    if (poll(&pfd, 1, static_cast<int>(left.count())) <= 0) break;
    n += drain(INT_MAX);
  }
  return n;
}

void LcmBus::attach(RealtimeExecutor& executor) {
  watch_ = std::make_unique<Watch>(executor.io_context(), lcm_get_fileno(lcm_));
  struct Rearm {
    LcmBus* bus;
    void operator()(const boost::system::error_code& ec) const {
      if (ec) return;
      const int n = bus->drain(kDispatchBatch);
      if (!bus->watch_) return;
      if (n >= kDispatchBatch) {
        bus->watch_->more.expires_after(std::chrono::steady_clock::duration::zero());
        bus->watch_->more.async_wait(*this);
      } else {
        bus->watch_->sd.async_wait(boost::asio::posix::stream_descriptor::wait_read, *this);
      }
    }
  };
  watch_->sd.async_wait(boost::asio::posix::stream_descriptor::wait_read, Rearm{this});
}

}  // namespace aerie
