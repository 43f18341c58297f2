#include "coverage/plan_io.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "protocol/atomic_file.hpp"

namespace aerie::coverage {
namespace {

using nlohmann::json;

json lonlat(const LocalFrame& f, const Point& p, std::optional<double> h = std::nullopt) {
  const Geodetic g = f.to_geodetic(Eigen::Vector3d(p.x(), p.y(), h.value_or(0)));
  json c = json::array({g.longitude_deg, g.latitude_deg});
  if (h) c.push_back(*h);
  return c;
}

json ring_json(const LocalFrame& f, const Ring& r) {
  json ring = json::array();
  for (const Point& p : r) ring.push_back(lonlat(f, p));
  ring.push_back(lonlat(f, r.front()));
  return ring;
}

}  // namespace

std::string plan_json(const Plan& plan, const PlanFigures& figures, const PlanParams& params) {
  json agents = json::array();
  for (const AgentPlan& a : plan.agents) {
    agents.push_back({{"id", a.id},
                      {"area_m2", a.area_m2},
                      {"sweeps", a.sweeps},
                      {"length_m", a.length_m},
                      {"time_s", a.time_s},
                      {"sweep_length_m", a.sweep_length_m},
                      {"sweep_time_s", a.sweep_time_s},
                      {"altitude_m", a.altitude_m},
                      {"swath_m", a.swath_m},
                      {"spacing_m", a.spacing_m},
                      {"regions", a.regions.size()},
                      {"waypoints", a.path.size()}});
  }
  const json doc = {{"free_area_m2", plan.area.area_m2},
                    {"coverage_ratio", figures.coverage_ratio},
                    {"makespan_s", plan.makespan_s},
                    {"imbalance", plan.imbalance},
                    {"total_length_m", plan.total_length_m},
                    {"sweep_makespan_s", plan.sweep_makespan_s},
                    {"total_sweep_length_m", plan.total_sweep_length_m},
                    {"strategy", plan.strategy},
                    {"planning_ms", plan.planning_ms},
                    {"coverage_check_ms", figures.check_ms},
                    {"decomposition", plan.decomposition},
                    {"fov_deg", params.fov_deg},
                    {"overlap", params.overlap},
                    {"speed_mps", params.kinematics.speed},
                    {"acceleration_mps2", params.kinematics.acceleration},
                    {"warnings", plan.warnings},
                    {"agents", agents}};
  return doc.dump(2) + "\n";
}

std::string plan_geojson(const Plan& plan, const Arena& arena) {
  const LocalFrame f(arena.origin);
  json features = json::array();
  for (const AgentPlan& a : plan.agents) {
    for (const Ring& r : a.regions) {
      features.push_back({{"type", "Feature"},
                          {"properties", {{"role", "region"}, {"agent", a.id}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", {ring_json(f, r)}}}}});
    }
  }
  for (const AgentPlan& a : plan.agents) {
    json line = json::array();
    for (const Point& p : a.path) line.push_back(lonlat(f, p, a.altitude_m));
    features.push_back({{"type", "Feature"},
                        {"properties",
                         {{"role", "path"},
                          {"agent", a.id},
                          {"altitude_m", a.altitude_m},
                          {"swath_m", a.swath_m}}},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}}});
  }
  return json({{"type", "FeatureCollection"}, {"features", features}}).dump(1) + "\n";
}

std::string plan_svg(const Plan& plan, const Arena& arena) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Point& p : arena.boundary.outer) {
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  const double margin = 0.05 * std::max(x1 - x0, y1 - y0) + 2;
  x0 -= margin;
  y0 -= margin;
  x1 += margin;
  y1 += margin;
  const double scale = 900 / std::max(x1 - x0, y1 - y0);
  const double w = (x1 - x0) * scale, h = (y1 - y0) * scale;
  auto X = [&](double x) { return (x - x0) * scale; };
  auto Y = [&](double y) { return (y1 - y) * scale; };  // north up
  auto points = [&](const Ring& r) {
    std::string s;
    for (const Point& p : r) s += fmt::format("{:.2f},{:.2f} ", X(p.x()), Y(p.y()));
    return s;
  };
  static const char* colours[] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2",
                                  "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "viewBox=\"0 0 {:.0f} {:.0f}\" font-family=\"sans-serif\" font-size=\"13\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h + 40, w, h + 40);
  svg +=
      fmt::format("<polygon points=\"{}\" fill=\"#f4f4f4\" stroke=\"black\" stroke-width=\"2\"/>\n",
                  points(arena.boundary.outer));
  for (const Ring& hole : arena.boundary.holes) {
    svg +=
        fmt::format("<polygon points=\"{}\" fill=\"white\" stroke=\"black\" stroke-width=\"2\"/>\n",
                    points(hole));
  }
  for (const AgentPlan& a : plan.agents) {
    const char* c = colours[static_cast<std::size_t>(a.id - 1) % 10];
    for (const Ring& r : a.regions) {
      svg += fmt::format(
          "<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.25\" stroke=\"{}\" "
          "stroke-width=\"1\"/>\n",
          points(r), c, c);
    }
  }
  for (const Keepout& k : arena.keepouts) {
    svg += fmt::format(
        "<polygon points=\"{}\" fill=\"#d62728\" fill-opacity=\"0.35\" stroke=\"#d62728\" "
        "stroke-dasharray=\"6 3\" stroke-width=\"1.5\"/>\n",
        points(k.ring));
    const Point c = centroid(k.ring);
    svg += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"#8b0000\">{}</text>\n",
        X(c.x()), Y(c.y()), k.name);
  }
  for (const AgentPlan& a : plan.agents) {
    const char* c = colours[static_cast<std::size_t>(a.id - 1) % 10];
    std::string pts;
    for (const Point& p : a.path) pts += fmt::format("{:.2f},{:.2f} ", X(p.x()), Y(p.y()));
    svg += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                       pts, c);
  }
  for (const AgentPlan& a : plan.agents) {
    const char* c = colours[static_cast<std::size_t>(a.id - 1) % 10];
    svg += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"6\" fill=\"{}\" stroke=\"black\"/>"
        "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n",
        X(a.launch.x()), Y(a.launch.y()), c, X(a.launch.x()) + 8, Y(a.launch.y()) - 8, a.id);
  }
  if (arena.dropbox) {
    svg +=
        fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"10\" height=\"10\" fill=\"black\"/>\n",
                    X(arena.dropbox->x()) - 5, Y(arena.dropbox->y()) - 5);
  }
  std::string legend;
  for (const AgentPlan& a : plan.agents) {
    legend += fmt::format("MAV {}: {:.0f} s  ", a.id, a.time_s);
  }
  svg += fmt::format("<text x=\"10\" y=\"{:.0f}\">{}| makespan {:.0f} s, imbalance {:.3f}</text>\n",
                     h + 25, legend, plan.makespan_s, plan.imbalance);
  svg += "</svg>\n";
  return svg;
}

