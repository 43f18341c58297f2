#include "web/arena_setup.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace aerie::web {

namespace {

using nlohmann::json;

// The number at `key` of `body`, when there is one.
std::optional<double> number(const json& body, const char* key) {
  const auto it = body.find(key);
  if (it == body.end()) return std::nullopt;
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    throw std::invalid_argument(std::string("\"") + key + "\" must be a finite number");
  return it->get<double>();
}

}  // namespace

coverage::Arena parse_arena_body(const std::string& body, const std::string& source) {
  const json j = json::parse(body, nullptr, false);
  coverage::Arena arena = j.is_object() && j.value("type", json()) == "FeatureCollection"
                              ? coverage::parse_arena_geojson(body, source)
                              : coverage::parse_arena_yaml(body, source);
  try {
    coverage::check_arena(arena);
  } catch (const coverage::PlanError& e) {
    throw coverage::PlanError(source + ": " + e.what());
  }
  return arena;
}

PlanRequest parse_plan_request(const json& body, const coverage::Arena& arena,
                               const FleetConfig& fleet) {
  if (!body.is_object()) throw std::invalid_argument("the body must be a JSON object");
  static const char* const kKeys[] = {"mavs",    "altitudes", "altitude_m", "altitude_step_m",
                                      "fov_deg", "overlap",   "aspect"};
  for (const auto& item : body.items()) {
    const std::string& key = item.key();
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known)
      throw std::invalid_argument(
          "unknown key \"" + key +
          "\" (mavs, altitudes, altitude_m, altitude_step_m, fov_deg, overlap, aspect)");
  }
  PlanRequest out;
  out.params = fleet.params;
  if (const auto v = number(body, "fov_deg")) out.params.fov_deg = *v;
  if (const auto v = number(body, "overlap")) out.params.overlap = *v;
  if (const auto v = number(body, "aspect")) out.params.aspect = *v;
  const auto altitude = number(body, "altitude_m");
  const auto step = number(body, "altitude_step_m");
  if (altitude) out.params.altitude_m = *altitude;
  if (step) out.params.altitude_step_m = *step;

  const int fleet_size = static_cast<int>(fleet.agents.size());
  int mavs = fleet_size;
  if (const auto it = body.find("mavs"); it != body.end()) {
    if (!it->is_number_integer() || *it < 1 || *it > fleet_size)
      throw std::invalid_argument("\"mavs\" must be a whole number in 1.." +
                                  std::to_string(fleet_size) + " (the MAVs of the fleet file)");
    mavs = it->get<int>();
  }
  try {
    coverage::check_params(out.params, mavs);
  } catch (const coverage::PlanError& e) {
    throw std::invalid_argument(e.what());
  }

  FleetConfig chosen = fleet;
  chosen.params = out.params;
  chosen.agents.resize(static_cast<std::size_t>(mavs));
  if (altitude || step)
    for (FleetAgent& a : chosen.agents) a.altitude_m.reset();
  out.agents = agent_specs(chosen, arena);

  if (const auto it = body.find("altitudes"); it != body.end()) {
    if (!it->is_array() || (it->size() != 1 && it->size() != static_cast<std::size_t>(mavs)))
      throw std::invalid_argument("\"altitudes\" must be a list of one altitude or one per MAV (" +
                                  std::to_string(mavs) + ")");
    for (std::size_t i = 0; i < out.agents.size(); ++i) {
      const json& v = (*it)[it->size() == 1 ? 0 : i];
      if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>()))
        throw std::invalid_argument("\"altitudes\" holds positive finite numbers [m]");
      out.agents[i].altitude_m = v.get<double>();
    }
  }
  return out;
}

json plan_request_defaults(const FleetConfig& fleet, const coverage::Arena& arena) {
  json ids = json::array();
  json altitudes = json::array();
  for (const coverage::AgentSpec& s : agent_specs(fleet, arena)) {
    ids.push_back(s.id);
    altitudes.push_back(s.altitude_m);
  }
  return {{"mavs", fleet.agents.size()},       {"fleet_ids", std::move(ids)},
          {"altitudes", std::move(altitudes)}, {"fov_deg", fleet.params.fov_deg},
          {"overlap", fleet.params.overlap},   {"aspect", fleet.params.aspect}};
}

}  // namespace aerie::web
