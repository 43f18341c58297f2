#include "console/table_view.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <cmath>

namespace aerie::console {

const std::vector<std::string>& table_columns() {
  static const std::vector<std::string> kColumns{"MAV",     "link",     "state",     "battery",
                                                 "RTK",     "corr age", "estimator", "waypoint",
                                                 "objects", "box"};
  return kColumns;
}

bool row_stale(const MavView& m) {
  return m.link != LinkState::kUp || !m.link_age_s || *m.link_age_s > kStaleAfterS;
}

std::vector<TableCell> row_cells(const MavView& m) {
  const bool has_status = !m.mission_state.empty();
  auto status_cell = [&](std::string text, bool fault) {
    if (!has_status) return TableCell{"-", CellState::kStale};
    return TableCell{std::move(text), fault ? CellState::kFault : CellState::kNormal};
  };
  std::vector<TableCell> cells;
  cells.push_back({std::to_string(m.id), CellState::kNormal});
  {
    std::string link(name_of(m.link));
    if (m.link_age_s) link += fmt::format(" {:.1f}s", *m.link_age_s);
    cells.push_back({link, m.link == LinkState::kLost ? CellState::kFault : CellState::kNormal});
  }
  cells.push_back(status_cell(m.mission_state + (m.autonomous_fallback ? " (alone)" : ""),
                              m.autonomous_fallback));
  cells.push_back(
      status_cell(fmt::format("{:.0f}% {:.1f}V", 100 * m.battery_remaining, m.battery_voltage),
                  m.battery_remaining < kLowBattery));
  cells.push_back(status_cell(fmt::format("{} ({})", m.rtk_fix, m.rtk_satellites), false));
  cells.push_back(status_cell(m.rtk_correction_age_s < 0
                                  ? std::string("never")
                                  : fmt::format("{:.1f}s", m.rtk_correction_age_s),
                              m.rtk_correction_age_s > kOldCorrectionsS));
  cells.push_back(status_cell(m.estimator_health, m.estimator_health != "OK"));
  cells.push_back(status_cell(fmt::format("{}/{}", m.waypoint_index, m.waypoint_count), false));
  cells.push_back(status_cell(fmt::format("{}/{}", m.objects_carried, m.objects_delivered), false));
  cells.push_back({m.semaphore_holder ? "holder" : "", CellState::kNormal});
  return cells;
}

Rgba cell_colour(const TableCell& cell, bool stale) {
  if (cell.state == CellState::kFault) return kFaultColour;
  if (stale || cell.state == CellState::kStale) return kStaleColour;
  return kTextColour;
}

std::vector<RowRect> draw_table(const FleetSnapshot& snapshot) {
  std::vector<RowRect> rows;
  const auto& columns = table_columns();
  constexpr ImGuiTableFlags kFlags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                     ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY;
  if (!ImGui::BeginTable("fleet", static_cast<int>(columns.size()), kFlags)) return rows;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const auto& c : columns) ImGui::TableSetupColumn(c.c_str());
  ImGui::TableHeadersRow();
  for (const MavView& m : snapshot.mavs) {
    ImGui::TableNextRow();
    const bool stale = row_stale(m);
    const std::vector<TableCell> cells = row_cells(m);
    RowRect rect{m.id, 0, 0, 0, 0};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      ImGui::TableSetColumnIndex(static_cast<int>(c));
      const ImVec2 at = ImGui::GetCursorScreenPos();
      if (c == 0) {
        rect.x0 = at.x;
        rect.y0 = at.y;
        // The MAV's own colour, as on the map.
        const float h = ImGui::GetTextLineHeight();
        ImGui::GetWindowDrawList()->AddRectFilled(at, {at.x + h * 0.6f, at.y + h},
                                                  packed(mav_colour(m.id)));
        ImGui::Dummy({h * 0.6f, h});
        ImGui::SameLine();
      }
      const Rgba col = cell_colour(cells[c], stale);
      ImGui::TextColored(ImVec4(col[0] / 255.f, col[1] / 255.f, col[2] / 255.f, 1.f), "%s",
                         cells[c].text.c_str());
      const ImVec2 max = ImGui::GetItemRectMax();
      rect.x1 = std::max(rect.x1, max.x);
      rect.y1 = std::max(rect.y1, max.y);
    }
    rows.push_back(rect);
  }
  ImGui::EndTable();
  return rows;
}

}  // namespace aerie::console