std::string qgc_plan(const AgentPlan& a, const Arena& arena, const PlanParams& params) {
  const LocalFrame f(arena.origin);
  const Geodetic home = f.to_geodetic(Eigen::Vector3d(a.launch.x(), a.launch.y(), 0));
  json items = json::array();
  int seq = 1;
  auto item = [&](int command, const Point& p, double alt) {
    const Geodetic g = f.to_geodetic(Eigen::Vector3d(p.x(), p.y(), 0));
    items.push_back({{"type", "SimpleItem"},
                     {"command", command},
                     {"frame", 3},  // MAV_FRAME_GLOBAL_RELATIVE_ALT
                     {"params", {0, 0, 0, nullptr, g.latitude_deg, g.longitude_deg, alt}},
                     {"autoContinue", true},
                     {"doJumpId", seq++},
                     {"Altitude", alt},
                     {"AltitudeMode", 1},
                     {"AMSLAltAboveTerrain", nullptr}});
  };
  item(22, a.launch, a.altitude_m);                         // MAV_CMD_NAV_TAKEOFF
  for (const Point& p : a.path) item(16, p, a.altitude_m);  // MAV_CMD_NAV_WAYPOINT
  item(21, a.launch, 0);                                    // MAV_CMD_NAV_LAND
  const json doc = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "Aerie"},
      {"mission",
       {{"version", 2},
        {"firmwareType", 12},
        {"vehicleType", 2},
        {"cruiseSpeed", params.kinematics.speed},
        {"hoverSpeed", params.kinematics.speed},
        {"plannedHomePosition", {home.latitude_deg, home.longitude_deg, home.height_m}},
        {"items", items}}},
      {"geoFence", {{"version", 2}, {"circles", json::array()}, {"polygons", json::array()}}},
      {"rallyPoints", {{"version", 2}, {"points", json::array()}}}};
  return doc.dump(2) + "\n";
}

void write_plan(const std::filesystem::path& dir, const Plan& plan, const PlanFigures& figures,
                const Arena& arena, const PlanParams& params) {
  // Everything is rendered before the first file is touched.
  std::vector<std::pair<std::string, std::string>> files{
      {"plan.json", plan_json(plan, figures, params)},
      {"plan.geojson", plan_geojson(plan, arena)},
      {"plan.svg", plan_svg(plan, arena)}};
  for (const AgentPlan& a : plan.agents) {
    files.emplace_back(fmt::format("mav{}.plan", a.id), qgc_plan(a, arena, params));
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create directory: " + ec.message());
  for (const auto& [name, text] : files) write_file_atomically(dir / name, text);
}

}  // namespace aerie::coverage
