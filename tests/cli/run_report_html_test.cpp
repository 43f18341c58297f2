#include "cli/run_report_html.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace aerie::cli {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Two MAVs: 1 flies, picks a disc and delivers it into the box; 2 reports but never delivers.
RunReport two_mavs() {
  RunReport r;
  r.flight.id = 1;
  r.flight.name = "demo";
  r.flight.notes = "a <note> & more";
  r.duration_s = 100;
  for (int id : {1, 2}) {
    MavRun m;
    m.id = id;
    for (int i = 0; i <= 100; ++i)
      m.track.push_back({static_cast<double>(i), Eigen::Vector3d(i * 0.5, id * 10.0, 5)});
    m.states = {{0, 10, "IDLE"}, {10, 90, "EXPLORE"}, {90, 100, "LANDED"}};
    m.rtk_fix = {{0, 5, "FLOAT"}, {5, 100, "FIXED"}};
    for (int i = 0; i < 100; ++i) m.rtk_age.push_back({static_cast<double>(i), i < 3 ? -1 : 0.4});
    m.time_in_state_s = {{"IDLE", 10}, {"EXPLORE", 80}, {"LANDED", 10}};
    r.mavs.push_back(m);
  }
  r.mavs[1].lease_denials = 2;
  r.events = {{30, "PICKUP", 1, "", Eigen::Vector2d(15, 10)},
              {50, "LANDED_OBJECT", 1, "in_box", Eigen::Vector2d(25, 10)},
              {60, "LANDED_OBJECT", 2, "outside", Eigen::Vector2d(30, 20)},
              {70, "COLLISION", 2, "", std::nullopt}};
  for (int i = 0; i <= 100; ++i) r.separation.push_back({static_cast<double>(i), 10});
  return r;
}

TEST(RunReportHtml, DrawsEveryFigureSelfContainedAndEscaped) {
  const std::string html = run_report_html(two_mavs(), {{"discs_delivered", 1}, {"points", 2}});
  for (const char* figure : {"map", "altitude", "states", "rtk-fix", "rtk-age", "separation"})
    EXPECT_EQ(count(html, std::string("data-figure=\"") + figure + "\""), 1) << figure;
  EXPECT_EQ(count(html, "<polyline class=\"track\""), 2);
  EXPECT_EQ(count(html, "class=\"ev delivery in-box\""), 1);
  EXPECT_EQ(count(html, "class=\"ev delivery outside\""), 1);
  EXPECT_EQ(count(html, "class=\"ev pickup\""), 1);
  EXPECT_EQ(count(html, "class=\"ev fault\""), 0) << "an event without a position is not drawn";
  EXPECT_NE(html.find("a &lt;note&gt; &amp; more"), std::string::npos);
  EXPECT_EQ(html.find("<note>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // Nothing to fetch: the only URL is the SVG namespace.
  const std::regex url("(https?:)?//[a-z]");
  const std::string without_ns =
      std::regex_replace(html, std::regex("xmlns=\"http://www.w3.org/2000/svg\""), "");
  EXPECT_FALSE(std::regex_search(without_ns, url));
  EXPECT_NE(html.find("<b>1</b>discs delivered"), std::string::npos);
}

TEST(RunReportHtml, BreaksTheCorrectionAgeLineBeforeTheFirstCorrection) {
  const std::string html = run_report_html(two_mavs(), nlohmann::json::object());
  const std::size_t at = html.find("data-figure=\"rtk-age\"");
  ASSERT_NE(at, std::string::npos);
  const std::string fig = html.substr(at, html.find("</svg>", at) - at);
  EXPECT_EQ(count(fig, "<path d=\" M"), 2) << "one line per MAV, starting at the first correction";
  EXPECT_EQ(html.find("<div class=\"figures\">"), std::string::npos) << "no summary, no headline";
}

TEST(SummaryTable, ShowsTheScoreBesideTheTimesInEachState) {
  sil::MissionScore score;
  score.discs_delivered = 1;
  score.discs_in_box = 1;
  score.points = 2;
  score.min_separation_m = 2.5;
  sil::AgentScore a;
  a.id = 1;
  a.distance_m = 1234.4;
  a.detections = 7;
  a.picks = 1;
  a.delivered = 1;
  score.agents = {a};
  const std::string t = summary_table(two_mavs(), score);
  EXPECT_NE(t.find("IDLE  EXPLORE   LANDED"), std::string::npos) << t;
  EXPECT_NE(t.find("   1    1234 m      7     1         1      0     10 s     1:20     10 s"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("   2         -      -     -         -      2     10 s     1:20     10 s"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("min separation 2.50 m; drop-box lease denials (waits) 2"), std::string::npos)
      << t;
}

}  // namespace
}  // namespace aerie::cli
