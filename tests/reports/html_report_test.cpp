// Tests for reports/src/html_report.cpp
#include "gauntlet/reports/html_report.h"

#include <algorithm>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sample_report.h"

namespace gauntlet::reports {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::FreshDir;
using testing_support::ReadText;
using testing_support::SampleReport;

// Number of points of each <path d="..."> (one M or L per point).
std::vector<std::size_t> PathPointCounts(const std::string& html) {
  std::vector<std::size_t> counts;
  const std::string open = "<path d=\"";
  for (std::size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const std::size_t begin = at + open.size();
    const std::string d = html.substr(begin, html.find('"', begin) - begin);
    counts.push_back(static_cast<std::size_t>(std::count(d.begin(), d.end(), 'M') +
                                              std::count(d.begin(), d.end(), 'L')));
  }
  return counts;
}

TEST(HtmlReportTest, IsSelfContained) {
  const std::string html = HtmlReportText(SampleReport(5.0));
  EXPECT_THAT(html, ::testing::StartsWith("<!DOCTYPE html>"));
  EXPECT_FALSE(std::regex_search(
      html, std::regex(R"((src|href)\s*=\s*["']?\s*(https?:)?//)", std::regex::icase)));
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
  EXPECT_THAT(html, Not(HasSubstr("@import")));
  EXPECT_THAT(html, Not(HasSubstr("url(http")));
}

TEST(HtmlReportTest, ShowsVerdictTablesPlotsAndConfig) {
  const std::string html = HtmlReportText(SampleReport(5.0));
  EXPECT_THAT(html, HasSubstr("<title>smoke_corridor — FAIL — Gauntlet</title>"));
  EXPECT_THAT(html, HasSubstr("<span class=\"badge fail\">FAIL</span>"));
  // Two plots: top-down and error over time.
  EXPECT_EQ(std::count(html.begin(), html.end(), '\0'), 0);
  EXPECT_THAT(html, HasSubstr("<svg"));
  EXPECT_THAT(html, HasSubstr("Top-down trajectories, seed 7"));
  EXPECT_THAT(html, HasSubstr("Position error over time, seed 7"));
  for (const char* name : {">so<", ">dr<", "ground truth"}) EXPECT_THAT(html, HasSubstr(name));
  // Assertion table with value, bound and result.
  EXPECT_THAT(html, HasSubstr("<code>ate_rmse_m[dr] &lt;= 1.0 (median)</code>"));
  EXPECT_THAT(html,
              HasSubstr("<td class=\"num\">3</td><td>≤</td><td class=\"num\">1</td><td>FAIL"));
  // Metrics: definition as tooltip, median 0.2, p90 0.28, max 0.3 of "so".
  EXPECT_THAT(html, HasSubstr("<td title=\"RMSE of position error after SE(3) Umeyama alignment, "
                              "m.\">ate_rmse_m</td><td class=\"num\">0.2</td>"
                              "<td class=\"num\">0.28</td><td class=\"num\">0.3</td>"));
  // Timeline spans shaded and labelled.
  EXPECT_THAT(html, HasSubstr(">smoke</text>"));
  EXPECT_THAT(html, HasSubstr(">corridor</text>"));
  EXPECT_THAT(html, HasSubstr("<title>smoke (smoke), 2.00–4.00 s</title>"));
  // The configuration, pretty-printed and collapsible.
  EXPECT_THAT(html, HasSubstr("<details>"));
  EXPECT_THAT(html, HasSubstr("&quot;rate_hz&quot;: 200"));
}

TEST(HtmlReportTest, PlotsTheDirectionConfidenceOfEstimatorsThatReportIt) {
  const std::string html = HtmlReportText(SampleReport(5.0));
  EXPECT_THAT(html, HasSubstr("<h2>Direction confidence of so (seed 7)</h2>"));
  EXPECT_THAT(html, HasSubstr("<title>Direction confidence of so over time</title>"));
  EXPECT_THAT(html, HasSubstr("γ x"));
  EXPECT_THAT(html, HasSubstr("γ yaw"));
  // dr has no diagnostics: no plot.
  EXPECT_THAT(html, Not(HasSubstr("Direction confidence of dr")));
}

// With per-axis engine weights: the trajectory coloured by the engines
// carrying it, one line per carrier, and both engines' weights over time.
// Periods the learned inertial engine carries (learned_on) are its own
// class: in the sample, the last third, where the LiDAR and vision are off.
TEST(HtmlReportTest, ColoursThePeriodsTheLearnedInertialEngineCarries) {
  RunReport report = SampleReport(6.0);
  DiagnosticsTable d = testing_support::SampleEngineDiagnostics(6.0);
  d.columns.push_back("learned_on");
  for (std::vector<double>& row : d.rows) row.push_back(row[0] == 0.0 ? 1.0 : 0.0);
  report.estimators[0].seeds[0].diagnostics = d;
  const std::string html = HtmlReportText(report);
  const auto legend = [&html](const std::string& label) { return html.find(">" + label + "<title>") != std::string::npos; };
  EXPECT_TRUE(legend("learned inertial"));
  EXPECT_FALSE(legend("inertial"));
  EXPECT_TRUE(legend("LiDAR"));
}

TEST(HtmlReportTest, ColoursTheTrajectoryByTheEnginesCarryingIt) {
  RunReport report = SampleReport(6.0);
  report.estimators[0].seeds[0].diagnostics = testing_support::SampleEngineDiagnostics(6.0);
  const std::string html = HtmlReportText(report);
  const auto contains = [&html](const std::string& text) { return html.find(text) != std::string::npos; };
  const auto legend = [&contains](const std::string& label) { return contains(">" + label + "<title>"); };
  EXPECT_TRUE(contains("<h2>Engines carrying so (seed 7)</h2>"));
  EXPECT_TRUE(contains("<title>Trajectory of so by the engines carrying it, seed 7</title>"));
  // The three thirds, and no period carried by vision alone.
  EXPECT_TRUE(legend("LiDAR"));
  EXPECT_TRUE(legend("LiDAR + vision"));
  EXPECT_TRUE(legend("inertial"));
  EXPECT_FALSE(legend("vision"));
  EXPECT_FALSE(legend("partly inertial"));
  EXPECT_TRUE(contains("<h3>LiDAR's weight per axis</h3>"));
  EXPECT_TRUE(contains("<h3>vision's weight per axis</h3>"));
  EXPECT_TRUE(legend("w yaw"));
  // No direction confidences in this table: no confidence plot.
  EXPECT_FALSE(contains("Direction confidence of so"));
  // Estimators without weights get neither, nor one whose vision weights
  // are all NaN (no camera: the LiDAR carries it throughout).
  EXPECT_EQ(HtmlReportText(SampleReport(6.0)).find("Engines carrying"), std::string::npos);
  DiagnosticsTable& d = report.estimators[0].seeds[0].diagnostics;
  const int vision_x = d.Column("vision_weight_x");
  for (std::vector<double>& row : d.rows) row[static_cast<std::size_t>(vision_x)] = testing_support::kNaN;
  EXPECT_EQ(HtmlReportText(report).find("Engines carrying"), std::string::npos);
}

TEST(HtmlReportTest, ListsTheEngineSwitchesOfTheFirstSeed) {
  const std::string html = HtmlReportText(SampleReport(8.0));
  EXPECT_THAT(html, HasSubstr("<h3>Engine switches</h3>"));
  EXPECT_THAT(html, HasSubstr("<tr><td>so</td><td class=\"num\">2.50</td><td>vision</td><td>off</td>"
                              "<td>contribution at most 0.040 &lt; 0.10 for 3.0 s</td></tr>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num\">6.00</td><td>vision</td><td>on</td>"));
}

TEST(HtmlReportTest, LongTrajectoriesAreThinned) {
  // Seed 7 runs 60 s at 200 Hz: 12001 poses per line.
  RunReport report = SampleReport(1.0);
  report.truth[0] = testing_support::CircleTruth(60.0);
  report.estimators[0].seeds[0].estimate = testing_support::DriftingEstimate(report.truth[0], 0.01);
  report.estimators[1].seeds[0].estimate = testing_support::DriftingEstimate(report.truth[0], 0.2);
  report.estimators[0].seeds[0].diagnostics = testing_support::SampleDiagnostics(600.0);  // 6000 scans
  const std::string html = HtmlReportText(report);
  const std::vector<std::size_t> counts = PathPointCounts(html);
  ASSERT_EQ(counts.size(), 11u);  // truth + 2 estimates, 2 error lines, 6 confidences
  for (const std::size_t n : counts) {
    EXPECT_LE(n, kMaxPlotPoints);
    EXPECT_GE(n, kMaxPlotPoints / 2);
  }
  EXPECT_LT(html.size(), 300'000u);
}

TEST(HtmlReportTest, EscapesNamesAndSurvivesMissingData) {
  RunReport report = SampleReport(1.0);
  report.estimators[0].name = "so<v2>&co";
  report.estimators[1].seeds.clear();
  report.description = "<script>alert(1)</script>";
  const std::string html = HtmlReportText(report);
  EXPECT_THAT(html, HasSubstr("so&lt;v2&gt;&amp;co"));
  EXPECT_THAT(html, Not(HasSubstr("<script>")));
  EXPECT_THAT(html, HasSubstr("dr (no estimate)"));

  RunReport bare;
  bare.scenario_name = "bare";
  const std::string bare_html = HtmlReportText(bare);
  EXPECT_THAT(bare_html, HasSubstr("<span class=\"badge pass\">PASS</span>"));
  EXPECT_THAT(bare_html, HasSubstr("No trajectory was recorded."));
}

TEST(HtmlReportTest, DivergedEstimateIsClippedNotScaledTo) {
  RunReport report = SampleReport(1.0);
  report.truth[0] = testing_support::CircleTruth(40.0);  // 8 rad: the whole circle
  report.estimators[0].seeds[0].estimate = testing_support::DriftingEstimate(report.truth[0], 0.01);
  report.estimators[1].seeds[0].estimate = testing_support::DriftingEstimate(report.truth[0], 0.2);
  Trajectory& estimate = report.estimators[1].seeds[0].estimate;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (i > estimate.size() / 2) estimate[i].X_WB.translation() *= 1e6;  // runs away
    if (i % 100 == 7) estimate[i].X_WB.translation().x() = testing_support::kNaN;
  }
  const std::string html = HtmlReportText(report);
  const auto contains = [&](const std::string& text) {
    return html.find(text) != std::string::npos;
  };
  EXPECT_TRUE(contains("Estimates that leave the shown area are cut off at its edge."));
  // The truth is a circle of 10 m diameter: the error axis stops at 20 m.
  EXPECT_TRUE(contains("Errors above 20 m (twice the route's extent) are cut off at the top."));
  // Axes follow the truth, so no tick label reaches the runaway's scale.
  EXPECT_FALSE(contains("000</text>"));
  EXPECT_FALSE(contains("nan"));
  for (const std::size_t n : PathPointCounts(html)) EXPECT_GT(n, 0u);
}

TEST(HtmlReportTest, DeterministicFile) {
  const auto dir = FreshDir();
  WriteHtmlReport(dir / "a.html", SampleReport(3.0));
  WriteHtmlReport(dir / "b.html", SampleReport(3.0));
  EXPECT_EQ(ReadText(dir / "a.html"), ReadText(dir / "b.html"));
  EXPECT_EQ(ReadText(dir / "a.html"), HtmlReportText(SampleReport(3.0)));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.html.tmp"));
}

}  // namespace
}  // namespace gauntlet::reports
