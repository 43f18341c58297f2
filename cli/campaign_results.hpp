// The results of a campaign of seeded trials: one row per trial read from its summary.json
// (`aerie demo`'s, cli/demo.hpp), and per figure the aggregates over the trials that have it
// (mean, min, p5, p50, p95, max), for all trials and per fault set. Written as
//   trials.csv      one row per trial: seed, faults, status, then the figures (kFigures order)
//   aggregates.csv  one row per (fault set, figure): faults, figure, n, mean, min, p5, p50,
//                   p95, max; the fault set "all" is every trial
//   campaign.json   {trials: [...], aggregates: {figure: {n, mean, ...}}, by_faults: {faults:
//                   {figure: {...}}}, plus what the caller adds (the campaign's options)}
// Percentiles interpolate linearly between the closest ranks (numpy's default): p50 of
// {1, 2, 3, 4} is 2.5.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aerie::cli {

// "1-100", "3", "1,4,10-12": the seeds in the order written. @throws std::invalid_argument
// naming the part that is not a seed or a range lo-hi with lo <= hi, or a seed given twice.
std::vector<std::uint64_t> parse_seed_list(std::string_view text);

// The figures of a trial, as summary.json names them, in column order. all_landed is 1 or 0;
// rtk_fix_fraction is the mean over the agents, position_rmse_m the largest agent's.
inline constexpr std::array<std::string_view, 16> kFigures = {
    "discs_delivered", "points",           "detections",         "pick_attempts",
    "picks",           "discs_lost",       "dropbox_violations", "collisions",
    "crashes",         "min_separation_m", "coverage_ratio",     "exploration_makespan_s",
    "all_landed",      "rtk_fix_fraction", "position_rmse_m",    "wall_time_s"};

struct TrialRow {
  std::uint64_t seed = 0;
  std::string faults;  // the trial's fault specs, space-separated ("" for none)
  // "completed": every MAV landed, no collision, no crash (the demo's exit 0); "incomplete": it
  // ran and wrote its summary but did not; "failed": no summary (it did not run to its end).
  std::string status;
  std::map<std::string, double> figures;  // kFigures keys; none for a failed trial
  std::filesystem::path folder;           // where its summary.json is (or would be)
};

// The row of the trial whose demo output folder is `folder` (summary.json in it). A folder
// without one gives a failed row, its seed from a folder name `seed-S`.
// @throws std::invalid_argument naming the file when summary.json is not a demo summary, or a
// folder without one is not named seed-S.
TrialRow read_trial(const std::filesystem::path& folder);

struct Aggregate {
  int n = 0;
  double mean = 0, min = 0, p5 = 0, p50 = 0, p95 = 0, max = 0;
};

// The aggregate of `values`. @pre not empty.
Aggregate aggregate(std::vector<double> values);
// The linear-interpolation percentile q in [0, 1] of sorted values. @pre not empty.
double percentile(const std::vector<double>& sorted, double q);

// Per figure, the aggregate over the rows that have it (figures no row has are left out).
std::map<std::string, Aggregate> aggregate_rows(const std::vector<TrialRow>& rows);

struct CampaignResults {
  std::vector<TrialRow> trials;  // in the order run (merged: by folder, then seed)
  nlohmann::json meta = nlohmann::json::object();  // the campaign's options, wall time, ...
};

// The fault sets of `rows`, in order of appearance.
std::vector<std::string> fault_sets(const std::vector<TrialRow>& rows);

// The fault sets side by side, one markdown table row per set in order of appearance: trials,
// completed, discs delivered (mean and worst), delivered over what the no-fault trials of the
// same seeds delivered (when every seed has one), points, coverage, the worst minimum
// separation, collisions, crashes and drop-box violations summed, the RTK fixed fraction.
std::string fault_table_markdown(const std::vector<TrialRow>& rows);

// Writes trials.csv, aggregates.csv, campaign.json and campaign.html (campaign_html.hpp) into
// `dir` (created), each atomically. @throws std::runtime_error naming the file on an I/O error.
void write_results(const CampaignResults& results, const std::filesystem::path& dir);

// Every trial folder under each of `dirs`: a folder holding summary.json is one; else its
// trials/ sub-folder's (a campaign's output), else its sub-folders named seed-S. Sorted by
// seed within each dir. @throws std::invalid_argument naming a dir that does not exist or holds
// no trial, as read_trial, and for one (seed, faults) found twice (both folders named).
std::vector<TrialRow> collect_trials(const std::vector<std::filesystem::path>& dirs);

}  // namespace aerie::cli
