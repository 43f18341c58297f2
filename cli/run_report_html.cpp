#include "cli/run_report_html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "cli/html_escape.hpp"
#include "protocol/atomic_file.hpp"

namespace aerie::cli {

namespace {

constexpr std::array<const char*, 8> kMavColours = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                                    "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};

const char* mav_colour(int id) {
  return kMavColours[static_cast<std::size_t>(std::max(id, 1) - 1) % kMavColours.size()];
}

const char* state_colour(const std::string& s) {
  static const std::map<std::string, const char*> colours = {{"IDLE", "#d9d9d9"},
                                                             {"TAKEOFF", "#9ecae1"},
                                                             {"EXPLORE", "#74c476"},
                                                             {"PICKUP", "#fd8d3c"},
                                                             {"DROPOFF", "#e6550d"},
                                                             {"RETURN", "#9e9ac8"},
                                                             {"LAND", "#6baed6"},
                                                             {"LANDED", "#969696"},
                                                             {"PAUSE", "#fdd0a2"},
                                                             {"ABORT", "#de2d26"},
                                                             {"SEARCH", "#c7e9c0"},
                                                             {"FOLLOW", "#a1d99b"},
                                                             {"PLATFORM_LAND", "#3182bd"},
                                                             // RTK fix types
                                                             {"FIXED", "#31a354"},
                                                             {"FLOAT", "#fdae6b"},
                                                             {"SINGLE", "#e6550d"},
                                                             {"NONE", "#636363"}};
  const auto it = colours.find(s);
  return it != colours.end() ? it->second : "#bcbd22";
}

// A tick step of 1, 2 or 5 times a power of ten giving about `n` ticks over `span`.
double tick_step(double span, int n) {
  if (!(span > 0)) return 1;
  const double raw = span / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

// A time axis [0, duration] mapped to [x0, x1] px.
struct TimeAxis {
  double duration_s, x0, x1;
  double x(double t) const { return x0 + (x1 - x0) * std::clamp(t / duration_s, 0.0, 1.0); }
  // Tick labels under `y` and vertical grid lines from `top` to `y`.
  std::string draw(double top, double y) const {
    std::string s;
    const double step = tick_step(duration_s, 8);
    for (double t = 0; t <= duration_s + 1e-9; t += step)
      s += fmt::format(
          "<line class=\"grid\" x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>"
          "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4:g}</text>",
          x(t), top, y, y + 14, t);
    s +=
        fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">t [s]</text>", x1, y + 28);
    return s;
  }
};

struct Series {
  int mav = 0;                                    // 0: not a MAV's (drawn black)
  std::vector<std::pair<double, double>> points;  // (t, value); NaN values break the line
};

// A line chart of value over time, one line per series.
std::string line_chart(const std::string& name, const std::string& y_label,
                       const std::vector<Series>& series, double duration_s,
                       std::optional<double> y_floor = 0.0) {
  constexpr double kW = 900, kH = 220, kLeft = 60, kRight = 15, kTop = 12, kBottom = 36;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : series)
    for (const auto& [t, v] : s.points)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (y_floor) lo = std::min(lo, *y_floor);
  if (hi - lo < 1e-9) hi = lo + 1;
  const double step = tick_step(hi - lo, 5);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  const TimeAxis axis{duration_s > 0 ? duration_s : 1, kLeft, kW - kRight};
  const auto y = [&](double v) { return kTop + (kH - kTop - kBottom) * (hi - v) / (hi - lo); };
  std::string s = fmt::format(
      "<svg class=\"figure\" data-figure=\"{}\" viewBox=\"0 0 {} {}\" width=\"{}\" "
      "height=\"{}\" xmlns=\"http://www.w3.org/2000/svg\">",
      name, kW, kH, kW, kH);
  for (double v = lo; v <= hi + 1e-9; v += step)
    s += fmt::format(
        "<line class=\"grid\" x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\"/>"
        "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:g}</text>",
        kLeft, y(v), kW - kRight, kLeft - 4, y(v) + 4, v);
  s += axis.draw(kTop, kH - kBottom);
  s += fmt::format(
      "<text x=\"12\" y=\"{:.1f}\" transform=\"rotate(-90 12 {:.1f})\" "
      "text-anchor=\"middle\">{}</text>",
      (kH - kBottom) / 2, (kH - kBottom) / 2, html_escape(y_label));
  for (const Series& se : series) {
    std::string d;
    bool pen = false;
    for (const auto& [t, v] : se.points) {
      if (!std::isfinite(v)) {
        pen = false;
        continue;
      }
      d += fmt::format("{}{:.1f},{:.1f}", pen ? " L" : " M", axis.x(t), y(v));
      pen = true;
    }
    if (d.empty()) continue;
    s += fmt::format(
        "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" data-mav=\"{}\"/>", d,
        se.mav ? mav_colour(se.mav) : "#000", se.mav);
  }
  return s + "</svg>\n";
}

// One row of coloured spans per MAV (mission state or RTK fix type over time).
std::string span_rows(const std::string& name, const RunReport& r,
                      std::vector<StateSpan> MavRun::*spans) {
  constexpr double kW = 900, kLeft = 60, kRight = 15, kRow = 22, kTop = 6;
  const double h = kTop + kRow * static_cast<double>(r.mavs.size()) + 40;
  const TimeAxis axis{r.duration_s > 0 ? r.duration_s : 1, kLeft, kW - kRight};
  std::string s = fmt::format(
      "<svg class=\"figure\" data-figure=\"{}\" viewBox=\"0 0 {} {:.0f}\" width=\"{}\" "
      "height=\"{:.0f}\" xmlns=\"http://www.w3.org/2000/svg\">",
      name, kW, h, kW, h);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < r.mavs.size(); ++i) {
    const MavRun& m = r.mavs[i];
    const double y = kTop + kRow * static_cast<double>(i);
    s += fmt::format(
        "<g data-mav=\"{}\"><text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\" "
        "fill=\"{}\">MAV {}</text>",
        m.id, kLeft - 6, y + 15, mav_colour(m.id), m.id);
    for (const StateSpan& sp : m.*spans) {
      seen.insert(sp.name);
      s += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{}\" fill=\"{}\">"
          "<title>MAV {} {} {:.0f}-{:.0f} s</title></rect>",
          axis.x(sp.t0_s), y + 2, std::max(axis.x(sp.t1_s) - axis.x(sp.t0_s), 0.5), kRow - 4,
          state_colour(sp.name), m.id, html_escape(sp.name), sp.t0_s, sp.t1_s);
    }
    s += "</g>";
  }
  s += axis.draw(kTop, kTop + kRow * static_cast<double>(r.mavs.size()));
  s += "</svg>\n<p class=\"legend\">";
  for (const std::string& n : seen)
    s += fmt::format("<span><i style=\"background:{}\"></i>{}</span>", state_colour(n),
                     html_escape(n));
  return s + "</p>\n";
}

