#include "sil/lossy_bus.hpp"

#include <utility>

namespace aerie::sil {

LossyBus::LossyBus(Bus& inner, std::uint64_t seed, std::string exempt_prefix)
    : inner_(inner), rng_(seed), exempt_prefix_(std::move(exempt_prefix)) {}

bool LossyBus::publish(std::string_view channel, std::span<const std::uint8_t> data) {
  return inner_.publish(channel, data);
}

Subscription LossyBus::subscribe(std::string pattern, Handler handler) {
  return inner_.subscribe(std::move(pattern), [this, h = std::move(handler)](const BusMessage& m) {
    if (!m.channel.starts_with(exempt_prefix_) && lose()) return;
    h(m);
  });
}

bool LossyBus::lose() {
  if (loss_ <= 0) return false;
  const bool lost = std::uniform_real_distribution<double>(0, 1)(rng_) < loss_;
  if (lost) ++dropped_;
  return lost;
}

}  // namespace aerie::sil
