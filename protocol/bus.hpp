// Publish/subscribe of LCM-encoded messages. Two implementations: LcmBus (real LCM, any URL,
// across processes and hosts) and InProcessBus (one process, delivery through the executor, for
// lockstep runs). The bytes on both are the same LCM encoding.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

namespace aerie {

class Bus;

// A received message. The views are valid only during the handler call.
struct BusMessage {
  std::string_view channel;
  std::span<const std::uint8_t> data;
};

// Owns one subscription; destroying or resetting it unsubscribes. Move-only.
// @pre the bus outlives the handle.
class Subscription {
 public:
  Subscription() = default;
  Subscription(Bus* bus, std::uint64_t id) : bus_(bus), id_(id) {}
  Subscription(Subscription&& other) noexcept : bus_(other.bus_), id_(other.id_) {
    other.bus_ = nullptr;
  }
  Subscription& operator=(Subscription&& other) noexcept;
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;
  ~Subscription() { reset(); }

  void reset();
  bool active() const { return bus_ != nullptr; }

 private:
  Bus* bus_ = nullptr;
  std::uint64_t id_ = 0;
};

class Bus {
 public:
  using Handler = std::function<void(const BusMessage&)>;

  virtual ~Bus() = default;

  // Sends `data` on `channel` to every subscriber whose pattern matches, this process included.
  // Returns false when the transport refused the message (too large, no route); the bus logs why.
  virtual bool publish(std::string_view channel, std::span<const std::uint8_t> data) = 0;

  // Calls `handler` for every message on a channel that `pattern` matches as a whole (a
  // POSIX extended regular expression, as LCM uses: "AERIE_ODOM_.*"). Handlers run on the bus's
  // executor thread, one at a time. A handler must not throw; if it does, the exception is
  // logged and the message counts as dropped.
  // @throws std::invalid_argument when `pattern` is not a valid regular expression.
  [[nodiscard]] virtual Subscription subscribe(std::string pattern, Handler handler) = 0;

 protected:
  friend class Subscription;
  virtual void unsubscribe(std::uint64_t id) = 0;
};

inline Subscription& Subscription::operator=(Subscription&& other) noexcept {
  if (this != &other) {
    reset();
    bus_ = other.bus_;
    id_ = other.id_;
    other.bus_ = nullptr;
  }
  return *this;
}

inline void Subscription::reset() {
  if (bus_ != nullptr) {
    bus_->unsubscribe(id_);
    bus_ = nullptr;
  }
}

}  // namespace aerie
