#include "console/console_frame.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include "console/palette.hpp"
#include "console/rtk_view.hpp"

namespace aerie::console {

nlohmann::json layout_json(const FrameLayout& l) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RowRect& r : l.table_rows)
    rows.push_back({{"id", r.id}, {"x0", r.x0}, {"y0", r.y0}, {"x1", r.x1}, {"y1", r.y1}});
  nlohmann::json mavs = nlohmann::json::array();
  for (const MavMark& m : l.map_mavs) mavs.push_back({{"id", m.id}, {"x", m.x}, {"y", m.y}});
  const auto rect = [](const PixelRect& r) {
    return nlohmann::json{{"x0", r.x0}, {"y0", r.y0}, {"x1", r.x1}, {"y1", r.y1}};
  };
  nlohmann::json map = rect(l.map);
  if (const auto& t = l.map_transform) {
    map["pixels_per_metre"] = t->pixels_per_metre();
    map["world_centre"] = {t->world_centre().x(), t->world_centre().y()};
    map["pixel_centre"] = {t->pixel_centre().x(), t->pixel_centre().y()};
  }
  return {{"width", l.width},
          {"height", l.height},
          {"table_rows", rows},
          {"map_mavs", mavs},
          {"map", map},
          {"setup_window", l.setup_window ? rect(*l.setup_window) : nlohmann::json(nullptr)},
          {"setup_on_map", l.setup_on_map}};
}

ConsoleFrame::ConsoleFrame(ConsoleModel& model, MissionControls* controls, SetupPanel* setup)
    : model_(model), controls_(controls), setup_(setup) {}

namespace {

constexpr ImGuiWindowFlags kFixed =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;

bool window(const char* name, float x, float y, float w, float h) {
  ImGui::SetNextWindowPos({x, y}, ImGuiCond_Always);
  ImGui::SetNextWindowSize({w, h}, ImGuiCond_Always);
  return ImGui::Begin(name, nullptr, kFixed);
}

}  // namespace

FrameLayout ConsoleFrame::draw() {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  FrameLayout layout;
  layout.width = size.x;
  layout.height = size.y;
  const auto snap = model_.fleet();
  const float status_h = ImGui::GetFrameHeight() + 8;
  const float w = size.x, h = size.y - status_h;
  const float left = std::floor(w * 0.42f), top = std::floor(h * 0.64f);

  ImGui::SetNextWindowPos({0, 0}, ImGuiCond_Always);
  ImGui::SetNextWindowSize({w, status_h}, ImGuiCond_Always);
  ImGui::Begin("status", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar);
  {
    const FleetTotals& t = snap->totals;
    const auto gs = model_.ground_station_age_s();
    const std::string gs_text =
        gs ? fmt::format("ground station heard {:.1f}s ago", *gs) : "ground station not heard";
    ImGui::Text(
        "aerie-console  %d MAVs: %d up, %d lost, %d never heard; waypoints %d/%d; "
        "objects carried %d, delivered %d; box %s;",
        t.mavs, t.up, t.lost, t.never_heard, t.waypoints_done, t.waypoints_total, t.objects_carried,
        t.objects_delivered,
        snap->semaphore_holder ? std::to_string(*snap->semaphore_holder).c_str() : "free");
    ImGui::SameLine();
    const Rgba c = gs && *gs <= kStaleAfterS ? kOkColour : kFaultColour;
    ImGui::TextColored({c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f}, "%s", gs_text.c_str());
  }
  ImGui::End();

  if (window("Map", 0, status_h, left, top)) {
    const auto overlay = setup_ != nullptr ? setup_->overlay() : std::nullopt;
    const MapDrawn drawn = draw_map(model_, *snap, overlay ? &*overlay : nullptr);
    if (overlay) setup_->edit_on_map(drawn);
    layout.map_mavs = drawn.mavs;
    layout.map = {drawn.x0, drawn.y0, drawn.x1, drawn.y1};
    layout.map_transform = drawn.transform;
    layout.setup_on_map = overlay.has_value();
  }
  ImGui::End();
  const bool below = controls_ != nullptr || setup_ != nullptr;
  const float table_h = below ? std::floor(top * 0.55f) : top;
  if (window("Fleet", left, status_h, w - left, table_h)) layout.table_rows = draw_table(*snap);
  ImGui::End();
  // Mission control and the set-up side by side under the table (either alone takes it all).
  const float below_y = status_h + table_h, below_h = top - table_h;
  const float split = controls_ != nullptr && setup_ != nullptr
                          ? std::floor(left + (w - left) * 0.5f)
                      : controls_ != nullptr ? w
                                             : left;
  if (controls_ != nullptr) {
    if (window("Mission control", left, below_y, split - left, below_h))
      draw_controls(*controls_, *snap);
    ImGui::End();
  }
  if (setup_ != nullptr) {
    if (window("Arena set-up", split, below_y, w - split, below_h)) setup_->draw();
    layout.setup_window = PixelRect{split, below_y, w, below_y + below_h};
    ImGui::End();
  }
  if (window("RTK", 0, status_h + top, left, h - top)) draw_rtk(*snap, model_.rtk_health_age_s());
  ImGui::End();
  if (window("Events", left, status_h + top, w - left, h - top))
    draw_events(snap->events, filter_, model_.executor().now());
  ImGui::End();
  return layout;
}

}  // namespace aerie::console