// The map: arena, keep-outs, regions, planned paths, trajectories, events. North up.
std::string map_svg(const RunReport& r) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  const auto grow = [&](const Eigen::Vector2d& p) {
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  };
  if (r.plan)
    for (const auto& p : r.plan->arena.boundary.outer) grow(p);
  for (const MavRun& m : r.mavs)
    for (const TrackPoint& p : m.track) grow(p.position.head<2>());
  if (!std::isfinite(x0)) x0 = y0 = 0, x1 = y1 = 1;
  constexpr double kW = 900, kPad = 20;
  const double scale = (kW - 2 * kPad) / std::max(x1 - x0, 1.0);
  const double h = std::min((y1 - y0) * scale, 2.0 * kW) + 2 * kPad;
  const auto X = [&](double x) { return kPad + (x - x0) * scale; };
  const auto Y = [&](double y) { return kPad + (y1 - y) * scale; };
  const auto points = [&](const auto& ring) {
    std::string s;
    for (const auto& p : ring) s += fmt::format("{:.1f},{:.1f} ", X(p.x()), Y(p.y()));
    return s;
  };
  std::string s = fmt::format(
      "<svg class=\"figure\" data-figure=\"map\" viewBox=\"0 0 {} {:.0f}\" width=\"{}\" "
      "height=\"{:.0f}\" xmlns=\"http://www.w3.org/2000/svg\">",
      kW, h, kW, h);
  if (r.plan) {
    const coverage::Arena& a = r.plan->arena;
    s += fmt::format("<polygon class=\"arena\" points=\"{}\"/>", points(a.boundary.outer));
    for (const auto& hole : a.boundary.holes)
      s += fmt::format("<polygon class=\"keepout\" points=\"{}\"/>", points(hole));
    for (const coverage::Keepout& k : a.keepouts)
      s += fmt::format("<polygon class=\"{}\" points=\"{}\"><title>{}</title></polygon>",
                       k.name == "DZ" ? "zone" : "keepout", points(k.ring), html_escape(k.name));
    for (const auto& [id, m] : r.plan->missions) {
      for (const auto& region : m.regions)
        s += fmt::format("<polygon class=\"region\" points=\"{}\" fill=\"{}\" data-region=\"{}\"/>",
                         points(region), mav_colour(id), id);
      s += fmt::format("<polyline class=\"plan\" points=\"{}\" stroke=\"{}\" data-plan=\"{}\"/>",
                       points(m.path), mav_colour(id), id);
    }
    if (a.dropbox)
      s += fmt::format(
          "<rect class=\"box\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"8\" height=\"8\"><title>drop "
          "box</title></rect>",
          X(a.dropbox->x()) - 4, Y(a.dropbox->y()) - 4);
  }
  for (const MavRun& m : r.mavs) {
    std::string pts;
    for (const TrackPoint& p : m.track)
      pts += fmt::format("{:.1f},{:.1f} ", X(p.position.x()), Y(p.position.y()));
    s += fmt::format(
        "<polyline class=\"track\" points=\"{}\" stroke=\"{}\" data-mav=\"{}\"><title>MAV {} "
        "flown</title></polyline>",
        pts, mav_colour(m.id), m.id, m.id);
  }
  for (const PlacedEvent& e : r.events) {
    if (!e.at) continue;
    const double x = X(e.at->x()), y = Y(e.at->y());
    const std::string title = fmt::format("<title>{:.0f} s MAV {} {} {}</title>", e.t_s, e.mav,
                                          e.kind, html_escape(e.detail));
    if (e.kind == "PICKUP") {
      s += fmt::format(
          "<circle class=\"ev pickup\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" stroke=\"{}\">{}"
          "</circle>",
          x, y, mav_colour(e.mav), title);
    } else if (e.kind == "LANDED_OBJECT") {
      const char* where = e.detail == "in_box"          ? "in-box"
                          : e.detail == "dropping_zone" ? "in-zone"
                                                        : "outside";
      s += fmt::format(
          "<rect class=\"ev delivery {}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"7\" height=\"7\" "
          "stroke=\"{}\">{}</rect>",
          where, x - 3.5, y - 3.5, mav_colour(e.mav), title);
    } else {
      s +=
          fmt::format("<path class=\"ev fault\" d=\"M{0:.1f},{1:.1f} l8,8 m0,-8 l-8,8\">{2}</path>",
                      x - 4, y - 4, title);
    }
  }
  s += "</svg>\n<p class=\"legend\">";
  for (const MavRun& m : r.mavs)
    s += fmt::format("<span><i style=\"background:{}\"></i>MAV {}</span>", mav_colour(m.id), m.id);
  s += "<span>shaded: regions; dashed: planned path; solid: flown</span>"
       "<span>&#9675; pickup</span><span class=\"k-in-box\">&#9632; delivered in the box</span>"
       "<span class=\"k-in-zone\">&#9632; in the dropping zone</span>"
       "<span class=\"k-outside\">&#9632; outside</span>"
       "<span>&#10005; collision / crash</span></p>\n";
  return s;
}

