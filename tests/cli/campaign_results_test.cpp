#include "cli/campaign_results.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli/campaign_html.hpp"

namespace aerie::cli {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("campaign_results_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A summary.json as aerie demo writes it, with the figures a row reads.
void write_summary(const fs::path& folder, std::uint64_t seed, int delivered, bool landed,
                   const std::string& fault = "") {
  fs::create_directories(folder);
  nlohmann::json s = {{"seed", seed},
                      {"discs_delivered", delivered},
                      {"points", 2 * delivered},
                      {"detections", 10},
                      {"pick_attempts", 5},
                      {"picks", 4},
                      {"discs_lost", 0},
                      {"dropbox_violations", 0},
                      {"collisions", 0},
                      {"crashes", 0},
                      {"min_separation_m", 3.5},
                      {"coverage_ratio", 0.5},
                      {"exploration_makespan_s", 400.0},
                      {"all_landed", landed},
                      {"wall_time_s", 30.0},
                      {"agents",
                       {{{"rtk_fix_fraction", 1.0}, {"position_rmse_m", 0.02}},
                        {{"rtk_fix_fraction", 0.5}, {"position_rmse_m", 0.04}}}}};
  s["faults"] = nlohmann::json::array();
  if (!fault.empty()) s["faults"].push_back({{"spec", fault}});
  std::ofstream(folder / "summary.json") << s.dump(2);
}

TEST(CampaignResults, ParsesSeedLists) {
  EXPECT_EQ(parse_seed_list("1-3"), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(parse_seed_list("7"), (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(parse_seed_list("5, 1-2,9"), (std::vector<std::uint64_t>{5, 1, 2, 9}));
  EXPECT_EQ(parse_seed_list("1-100").size(), 100u);
  for (const char* bad : {"", "a", "3-1", "1-", "-2", "1,,2", "1.5", "1-2-3"})
    EXPECT_THROW((void)parse_seed_list(bad), std::invalid_argument) << bad;
  try {
    (void)parse_seed_list("1-3,2");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed 2 is given twice"), std::string::npos);
  }
}

// numpy.percentile's linear interpolation on known sets.
TEST(CampaignResults, AggregatesWithLinearPercentiles) {
  const Aggregate a = aggregate({4, 1, 3, 2});
  EXPECT_EQ(a.n, 4);
  EXPECT_DOUBLE_EQ(a.mean, 2.5);
  EXPECT_DOUBLE_EQ(a.min, 1);
  EXPECT_DOUBLE_EQ(a.max, 4);
  EXPECT_DOUBLE_EQ(a.p50, 2.5);
  EXPECT_DOUBLE_EQ(a.p5, 1.15);   // numpy.percentile([1,2,3,4], 5)
  EXPECT_DOUBLE_EQ(a.p95, 3.85);  // numpy.percentile([1,2,3,4], 95)
  const Aggregate one = aggregate({7});
  EXPECT_DOUBLE_EQ(one.p5, 7);
  EXPECT_DOUBLE_EQ(one.p95, 7);
  std::vector<double> hundred;
  for (int i = 1; i <= 100; ++i) hundred.push_back(i);
  EXPECT_DOUBLE_EQ(aggregate(hundred).p5, 5.95);
  EXPECT_DOUBLE_EQ(aggregate(hundred).p95, 95.05);
}

TEST(CampaignResults, ReadsATrialFromItsSummary) {
  const fs::path d = fresh_dir("read");
  write_summary(d / "seed-4", 4, 3, true, "packet-loss@0:0.3");
  const TrialRow r = read_trial(d / "seed-4");
  EXPECT_EQ(r.seed, 4u);
  EXPECT_EQ(r.status, "completed");
  EXPECT_EQ(r.faults, "packet-loss@0:0.3");
  EXPECT_DOUBLE_EQ(r.figures.at("discs_delivered"), 3);
  EXPECT_DOUBLE_EQ(r.figures.at("points"), 6);
  EXPECT_DOUBLE_EQ(r.figures.at("all_landed"), 1);
  EXPECT_DOUBLE_EQ(r.figures.at("rtk_fix_fraction"), 0.75);
  EXPECT_DOUBLE_EQ(r.figures.at("position_rmse_m"), 0.04);
  write_summary(d / "seed-5", 5, 0, false);
  EXPECT_EQ(read_trial(d / "seed-5").status, "incomplete");
  // A trial that never wrote its summary is a failed row of its seed.
  fs::create_directories(d / "seed-6");
  const TrialRow failed = read_trial(d / "seed-6");
  EXPECT_EQ(failed.status, "failed");
  EXPECT_EQ(failed.seed, 6u);
  EXPECT_TRUE(failed.figures.empty());
  // Not a summary, or not a trial folder: refused, naming the file.
  fs::create_directories(d / "junk");
  EXPECT_THROW((void)read_trial(d / "junk"), std::invalid_argument);
  std::ofstream(d / "seed-6" / "summary.json") << "{\"seed\": 6}";
  try {
    (void)read_trial(d / "seed-6");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed-6/summary.json"), std::string::npos) << e.what();
  }
}

TEST(CampaignResults, CollectsTrialsFromFoldersAndRefusesDuplicates) {
  const fs::path a = fresh_dir("collect_a");
  const fs::path b = fresh_dir("collect_b");
  write_summary(a / "trials" / "seed-2", 2, 1, true);
  write_summary(a / "trials" / "seed-1", 1, 2, true);
  write_summary(b / "seed-3", 3, 3, true);
  const std::vector<TrialRow> rows = collect_trials({a, b});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].seed, 1u);
  EXPECT_EQ(rows[1].seed, 2u);
  EXPECT_EQ(rows[2].seed, 3u);
  EXPECT_EQ(collect_trials({b / "seed-3"}).size(), 1u);
  write_summary(b / "seed-1", 1, 2, true);
  try {
    (void)collect_trials({a, b});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed 1"), std::string::npos) << e.what();
  }
  // The same seed under another fault set is another trial.
  write_summary(b / "seed-1", 1, 2, true, "gs-killed@30");
  EXPECT_EQ(collect_trials({a, b}).size(), 4u);
  EXPECT_THROW((void)collect_trials({fresh_dir("empty")}), std::invalid_argument);
  EXPECT_THROW((void)collect_trials({a / "none"}), std::invalid_argument);
}

TEST(CampaignResults, FaultTableSetsTheFaultSetsSideBySide) {
  const fs::path d = fresh_dir("fault_table");
  write_summary(d / "seed-1-none", 1, 10, true);
  write_summary(d / "seed-2-none", 2, 12, true);
  write_summary(d / "seed-1-gs-killed@60", 1, 9, true, "gs-killed@60");
  write_summary(d / "seed-2-gs-killed@60", 2, 6, false, "gs-killed@60");
  write_summary(d / "seed-1-mav-lost@60:3", 1, 4, true, "mav-lost@60:3");
  std::vector<TrialRow> rows = collect_trials({d});
  std::stable_sort(rows.begin(), rows.end(),
                   [](const TrialRow& a, const TrialRow& b) { return a.faults < b.faults; });
  const std::string md = fault_table_markdown(rows);
  std::vector<std::string> lines;
  std::stringstream in(md);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 5u) << md;
  EXPECT_EQ(lines[0].substr(0, 36), "| faults | trials | completed | deli");
  // Sorted by faults: "" (none), gs-killed, mav-lost. 15 of the 22 discs of the same seeds;
  // mav-lost's one seed delivered 4 of seed 1's 10.
  EXPECT_EQ(lines[2],
            "| none | 2 | 2 | 11.0 (10) | 1.000 | 22.0 | 0.500 | 3.50 | 0 | 0 | 0 | 0.750 |");
  EXPECT_EQ(lines[3],
            "| gs-killed@60 | 2 | 1 | 7.5 (6) | 0.682 | 15.0 | 0.500 | 3.50 | 0 | 0 | 0 | 0.750 |");
  EXPECT_EQ(lines[4],
            "| mav-lost@60:3 | 1 | 1 | 4.0 (4) | 0.400 | 8.0 | 0.500 | 3.50 | 0 | 0 | 0 | 0.750 |");
  // Without no-fault trials there is nothing to compare with.
  rows.erase(rows.begin(), rows.begin() + 2);
  EXPECT_NE(fault_table_markdown(rows).find("| gs-killed@60 | 2 | 1 | 7.5 (6) | - |"),
            std::string::npos);
}

TEST(CampaignResults, WritesRowsAggregatesAndThePage) {
  const fs::path d = fresh_dir("write");
  write_summary(d / "in" / "seed-1", 1, 1, true);
  write_summary(d / "in" / "seed-2", 2, 3, true);
  write_summary(d / "in" / "seed-3", 3, 2, false, "mav-lost@30:3");
  fs::create_directories(d / "in" / "seed-4");
  CampaignResults r;
  r.trials = collect_trials({d / "in"});
  r.meta["scenario"] = "<ch3>";
  write_results(r, d / "out");
  const std::string csv = read(d / "out" / "trials.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("seed,faults,status,discs_delivered,points"), 0u);
  EXPECT_NE(csv.find("\n2,,completed,3,6,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3,mav-lost@30:3,incomplete,2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n4,,failed,,,"), std::string::npos) << csv;
  const std::string agg = read(d / "out" / "aggregates.csv");
  EXPECT_NE(agg.find("all,discs_delivered,3,2,1,1.1,2,2.9,3\n"), std::string::npos) << agg;
  EXPECT_NE(agg.find("none,discs_delivered,2,2,1,"), std::string::npos) << agg;
  const nlohmann::json j = nlohmann::json::parse(read(d / "out" / "campaign.json"));
  EXPECT_EQ(j.at("trials").size(), 4u);
  EXPECT_EQ(j.at("counts").at("failed"), 1);
  EXPECT_EQ(j.at("counts").at("completed"), 2);
  EXPECT_DOUBLE_EQ(j.at("aggregates").at("points").at("p50").get<double>(), 4);
  EXPECT_DOUBLE_EQ(j.at("by_faults").at("mav-lost@30:3").at("points").at("mean").get<double>(), 4);
  EXPECT_EQ(j.at("scenario"), "<ch3>");
  const std::string html = read(d / "out" / "campaign.html");
  EXPECT_EQ(html.find("<!DOCTYPE html>"), 0u);
  EXPECT_NE(html.find("&lt;ch3&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<ch3>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  std::size_t figures = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
    ++figures;
  EXPECT_EQ(figures, kFigures.size());
}

}  // namespace
}  // namespace aerie::cli
