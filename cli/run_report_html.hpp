// report.html of a run folder: one self-contained page (inline CSS and SVG, no script, nothing
// fetched) drawn from the run's flight log (cli/run_report.hpp) and its summary.json: a map of
// the arena with each MAV's region, planned path and flown trajectory, the pickups, deliveries
// (in the box, in the dropping zone, outside), collisions and crashes where they happened;
// per MAV altitude and mission state over time; RTK fix type and correction age over time; the
// separation of the closest pair over time; a table per MAV.
//
// Each figure is an <svg class="figure" data-figure="NAME"> (map, altitude, states, rtk-fix,
// rtk-age, separation); the map's trajectories are <polyline data-mav="ID">.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_report.hpp"

namespace aerie::cli {

// The page. `summary` is the run's summary.json (its headline figures are shown when present;
// an empty object shows none).
std::string run_report_html(const RunReport& report, const nlohmann::json& summary);

// Reads `folder`/flight.db, writes `folder`/report.html atomically and returns the report (for
// the summary table). @throws std::runtime_error naming the file (as read_run_report, or a
// write error; report.html is then unchanged).
RunReport write_run_report(const std::filesystem::path& folder, const nlohmann::json& summary);

}  // namespace aerie::cli
