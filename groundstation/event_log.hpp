// The ground station's bounded event log: every decision of the mission manager and every state
// change, loss, fault and refused message the fleet view notices. Also echoed to spdlog.
// Single-threaded (the executor's thread); UIs read the copy inside a FleetView snapshot.
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>

#include "protocol/enum_names.hpp"
#include "protocol/time.hpp"

namespace aerie {

AERIE_ENUM(EventLevel, std::uint8_t, kInfo, kWarning, kError);

struct Event {
  std::uint64_t seq = 0;  // 1, 2, 3, ... over the log's life
  Time at;                // executor clock
  EventLevel level = EventLevel::kInfo;
  int agent = 0;  // agent id it concerns; 0 = the fleet or the ground station
  std::string text;
};

class EventLog {
 public:
  explicit EventLog(std::size_t capacity = 1000) : capacity_(capacity) {}

  void add(Time at, EventLevel level, int agent, std::string text) {
    switch (level) {
      case EventLevel::kInfo:
        spdlog::info("event: {}", text);
        break;
      case EventLevel::kWarning:
        spdlog::warn("event: {}", text);
        break;
      case EventLevel::kError:
        spdlog::error("event: {}", text);
        break;
    }
    events_.push_back(Event{++total_, at, level, agent, std::move(text)});
    if (on_event) on_event(events_.back());
    while (events_.size() > capacity_) events_.pop_front();
  }

  // Called with every event as it is added (e.g. to record it); must not add events.
  std::function<void(const Event&)> on_event;

  // The newest `capacity` events, oldest first.
  const std::deque<Event>& events() const { return events_; }
  std::uint64_t total() const { return total_; }  // events ever added (some may be gone)

 private:
  std::size_t capacity_;
  std::deque<Event> events_;
  std::uint64_t total_ = 0;
};

}  // namespace aerie
