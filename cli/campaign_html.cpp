#include "cli/campaign_html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli/html_escape.hpp"

namespace aerie::cli {

namespace {

constexpr double kWidth = 720;  // [px] of a figure's plot
constexpr double kLeft = 190;   // [px] for the strips' labels
constexpr double kStrip = 34;   // [px] per fault set

std::string label_of(const std::string& faults) { return faults.empty() ? "no fault" : faults; }

std::string num(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e9) return fmt::format("{:.0f}", v);
  return fmt::format("{:.3g}", v);
}

// A figure's strips: one per fault set, the trials as dots.
std::string figure_svg(std::string_view figure, const std::vector<TrialRow>& rows,
                       const std::vector<std::string>& sets) {
  const std::string key(figure);
  double lo = INFINITY, hi = -INFINITY;
  for (const TrialRow& r : rows)
    if (auto it = r.figures.find(key); it != r.figures.end()) {
      lo = std::min(lo, it->second);
      hi = std::max(hi, it->second);
    }
  if (!std::isfinite(lo)) return "<p>no trial has this figure</p>";
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double pad = (hi - lo) * 0.04;
  lo -= pad;
  hi += pad;
  const auto x = [&](double v) { return kLeft + (v - lo) / (hi - lo) * (kWidth - 20); };
  const double height = kStrip * static_cast<double>(sets.size()) + 30;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"fig\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" role=\"img\" aria-label=\"{2}\">",
      kLeft + kWidth, height, html_escape(figure));
  // Axis: five ticks.
  const double axis_y = kStrip * static_cast<double>(sets.size()) + 6;
  svg += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" class=\"axis\"/>", x(lo),
                     axis_y, x(hi), axis_y);
  for (int i = 0; i <= 4; ++i) {
    const double v = lo + pad + (hi - lo - 2 * pad) * i / 4.0;
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" class=\"axis\"/><text x=\"{0}\" "
        "y=\"{3}\" class=\"tick\">{4}</text>",
        x(v), axis_y, axis_y + 4, axis_y + 16, num(v));
  }
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const double y = kStrip * static_cast<double>(s) + kStrip / 2;
    std::vector<double> values;
    for (const TrialRow& r : rows)
      if (r.faults == sets[s])
        if (auto it = r.figures.find(key); it != r.figures.end()) values.push_back(it->second);
    // Long fault sets are cut to what fits before the plot; the whole set is the tooltip.
    const std::string label = label_of(sets[s]);
    const std::string shown = label.size() > 26 ? label.substr(0, 25) + "\u2026" : label;
    svg += fmt::format("<text x=\"{}\" y=\"{}\" class=\"strip\"><title>{}</title>{}</text>",
                       kLeft - 8, y + 4, html_escape(label), html_escape(shown));
    if (values.empty()) continue;
    const Aggregate a = aggregate(values);
    svg += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" class=\"box\"><title>p5 {} .. p95 "
        "{}</title></rect>",
        x(a.p5), y - 10, std::max(1.0, x(a.p95) - x(a.p5)), 20, num(a.p5), num(a.p95));
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" class=\"median\"><title>p50 "
        "{3}</title></line>",
        x(a.p50), y - 12, y + 12, num(a.p50));
    for (std::size_t i = 0; i < values.size(); ++i) {
      // A fixed spread across the strip, so equal values stay visible one by one.
      const double dy = (static_cast<double>((i * 7) % 11) - 5) * 1.6;
      svg +=
          fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" class=\"dot\"/>", x(values[i]), y + dy);
    }
    svg += fmt::format(
        "<path d=\"M{0} {1} l5 5 l-5 5 l-5 -5 z\" class=\"mean\"><title>mean "
        "{2}</title></path>",
        x(a.mean), y - 5, num(a.mean));
  }
  return svg + "</svg>";
}

}  // namespace

std::string campaign_html(const CampaignResults& results) {
  const std::vector<TrialRow>& rows = results.trials;
  const std::vector<std::string> sets = fault_sets(rows);
  int completed = 0, incomplete = 0, failed = 0;
  for (const TrialRow& r : rows) {
    completed += r.status == "completed";
    incomplete += r.status == "incomplete";
    failed += r.status == "failed";
  }
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>Aerie campaign</title><style>"
      "body{font:14px/1.4 sans-serif;margin:24px;color:#222;max-width:1000px}"
      "h1{font-size:20px}h2{font-size:16px;margin-top:28px}"
      "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:2px 8px;"
      "text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}"
      ".axis{stroke:#888}.tick{font-size:11px;text-anchor:middle;fill:#555}"
      ".strip{font-size:12px;text-anchor:end;fill:#222}.box{fill:#cfe0f5;stroke:#6a8fbf}"
      ".median{stroke:#1d3f72;stroke-width:2}.dot{fill:#d9480f;fill-opacity:.7}"
      ".mean{fill:#2b8a3e}.failed{color:#b00}"
      "</style></head><body>\n<h1>Aerie campaign</h1>\n";
  h += "<p>";
  for (const auto& [k, v] : results.meta.items())
    h += fmt::format("<b>{}</b>: {}<br>", html_escape(k),
                     html_escape(v.is_string() ? v.get<std::string>() : v.dump()));
  h += fmt::format(
      "<b>trials</b>: {} ({} completed, {} incomplete, <span class=\"failed\">{} "
      "failed</span>)</p>\n",
      rows.size(), completed, incomplete, failed);
  h += "<p>Each dot is a trial; the box spans p5 to p95, the dark line is the median, the green "
       "diamond the mean. Completed: every MAV landed, no collision, no crash.</p>\n";
  for (std::string_view figure : kFigures) {
    h += fmt::format("<h2 id=\"{0}\">{0}</h2>\n", html_escape(figure));
    h += figure_svg(figure, rows, sets);
    h += "\n<table><tr><th class=\"l\">faults</th><th>n</th><th>mean</th><th>min</th><th>p5</th>"
         "<th>p50</th><th>p95</th><th>max</th></tr>";
    for (const std::string& f : sets) {
      std::vector<double> v;
      for (const TrialRow& r : rows)
        if (r.faults == f)
          if (auto it = r.figures.find(std::string(figure)); it != r.figures.end())
            v.push_back(it->second);
      if (v.empty()) continue;
      const Aggregate a = aggregate(v);
      h += fmt::format(
          "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td></tr>",
          html_escape(label_of(f)), a.n, num(a.mean), num(a.min), num(a.p5), num(a.p50), num(a.p95),
          num(a.max));
    }
    h += "</table>\n";
  }
  h += "<h2>Trials</h2>\n<table><tr><th>seed</th><th class=\"l\">faults</th><th "
       "class=\"l\">status</th>";
  for (std::string_view k : kFigures) h += fmt::format("<th>{}</th>", html_escape(k));
  h += "</tr>\n";
  for (const TrialRow& r : rows) {
    h += fmt::format("<tr><td>{}</td><td class=\"l\">{}</td><td class=\"l{}\">{}</td>", r.seed,
                     html_escape(label_of(r.faults)), r.status == "failed" ? " failed" : "",
                     html_escape(r.status));
    for (std::string_view k : kFigures) {
      const auto it = r.figures.find(std::string(k));
      h += fmt::format("<td>{}</td>", it != r.figures.end() ? num(it->second) : "");
    }
    h += "</tr>\n";
  }
  return h + "</table>\n</body></html>\n";
}

}  // namespace aerie::cli
