#include "console/events_view.hpp"

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <sstream>

#include "console/palette.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::console {

bool event_shown(const Event& e, const EventFilter& f) {
  if (static_cast<int>(e.level) < static_cast<int>(f.min_level)) return false;
  std::istringstream words(f.text);
  std::string w;
  while (words >> w) {
    if (w == std::to_string(e.agent)) continue;
    if (e.text.find(w) == std::string::npos) return false;
  }
  return true;
}

std::vector<const Event*> shown_events(const std::vector<Event>& events, const EventFilter& f,
                                       std::size_t limit) {
  std::vector<const Event*> out;
  for (auto it = events.rbegin(); it != events.rend() && out.size() < limit; ++it)
    if (event_shown(*it, f)) out.push_back(&*it);
  return out;
}

void draw_events(const std::vector<Event>& events, EventFilter& filter, Time now) {
  ImGui::SetNextItemWidth(220);
  ImGui::InputTextWithHint("##filter", "filter: words or MAV id", &filter.text);
  ImGui::SameLine();
  int level = static_cast<int>(filter.min_level);
  ImGui::SetNextItemWidth(120);
  if (ImGui::Combo("level", &level, "info\0warning\0error\0"))
    filter.min_level = static_cast<EventLevel>(level);
  ImGui::BeginChild("events");
  for (const Event* e : shown_events(events, filter, events.size())) {
    const Rgba c = e->level == EventLevel::kError     ? kFaultColour
                   : e->level == EventLevel::kWarning ? Rgba{255, 190, 60, 255}
                                                      : kTextColour;
    const std::string line = fmt::format("#{:<4} {:6.1f}s ago {:7} {}", e->seq,
                                         to_seconds(now - e->at), name_of(e->level), e->text);
    ImGui::TextColored({c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f}, "%s", line.c_str());
  }
  ImGui::EndChild();
}

}  // namespace aerie::console
