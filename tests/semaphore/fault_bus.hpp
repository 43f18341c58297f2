// Test helper: a Bus decorator that loses, delays and duplicates messages, per subscriber and
// per message, with a seeded RNG and the executor's timers (so it is deterministic in lockstep).
// It wraps a real bus (InProcessBus in the tests); nothing about the bytes changes.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "protocol/bus.hpp"
#include "protocol/executor.hpp"

namespace aerie::testing {

struct Faults {
  double loss = 0.0;       // probability a delivery is lost
  double duplicate = 0.0;  // probability a delivery happens twice
  Duration max_delay{};    // each delivery is delayed uniformly in [0, max_delay]
};

class FaultBus final : public Bus {
 public:
  // @pre inner and executor outlive the decorator.
  FaultBus(Bus& inner, Executor& executor, Faults faults, std::uint64_t seed)
      : inner_(inner), executor_(executor), faults_(faults), rng_(seed) {}

  bool publish(std::string_view channel, std::span<const std::uint8_t> data) override {
    return inner_.publish(channel, data);
  }

  [[nodiscard]] Subscription subscribe(std::string pattern, Handler handler) override {
    const std::uint64_t id = next_id_++;
    auto h = std::make_shared<Handler>(std::move(handler));
    handlers_[id] = h;
    inner_subs_[id] = inner_.subscribe(
        std::move(pattern), [this, id](const BusMessage& m) { deliver_with_faults(id, m); });
    return Subscription(this, id);
  }

  void set_faults(Faults f) { faults_ = f; }
  // While cut, every delivery is lost (a link outage).
  void set_cut(bool cut) { cut_ = cut; }

  std::uint64_t lost() const { return lost_; }
  std::uint64_t duplicated() const { return duplicated_; }
  std::uint64_t delivered() const { return delivered_; }

 protected:
  void unsubscribe(std::uint64_t id) override {
    inner_subs_.erase(id);
    handlers_.erase(id);
  }

 private:
  void deliver_with_faults(std::uint64_t id, const BusMessage& m) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (cut_ || u(rng_) < faults_.loss) {
      ++lost_;
      return;
    }
    const int copies = u(rng_) < faults_.duplicate ? 2 : 1;
    if (copies == 2) ++duplicated_;
    auto bytes = std::make_shared<const std::vector<std::uint8_t>>(m.data.begin(), m.data.end());
    auto channel = std::make_shared<const std::string>(m.channel);
    for (int c = 0; c < copies; ++c) {
      const auto delay =
          Duration(std::uniform_int_distribution<std::int64_t>(0, faults_.max_delay.count())(rng_));
      const std::uint64_t timer = next_timer_++;
      timers_[timer] = executor_.after(delay, [this, id, timer, bytes, channel] {
        auto it = handlers_.find(id);
        if (it != handlers_.end()) {
          ++delivered_;
          const std::shared_ptr<Handler> h = it->second;
          (*h)(BusMessage{*channel, std::span<const std::uint8_t>(*bytes)});
        }
        timers_.erase(timer);
      });
    }
  }

  Bus& inner_;
  Executor& executor_;
  Faults faults_;
  std::mt19937_64 rng_;
  bool cut_ = false;
  std::uint64_t next_id_ = 1;
  std::uint64_t next_timer_ = 1;
  std::map<std::uint64_t, std::shared_ptr<Handler>> handlers_;
  std::map<std::uint64_t, Subscription> inner_subs_;
  std::map<std::uint64_t, TimerHandle> timers_;
  std::uint64_t lost_ = 0;
  std::uint64_t duplicated_ = 0;
  std::uint64_t delivered_ = 0;
};

}  // namespace aerie::testing
