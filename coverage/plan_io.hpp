// A plan written out for people and tools: plan.json (figures under stable keys), plan.geojson
// (regions and paths in WGS84, for GDAL/QGIS), plan.svg (a picture for the operator) and one
// QGroundControl .plan file per MAV. Files are written to a temporary name and renamed, so a
// crash never leaves a half-written file.
#pragma once

#include <filesystem>
#include <string>

#include "coverage/arena.hpp"
#include "coverage/planner.hpp"

namespace aerie::coverage {

struct PlanFigures {
  double coverage_ratio = 0;  // measured, see coverage_check.hpp
  double check_ms = 0;        // [ms] time of the coverage measurement
};

std::string plan_json(const Plan& plan, const PlanFigures& figures, const PlanParams& params);
std::string plan_geojson(const Plan& plan, const Arena& arena);
std::string plan_svg(const Plan& plan, const Arena& arena);
std::string qgc_plan(const AgentPlan& agent, const Arena& arena, const PlanParams& params);

// Writes every file into `dir` (created if missing). @throws std::runtime_error naming the file
// that cannot be written.
void write_plan(const std::filesystem::path& dir, const Plan& plan, const PlanFigures& figures,
                const Arena& arena, const PlanParams& params);

}  // namespace aerie::coverage
