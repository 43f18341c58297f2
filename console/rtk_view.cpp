#include "console/rtk_view.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include "console/palette.hpp"
#include "console/table_view.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::console {

namespace {

std::string age_text(const std::optional<Duration>& age) {
  return age ? fmt::format("{:.1f}s", to_seconds(*age)) : std::string("never");
}

ImVec4 colour(const Rgba& c) { return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f}; }

void row(const char* what, const std::string& value, const Rgba& c = kTextColour) {
  ImGui::TableNextRow();
  ImGui::TableSetColumnIndex(0);
  ImGui::TextUnformatted(what);
  ImGui::TableSetColumnIndex(1);
  ImGui::TextColored(colour(c), "%s", value.c_str());
}

void link_row(const char* name, const RtcmLinkHealth& l) {
  if (!l.enabled) {
    row(name, "off", kStaleColour);
    return;
  }
  row(name,
      fmt::format("{:.0f} B/s, {:.1f} frames/s, newest {}, {} frames, {} failures", l.bytes_per_s,
                  l.frames_per_s, age_text(l.last_frame_age), l.frames, l.send_failures),
      l.send_failures > 0 ? kFaultColour : kTextColour);
}

}  // namespace

void draw_rtk(const FleetSnapshot& snapshot, std::optional<double> health_age_s) {
  constexpr ImGuiTableFlags kFlags = ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg;
  if (!health_age_s || !snapshot.rtk) {
    ImGui::TextColored(colour(kStaleColour), "no relay health heard (AERIE_RTCM_HEALTH)");
  } else if (ImGui::BeginTable("relay", 2, kFlags)) {
    const RtcmSourceHealth& s = snapshot.rtk->source;
    const bool stale = *health_age_s > kStaleAfterS;
    row("source", s.url, stale ? kStaleColour : kTextColour);
    row("state", std::string(name_of(s.state)),
        s.state == RtcmSourceState::kConnected ? kOkColour : kFaultColour);
    row("input", fmt::format("{:.0f} B/s, {:.1f} frames/s, newest {}", s.bytes_per_s,
                             s.frames_per_s, age_text(s.last_frame_age)));
    row("totals",
        fmt::format("{} frames, {} bytes, {} CRC errors, {} skipped, {} reconnects", s.frames,
                    s.bytes, s.crc_errors, s.skipped_bytes, s.reconnects),
        s.crc_errors > 0 ? kFaultColour : kTextColour);
    if (!s.last_error.empty()) row("last error", s.last_error, kFaultColour);
    link_row("LCM link", snapshot.rtk->lcm);
    link_row("UDP link", snapshot.rtk->udp);
    row("health age", fmt::format("{:.1f}s", *health_age_s), stale ? kFaultColour : kTextColour);
    ImGui::EndTable();
  }
  ImGui::Separator();
  if (ImGui::BeginTable("rtk per mav", 4, kFlags | ImGuiTableFlags_Borders)) {
    ImGui::TableSetupColumn("MAV");
    ImGui::TableSetupColumn("fix");
    ImGui::TableSetupColumn("satellites");
    ImGui::TableSetupColumn("corrections");
    ImGui::TableHeadersRow();
    for (const MavView& m : snapshot.mavs) {
      const std::vector<TableCell> cells = row_cells(m);
      const bool stale = row_stale(m);
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::Text("%d", m.id);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextColored(colour(cell_colour({m.rtk_fix.empty() ? "-" : m.rtk_fix}, stale)), "%s",
                         m.rtk_fix.empty() ? "-" : m.rtk_fix.c_str());
      ImGui::TableSetColumnIndex(2);
      ImGui::TextColored(colour(cell_colour({}, stale)), "%d", m.rtk_satellites);
      ImGui::TableSetColumnIndex(3);
      ImGui::TextColored(colour(cell_colour(cells[5], stale)), "%s", cells[5].text.c_str());
    }
    ImGui::EndTable();
  }
}

}  // namespace aerie::console
