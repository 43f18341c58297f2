// The event log: the console's events (link changes, mission states, estimator changes, faults
// and fallbacks the fleet model logs, missions and objects heard, the ground station heard or
// lost, commands sent and answered), newest first, filtered by text (MAV id or words) and level.
#pragma once

#include <string>
#include <vector>

#include "groundstation/event_log.hpp"

namespace aerie::console {

struct EventFilter {
  std::string text;  // every word must appear in the event's text or equal its MAV id; "" any
  EventLevel min_level = EventLevel::kInfo;
};

// Whether `event` passes `filter`.
bool event_shown(const Event& event, const EventFilter& filter);

// The events of `events` (oldest first) that pass `filter`, newest first, at most `limit`.
std::vector<const Event*> shown_events(const std::vector<Event>& events, const EventFilter& filter,
                                       std::size_t limit);

// Draws the filter fields and the events into the current ImGui window; edits `filter`.
void draw_events(const std::vector<Event>& events, EventFilter& filter, Time now);

}  // namespace aerie::console
