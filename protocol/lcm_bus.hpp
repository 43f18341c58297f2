// The bus on a real LCM instance: UDP multicast between processes and hosts by default, or any
// LCM URL (file://, memq://, udpm://...). Messages are dispatched on the thread that calls
// handle() or, after attach(), by the real-time executor when LCM's file descriptor is readable.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "protocol/bus.hpp"
#include "protocol/constants.hpp"
#include "protocol/time.hpp"

struct _lcm_t;
struct _lcm_subscription_t;

namespace aerie {

class RealtimeExecutor;

class LcmBus final : public Bus {
 public:
  static constexpr const char* kDefaultUrl = kDefaultBusUrl;
  // Messages a subscription buffers before LCM drops the oldest (LCM's default of 30 loses bursts).
  static constexpr int kDefaultQueueCapacity = 10000;

  // Kernel receive buffer asked for on udpm URLs that do not set recv_buf_size themselves: the
  // default (~200 kB) overflows on bursts of a few hundred messages. The kernel caps it at
  // net.core.rmem_max.
  static constexpr int kDefaultRecvBufBytes = 4 * 1024 * 1024;

  // Messages dispatched per wake-up of an attached executor; more waiting are dispatched after the
  // executor's other ready work (timers, sockets, signals). Without the bound, a process that
  // receives faster than it handles would dispatch forever and starve all of that: no timer, no
  // TCP connection, no SIGTERM handled.
  static constexpr int kDispatchBatch = 64;

  // @throws std::runtime_error naming the URL when LCM cannot open it (bad URL; for udpm, no
  //         multicast route: see the README).
  explicit LcmBus(const std::string& url = kDefaultUrl);
  ~LcmBus() override;
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;

  bool publish(std::string_view channel, std::span<const std::uint8_t> data) override;
  [[nodiscard]] Subscription subscribe(std::string pattern, Handler handler) override;

  // Dispatches every message that arrives within `timeout` (at least the ones already waiting).
  // Returns the number dispatched. For tools and tests that have no executor.
  int handle(Duration timeout);

  // Dispatches messages on `executor` whenever they arrive, at most kDispatchBatch in one
  // reaction. @pre executor outlives the bus.
  void attach(RealtimeExecutor& executor);

  const std::string& url() const { return url_; }
  std::uint64_t handler_errors() const { return handler_errors_; }

 protected:
  void unsubscribe(std::uint64_t id) override;

 private:
  struct Sub;
  struct Watch;
  static void dispatch(const void* rbuf, const char* channel, void* user);
  int drain(int limit);  // handles up to `limit` messages readable now, without blocking
  void collect_dead();

  std::string url_;
  _lcm_t* lcm_ = nullptr;
  std::uint64_t next_id_ = 1;
  std::map<std::uint64_t, std::unique_ptr<Sub>> subs_;
  std::vector<std::uint64_t> dead_;  // unsubscribed during dispatch, removed after it
  int dispatching_ = 0;
  std::uint64_t handler_errors_ = 0;
  std::unique_ptr<Watch> watch_;
};

}  // namespace aerie
