// One frame of the console: the map, the fleet table, mission control, the RTK panel and the
// event log, laid out as fixed windows over the whole display (map left, table and controls
// right, RTK and events below), and a status line (the fleet's totals, the ground station's
// heartbeat). The same frame is drawn in a window and offscreen.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "console/console_model.hpp"
#include "console/controls.hpp"
#include "console/events_view.hpp"
#include "console/map_view.hpp"
#include "console/table_view.hpp"

namespace aerie::console {

// Where the frame drew what, in pixels of the frame (origin top left): the fleet table's rows
// and the MAVs on the map. Written beside a snapshot (`--layout`) for scripts and tests, as the
// web page's data-mavs.
struct FrameLayout {
  float width = 0, height = 0;
  std::vector<RowRect> table_rows;
  std::vector<MavMark> map_mavs;
};

// {"width", "height", "table_rows": [{"id", "x0", "y0", "x1", "y1"}], "map_mavs": [{"id", "x",
// "y"}]}.
nlohmann::json layout_json(const FrameLayout& layout);

class ConsoleFrame {
 public:
  // `controls` may be null (no mission control window). @pre model and controls outlive it.
  ConsoleFrame(ConsoleModel& model, MissionControls* controls);

  // Draws the frame with ImGui (between ImGui::NewFrame() and ImGui::Render()) over a display
  // of io.DisplaySize.
  FrameLayout draw();

 private:
  ConsoleModel& model_;
  MissionControls* controls_;
  EventFilter filter_;
};

}  // namespace aerie::console
