// A view of another bus through a lossy radio, for fault injection in lockstep runs: what is
// published goes to the inner bus unchanged; each delivery to a handler subscribed through this
// view is dropped with probability loss() (0 until set_loss), drawn from its own seeded
// std::mt19937_64, so a lockstep run stays deterministic. Channels starting with `exempt_prefix`
// (the simulator's own channels: wires, not radio) are never dropped.
//
// With loss 0 no random number is drawn: a run with the view and no loss is the run without it.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "protocol/bus.hpp"

namespace aerie::sil {

class LossyBus final : public Bus {
 public:
  // @pre `inner` outlives the view and every subscription made through it.
  LossyBus(Bus& inner, std::uint64_t seed, std::string exempt_prefix);

  bool publish(std::string_view channel, std::span<const std::uint8_t> data) override;
  // The subscription belongs to the inner bus (destroying it unsubscribes there).
  [[nodiscard]] Subscription subscribe(std::string pattern, Handler handler) override;

  // @pre 0 <= p <= 1.
  void set_loss(double p) { loss_ = p; }
  double loss() const { return loss_; }
  // One draw against the loss: true when this delivery (or datagram) is lost.
  bool lose();
  std::uint64_t dropped() const { return dropped_; }

 protected:
  // Never called: subscriptions are the inner bus's.
  void unsubscribe(std::uint64_t id) override { (void)id; }

 private:
  Bus& inner_;
  std::mt19937_64 rng_;
  std::string exempt_prefix_;
  double loss_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace aerie::sil
