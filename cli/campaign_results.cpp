#include "cli/campaign_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cli/campaign_html.hpp"
#include "protocol/atomic_file.hpp"

namespace aerie::cli {

namespace {

std::optional<std::uint64_t> parse_seed(std::string_view s) {
  std::uint64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || p != end) return std::nullopt;
  return v;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

// A CSV field (RFC 4180: quoted when it holds a comma, quote or line break).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) { return fmt::format("{}", v); }

nlohmann::json aggregate_json(const Aggregate& a) {
  return {{"n", a.n},     {"mean", a.mean}, {"min", a.min}, {"p5", a.p5},
          {"p50", a.p50}, {"p95", a.p95},   {"max", a.max}};
}

std::vector<TrialRow> rows_of(const std::vector<TrialRow>& rows, const std::string& faults) {
  std::vector<TrialRow> out;
  for (const TrialRow& r : rows)
    if (r.faults == faults) out.push_back(r);
  return out;
}

}  // namespace

std::vector<std::uint64_t> parse_seed_list(std::string_view text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  const auto add = [&](std::uint64_t s, std::string_view part) {
    if (!seen.insert(s).second)
      throw std::invalid_argument(
          fmt::format("seeds '{}': seed {} is given twice ('{}')", text, s, part));
    seeds.push_back(s);
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = trim(text.substr(start, comma - start));
    const std::size_t dash = part.find('-');
    if (dash == std::string::npos) {
      const auto s = parse_seed(part);
      if (!s)
        throw std::invalid_argument(fmt::format(
            "seeds '{}': '{}' is not a seed (a number >= 0) nor a range lo-hi", text, part));
      add(*s, part);
    } else {
      const auto lo = parse_seed(trim(std::string_view(part).substr(0, dash)));
      const auto hi = parse_seed(trim(std::string_view(part).substr(dash + 1)));
      if (!lo || !hi || *lo > *hi || *hi - *lo >= 1000000)
        throw std::invalid_argument(fmt::format(
            "seeds '{}': '{}' is not a range lo-hi of seeds with lo <= hi (at most 1000000)", text,
            part));
      for (std::uint64_t s = *lo; s <= *hi; ++s) add(s, part);
    }
    start = comma + 1;
  }
  return seeds;
}

TrialRow read_trial(const std::filesystem::path& folder) {
  TrialRow row;
  row.folder = folder;
  const std::filesystem::path file = folder / "summary.json";
  if (!std::filesystem::exists(file)) {
    const std::string name = folder.filename().string();
    // seed-S, or seed-S-FAULTS for a trial of a fault set
    const auto seed = name.starts_with("seed-") ? parse_seed(name.substr(5, name.find('-', 5) - 5))
                                                : std::nullopt;
    if (!seed)
      throw std::invalid_argument(fmt::format(
          "{}: no summary.json, and not a trial folder named seed-S[-FAULTS]", folder.string()));
    row.seed = *seed;
    row.status = "failed";
    return row;
  }
  nlohmann::json s;
  try {
    std::ifstream in(file);
    s = nlohmann::json::parse(in);
    row.seed = s.at("seed").get<std::uint64_t>();
    for (std::string_view k : kFigures) {
      const std::string key(k);
      if (key == "rtk_fix_fraction" || key == "position_rmse_m") continue;
      const nlohmann::json& v = s.at(key);
      if (v.is_boolean())
        row.figures[key] = v.get<bool>() ? 1 : 0;
      else if (v.is_number() && std::isfinite(v.get<double>()))
        row.figures[key] = v.get<double>();
    }
    double fix = 0, rmse = 0;
    const nlohmann::json& agents = s.at("agents");
    for (const nlohmann::json& a : agents) {
      fix += a.at("rtk_fix_fraction").get<double>();
      rmse = std::max(rmse, a.at("position_rmse_m").get<double>());
    }
    if (!agents.empty()) {
      row.figures["rtk_fix_fraction"] = fix / static_cast<double>(agents.size());
      row.figures["position_rmse_m"] = rmse;
    }
    if (s.contains("faults")) {
      for (const nlohmann::json& f : s.at("faults")) {
        if (!row.faults.empty()) row.faults += ' ';
        row.faults += f.at("spec").get<std::string>();
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(
        fmt::format("{}: not a summary of aerie demo: {}", file.string(), e.what()));
  }
  const bool completed = row.figures["all_landed"] == 1 && row.figures["collisions"] == 0 &&
                         row.figures["crashes"] == 0;
  row.status = completed ? "completed" : "incomplete";
  return row;
}

double percentile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Aggregate aggregate(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  Aggregate a;
  a.n = static_cast<int>(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  a.mean = sum / static_cast<double>(values.size());
  a.min = values.front();
  a.max = values.back();
  a.p5 = percentile(values, 0.05);
  a.p50 = percentile(values, 0.50);
  a.p95 = percentile(values, 0.95);
  return a;
}

std::map<std::string, Aggregate> aggregate_rows(const std::vector<TrialRow>& rows) {
  std::map<std::string, Aggregate> out;
  for (std::string_view k : kFigures) {
    std::vector<double> v;
    for (const TrialRow& r : rows)
      if (auto it = r.figures.find(std::string(k)); it != r.figures.end()) v.push_back(it->second);
    if (!v.empty()) out[std::string(k)] = aggregate(std::move(v));
  }
  return out;
}

std::vector<std::string> fault_sets(const std::vector<TrialRow>& rows) {
  std::vector<std::string> sets;
  for (const TrialRow& r : rows)
    if (std::find(sets.begin(), sets.end(), r.faults) == sets.end()) sets.push_back(r.faults);
  return sets;
}

std::string fault_table_markdown(const std::vector<TrialRow>& rows) {
  // Per seed, the discs the no-fault trial delivered: the baseline of "vs no fault".
  std::map<std::uint64_t, double> baseline;
  for (const TrialRow& r : rows)
    if (r.faults.empty() && r.figures.count("discs_delivered"))
      baseline[r.seed] = r.figures.at("discs_delivered");
  std::string md =
      "| faults | trials | completed | delivered mean (worst) | vs no fault | points mean | "
      "coverage mean | min separation worst [m] | collisions | crashes | drop-box violations | "
      "RTK fixed mean |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const std::string& set : fault_sets(rows)) {
    std::map<std::string, std::vector<double>> v;
    int n = 0, completed = 0;
    double delivered = 0, base = 0;
    bool paired = !baseline.empty();
    for (const TrialRow& r : rows) {
      if (r.faults != set) continue;
      ++n;
      completed += r.status == "completed";
      for (const auto& [k, x] : r.figures) v[k].push_back(x);
      if (r.figures.count("discs_delivered") && baseline.count(r.seed)) {
        delivered += r.figures.at("discs_delivered");
        base += baseline.at(r.seed);
      } else {
        paired = false;
      }
    }
    const auto stat = [&](const std::string& k, auto f) -> std::string {
      const auto it = v.find(k);
      return it == v.end() || it->second.empty() ? "-" : f(it->second);
    };
    const auto mean = [](const std::vector<double>& x) {
      double sum = 0;
      for (double e : x) sum += e;
      return sum / static_cast<double>(x.size());
    };
    const auto sum = [](const std::vector<double>& x) {
      double t = 0;
      for (double e : x) t += e;
      return fmt::format("{:g}", t);
    };
    const auto lowest = [](const std::vector<double>& x) {
      return *std::min_element(x.begin(), x.end());
    };
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
        set.empty() ? "none" : set, n, completed,
        stat("discs_delivered",
             [&](const auto& x) { return fmt::format("{:.1f} ({:g})", mean(x), lowest(x)); }),
        paired && base > 0 ? fmt::format("{:.3f}", delivered / base) : "-",
        stat("points", [&](const auto& x) { return fmt::format("{:.1f}", mean(x)); }),
        stat("coverage_ratio", [&](const auto& x) { return fmt::format("{:.3f}", mean(x)); }),
        stat("min_separation_m", [&](const auto& x) { return fmt::format("{:.2f}", lowest(x)); }),
        stat("collisions", sum), stat("crashes", sum), stat("dropbox_violations", sum),
        stat("rtk_fix_fraction", [&](const auto& x) { return fmt::format("{:.3f}", mean(x)); }));
  }
  return md;
}

void write_results(const CampaignResults& results, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::vector<TrialRow>& rows = results.trials;

  std::string csv = "seed,faults,status";
  for (std::string_view k : kFigures) csv += fmt::format(",{}", k);
  csv += "\n";
  for (const TrialRow& r : rows) {
    csv += fmt::format("{},{},{}", r.seed, csv_field(r.faults), r.status);
    for (std::string_view k : kFigures) {
      const auto it = r.figures.find(std::string(k));
      csv += ',';
      if (it != r.figures.end()) csv += number(it->second);
    }
    csv += "\n";
  }
  write_file_atomically(dir / "trials.csv", csv);

  const std::vector<std::string> sets = fault_sets(rows);
  std::string agg = "faults,figure,n,mean,min,p5,p50,p95,max\n";
  const auto add_rows = [&](const std::string& label, const std::map<std::string, Aggregate>& m) {
    for (std::string_view k : kFigures) {
      const auto it = m.find(std::string(k));
      if (it == m.end()) continue;
      const Aggregate& a = it->second;
      agg += fmt::format("{},{},{},{},{},{},{},{},{}\n", csv_field(label), k, a.n, number(a.mean),
                         number(a.min), number(a.p5), number(a.p50), number(a.p95), number(a.max));
    }
  };
  const std::map<std::string, Aggregate> all = aggregate_rows(rows);
  add_rows("all", all);
  if (sets.size() > 1)
    for (const std::string& f : sets)
      add_rows(f.empty() ? "none" : f, aggregate_rows(rows_of(rows, f)));
  write_file_atomically(dir / "aggregates.csv", agg);

  nlohmann::json j = results.meta;
  j["trials"] = nlohmann::json::array();
  for (const TrialRow& r : rows) {
    nlohmann::json t = {{"seed", r.seed},
                        {"faults", r.faults},
                        {"status", r.status},
                        {"folder", r.folder.string()}};
    for (const auto& [k, v] : r.figures) t[k] = v;
    j["trials"].push_back(t);
  }
  j["counts"] = {
      {"trials", rows.size()},
      {"completed", std::count_if(rows.begin(), rows.end(),
                                  [](const TrialRow& r) { return r.status == "completed"; })},
      {"incomplete", std::count_if(rows.begin(), rows.end(),
                                   [](const TrialRow& r) { return r.status == "incomplete"; })},
      {"failed", std::count_if(rows.begin(), rows.end(),
                               [](const TrialRow& r) { return r.status == "failed"; })}};
  j["aggregates"] = nlohmann::json::object();
  for (const auto& [k, a] : all) j["aggregates"][k] = aggregate_json(a);
  j["by_faults"] = nlohmann::json::object();
  for (const std::string& f : sets) {
    nlohmann::json g = nlohmann::json::object();
    for (const auto& [k, a] : aggregate_rows(rows_of(rows, f))) g[k] = aggregate_json(a);
    j["by_faults"][f.empty() ? "none" : f] = g;
  }
  write_file_atomically(dir / "campaign.json", j.dump(2) + "\n");
  write_file_atomically(dir / "campaign.html", campaign_html(results));
}

std::vector<TrialRow> collect_trials(const std::vector<std::filesystem::path>& dirs) {
  std::vector<TrialRow> rows;
  std::map<std::pair<std::uint64_t, std::string>, std::filesystem::path> seen;
  for (const std::filesystem::path& dir : dirs) {
    if (!std::filesystem::is_directory(dir))
      throw std::invalid_argument(fmt::format("{}: not a folder", dir.string()));
    std::vector<std::filesystem::path> folders;
    if (std::filesystem::exists(dir / "summary.json")) {
      folders.push_back(dir);
    } else {
      const std::filesystem::path base =
          std::filesystem::is_directory(dir / "trials") ? dir / "trials" : dir;
      for (const auto& e : std::filesystem::directory_iterator(base))
        if (e.is_directory() && e.path().filename().string().starts_with("seed-"))
          folders.push_back(e.path());
    }
    if (folders.empty())
      throw std::invalid_argument(fmt::format(
          "{}: no trial in it (a summary.json, or folders seed-S in it or in its trials/)",
          dir.string()));
    std::vector<TrialRow> these;
    for (const std::filesystem::path& f : folders) these.push_back(read_trial(f));
    std::stable_sort(these.begin(), these.end(),
                     [](const TrialRow& a, const TrialRow& b) { return a.seed < b.seed; });
    for (TrialRow& r : these) {
      const auto [it, fresh] = seen.emplace(std::pair(r.seed, r.faults), r.folder);
      if (!fresh)
        throw std::invalid_argument(fmt::format("seed {} with faults '{}' is in {} and in {}",
                                                r.seed, r.faults, it->second.string(),
                                                r.folder.string()));
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

}  // namespace aerie::cli
