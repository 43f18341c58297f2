#include "protocol/inprocess_bus.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <utility>

namespace aerie {

InProcessBus::InProcessBus(Executor& executor)
    : executor_(executor), alive_(std::make_shared<bool>(true)) {}

InProcessBus::~InProcessBus() { *alive_ = false; }

const std::vector<std::uint64_t>& InProcessBus::matching(std::string_view channel) {
  auto it = match_cache_.find(std::string(channel));
  if (it != match_cache_.end()) return it->second;
  std::vector<std::uint64_t> ids;
  const std::string ch(channel);
  for (const auto& [id, sub] : subs_) {
    if (std::regex_match(ch, sub.pattern)) ids.push_back(id);
  }
  return match_cache_.emplace(ch, std::move(ids)).first->second;
}

bool InProcessBus::publish(std::string_view channel, std::span<const std::uint8_t> data) {
  ++published_;
  const auto& ids = matching(channel);
  if (ids.empty()) return true;
  auto bytes = std::make_shared<const std::vector<std::uint8_t>>(data.begin(), data.end());
  auto ch = std::make_shared<const std::string>(channel);
  for (std::uint64_t id : ids) {
    executor_.post([this, alive = alive_, id, bytes, ch] {
      if (!*alive) return;
      auto it = subs_.find(id);
      if (it == subs_.end()) return;  // unsubscribed after publishing
      const std::shared_ptr<Handler> handler = it->second.handler;
      ++delivered_;
      try {
        (*handler)(BusMessage{*ch, std::span<const std::uint8_t>(*bytes)});
      } catch (const std::exception& e) {
        spdlog::error("bus handler on {} threw: {}", *ch, e.what());
      } catch (...) {
        spdlog::error("bus handler on {} threw a non-exception", *ch);
      }
    });
  }
  return true;
}

Subscription InProcessBus::subscribe(std::string pattern, Handler handler) {
  std::regex re;
  try {
    re = std::regex(pattern, std::regex::extended);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("bad channel pattern '" + pattern + "': " + e.what());
  }
  const std::uint64_t id = next_id_++;
  subs_.emplace(id, Sub{std::move(re), std::make_shared<Handler>(std::move(handler))});
  match_cache_.clear();
  return Subscription(this, id);
}

void InProcessBus::unsubscribe(std::uint64_t id) {
  subs_.erase(id);
  match_cache_.clear();
}

}  // namespace aerie
