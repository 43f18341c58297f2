// A bus inside one process. publish() copies the bytes once and posts one delivery per matching
// subscriber on the executor, so handlers never run inside publish() and the delivery order is
// the publishing order: deterministic on the lockstep executor.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <unordered_map>
#include <vector>

#include "protocol/bus.hpp"
#include "protocol/executor.hpp"

namespace aerie {

class InProcessBus final : public Bus {
 public:
  // @pre `executor` outlives the bus.
  explicit InProcessBus(Executor& executor);
  ~InProcessBus() override;

  bool publish(std::string_view channel, std::span<const std::uint8_t> data) override;
  [[nodiscard]] Subscription subscribe(std::string pattern, Handler handler) override;

  std::uint64_t published() const { return published_; }
  std::uint64_t delivered() const { return delivered_; }

 protected:
  void unsubscribe(std::uint64_t id) override;

 private:
  struct Sub {
    std::regex pattern;
    std::shared_ptr<Handler> handler;
  };
  const std::vector<std::uint64_t>& matching(std::string_view channel);

  Executor& executor_;
  std::uint64_t next_id_ = 1;
  std::map<std::uint64_t, Sub> subs_;  // ordered by id: delivery order is subscription order
  std::unordered_map<std::string, std::vector<std::uint64_t>> match_cache_;
  std::shared_ptr<bool> alive_;  // deliveries posted after destruction do nothing
  std::uint64_t published_ = 0;
  std::uint64_t delivered_ = 0;
};

}  // namespace aerie
