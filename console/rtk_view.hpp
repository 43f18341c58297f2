// The RTK panel: the ground station's correction relay as its health messages describe it (the
// source: URL, state, rates, age of the newest frame, CRC errors, skipped bytes, reconnects, last
// error; each output link: rates, age, totals, send failures), and per MAV its fix, satellites
// and correction age.
#pragma once

#include <optional>

#include "groundstation/fleet_view.hpp"

namespace aerie::console {

// Draws the panel into the current ImGui window. `health_age_s`: since the newest relay health
// was received (unset: none yet; then the snapshot's relay health is not shown).
void draw_rtk(const FleetSnapshot& snapshot, std::optional<double> health_age_s);

}  // namespace aerie::console