constexpr const char* kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 24px; color: #222; max-width: 960px; }
h1 { font-size: 20px; } h2 { font-size: 16px; margin-top: 28px; }
svg.figure { display: block; background: #fff; border: 1px solid #ddd; max-width: 100%; height: auto; }
svg text { font: 11px sans-serif; fill: #444; }
.grid { stroke: #eee; }
.arena { fill: #fafafa; stroke: #333; stroke-width: 1.5; }
.keepout { fill: #bbb; stroke: #777; }
.zone { fill: #fff3cd; stroke: #e0a800; }
.region { fill-opacity: 0.10; stroke: none; }
.plan { fill: none; stroke-width: 0.8; stroke-dasharray: 4 3; stroke-opacity: 0.6; }
.track { fill: none; stroke-width: 1.6; }
.box { fill: #000; }
.ev { stroke-width: 1.5; }
.pickup { fill: #fff; }
.in-box, .k-in-box { fill: #2ca02c; color: #2ca02c; }
.in-zone, .k-in-zone { fill: #ff7f0e; color: #ff7f0e; }
.outside, .k-outside { fill: #d62728; color: #d62728; }
.fault { stroke: #d62728; stroke-width: 2.5; fill: none; }
.legend { display: flex; flex-wrap: wrap; gap: 2px 14px; }
.legend span { white-space: nowrap; }
.legend i { display: inline-block; width: 12px; height: 12px; margin-right: 4px; vertical-align: -1px; }
table { border-collapse: collapse; } td, th { padding: 3px 10px; border-bottom: 1px solid #eee; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.figures { display: flex; flex-wrap: wrap; gap: 6px 24px; }
.figures div b { display: block; font-size: 18px; }
)";

std::string headline(const nlohmann::json& summary) {
  if (!summary.is_object() || summary.empty()) return "";
  std::string s = "<div class=\"figures\">";
  const auto item = [&](const char* key, const char* label, const char* fmt_spec) {
    const auto it = summary.find(key);
    if (it == summary.end() || !it->is_number()) return;
    s += fmt::format("<div><b>{}</b>{}</div>",
                     fmt::format(fmt::runtime(fmt_spec), it->get<double>()), label);
  };
  item("discs_delivered", "discs delivered", "{:g}");
  item("points", "points", "{:g}");
  item("coverage_ratio", "coverage", "{:.3f}");
  item("min_separation_m", "min separation [m]", "{:.2f}");
  item("collisions", "collisions", "{:g}");
  item("crashes", "crashes", "{:g}");
  item("dropbox_violations", "drop-box violations", "{:g}");
  item("sim_time_s", "simulated [s]", "{:.0f}");
  return s + "</div>\n";
}

std::string mav_table(const RunReport& r) {
  std::string s =
      "<table><tr><th>MAV</th><th>flown [m]</th><th>pickups</th><th>delivered (box / zone / "
      "outside)</th><th>lease requests</th><th>denials</th><th>RTK FIXED</th></tr>";
  for (const MavRun& m : r.mavs) {
    double flown = 0;
    for (std::size_t i = 1; i < m.track.size(); ++i)
      flown += (m.track[i].position - m.track[i - 1].position).norm();
    int pickups = 0, box = 0, zone = 0, out = 0;
    for (const PlacedEvent& e : r.events) {
      if (e.mav != m.id) continue;
      if (e.kind == "PICKUP") ++pickups;
      if (e.kind == "LANDED_OBJECT")
        ++(e.detail == "in_box" ? box : e.detail == "dropping_zone" ? zone : out);
    }
    double fixed = 0, total = 0;
    for (const StateSpan& sp : m.rtk_fix) {
      total += sp.t1_s - sp.t0_s;
      if (sp.name == "FIXED") fixed += sp.t1_s - sp.t0_s;
    }
    s += fmt::format(
        "<tr><td style=\"color:{}\">MAV {}</td><td>{:.0f}</td><td>{}</td><td>{} / {} / "
        "{}</td><td>{}</td><td>{}</td><td>{:.1f} %</td></tr>",
        mav_colour(m.id), m.id, flown, pickups, box, zone, out, m.lease_requests, m.lease_denials,
        total > 0 ? 100 * fixed / total : 0.0);
  }
  return s + "</table>\n";
}

}  // namespace

std::string run_report_html(const RunReport& r, const nlohmann::json& summary) {
  std::vector<Series> altitude, age;
  for (const MavRun& m : r.mavs) {
    Series a{m.id, {}};
    for (const TrackPoint& p : m.track) a.points.emplace_back(p.t_s, p.position.z());
    altitude.push_back(std::move(a));
    Series g{m.id, {}};
    for (const RtkSample& s : m.rtk_age)
      g.points.emplace_back(s.t_s, s.correction_age_s >= 0
                                       ? s.correction_age_s
                                       : std::numeric_limits<double>::quiet_NaN());
    age.push_back(std::move(g));
  }
  Series sep{0, {}};
  double closest = std::numeric_limits<double>::infinity();
  for (const SeparationSample& s : r.separation) {
    sep.points.emplace_back(s.t_s, s.distance_m);
    closest = std::min(closest, s.distance_m);
  }

  std::string legend;
  for (const MavRun& m : r.mavs)
    legend +=
        fmt::format("<span><i style=\"background:{}\"></i>MAV {}</span>", mav_colour(m.id), m.id);
  legend = "<p class=\"legend\">" + legend + "</p>\n";

  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">";
  h += fmt::format("<title>Aerie run report: {}</title><style>{}</style></head><body>\n",
                   html_escape(r.flight.name), kStyle);
  h += fmt::format("<h1>Aerie run report</h1>\n<p>Flight {} \"{}\"{}{}. {:.0f} s, {} MAVs.</p>\n",
                   r.flight.id, html_escape(r.flight.name), r.flight.notes.empty() ? "" : ": ",
                   html_escape(r.flight.notes), r.duration_s, r.mavs.size());
  h += headline(summary);
  h += "<h2>Map: regions, planned paths, flown trajectories, pickups and deliveries</h2>\n";
  h += map_svg(r);
  h += "<h2>Altitude</h2>\n" + line_chart("altitude", "altitude [m]", altitude, r.duration_s) +
       legend;
  h += "<h2>Mission state</h2>\n" + span_rows("states", r, &MavRun::states);
  h += "<h2>RTK fix type</h2>\n" + span_rows("rtk-fix", r, &MavRun::rtk_fix);
  h += "<h2>RTK correction age</h2>\n" +
       line_chart("rtk-age", "correction age [s]", age, r.duration_s) + legend;
  h += "<h2>Separation of the closest pair</h2>\n" +
       line_chart("separation", "distance [m]", {sep}, r.duration_s);
  h += std::isfinite(closest)
           ? fmt::format("<p>Closest, sampled every {:g} s from odometry: {:.2f} m.</p>\n",
                         kSeparationStepS, closest)
           : std::string("<p>Fewer than two MAVs reported at any time.</p>\n");
  h += "<h2>Per MAV</h2>\n" + mav_table(r);
  h += "<p>From the flight log (flight.db) and summary.json of this run folder.</p>\n";
  return h + "</body></html>\n";
}

RunReport write_run_report(const std::filesystem::path& folder, const nlohmann::json& summary) {
  RunReport r = read_run_report(folder / "flight.db");
  write_file_atomically(folder / "report.html", run_report_html(r, summary));
  return r;
}

}  // namespace aerie::cli
