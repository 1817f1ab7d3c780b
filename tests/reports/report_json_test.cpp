// Tests for reports/src/report_json.cpp
#include "gauntlet/reports/report_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "sample_report.h"

namespace gauntlet::reports {
namespace {

using nlohmann::json;
using testing_support::FreshDir;
using testing_support::kNaN;
using testing_support::ReadText;
using testing_support::SampleReport;

TEST(ReportJsonTest, HasEverySchemaField) {
  const json j = ToJson(SampleReport(2.0));
  for (const char* key :
       {"schema", "scenario", "scenario_file", "description", "seed", "seeds", "passed", "config",
        "timing", "assertions", "estimators", "timeline", "metric_definitions"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["schema"], "gauntlet.report/1");
  EXPECT_EQ(j["scenario"], "smoke_corridor");
  EXPECT_EQ(j["scenario_file"], "scenarios/complete/smoke_corridor.yaml");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["seeds"], json({7, 8, 9}));
  EXPECT_EQ(j["passed"], false);  // the "dr" assertion fails
  EXPECT_EQ(j["config"]["sensors"]["imu"]["rate_hz"], 200);
  EXPECT_EQ(j["timing"]["wall_s"], 12.5);
  EXPECT_EQ(j["timing"]["sim_s"], 30.0);
  EXPECT_EQ(j["timing"]["realtime_factor"], 2.4);
  ASSERT_EQ(j["assertions"].size(), 3u);
  const json& failed = j["assertions"][1];
  EXPECT_EQ(failed["expression"], "ate_rmse_m[dr] <= 1.0 (median)");
  EXPECT_EQ(failed["metric"], "ate_rmse_m");
  EXPECT_EQ(failed["estimator"], "dr");
  EXPECT_EQ(failed["comparison"], "max");
  EXPECT_EQ(failed["value"], 3.0);
  EXPECT_EQ(failed["bound"], 1.0);
  EXPECT_EQ(failed["passed"], false);
  EXPECT_EQ(failed["message"], "ate_rmse_m[dr] = 3 > 1");
  EXPECT_EQ(j["estimators"]["so"]["type"], "super_odometry");
  EXPECT_EQ(j["estimators"]["dr"]["type"], "imu_dead_reckoning");
  EXPECT_EQ(j["timeline"][0],
            json({{"label", "smoke"}, {"kind", "smoke"}, {"from_s", 2.0}, {"to_s", 4.0}}));
  EXPECT_EQ(j["metric_definitions"]["ate_rmse_m"],
            "RMSE of position error after SE(3) Umeyama alignment, m.");
}

TEST(ReportJsonTest, MetricsAreMediansOverSeeds) {
  const json so = ToJson(SampleReport(2.0))["estimators"]["so"];
  // ate_rmse_m over seeds 7, 8, 9 is 0.3, 0.1, 0.2: sorted 0.1, 0.2, 0.3, so
  // the median is 0.2; p90 at h = (3 - 1) 0.9 = 1.8 is 0.2 + 0.8 (0.3 - 0.2).
  EXPECT_DOUBLE_EQ(so["metrics"]["ate_rmse_m"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(so["metric_stats"]["ate_rmse_m"]["median"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(so["metric_stats"]["ate_rmse_m"]["p90"].get<double>(), 0.28);
  EXPECT_DOUBLE_EQ(so["metric_stats"]["ate_rmse_m"]["max"].get<double>(), 0.3);
  EXPECT_EQ(so["metrics_by_seed"]["7"]["ate_rmse_m"], 0.3);
  EXPECT_EQ(so["metrics_by_seed"]["8"]["ate_rmse_m"], 0.1);
  EXPECT_EQ(so["metrics_by_seed"]["9"]["ate_rmse_m"], 0.2);
  const json dr = ToJson(SampleReport(2.0))["estimators"]["dr"];
  EXPECT_DOUBLE_EQ(dr["metrics"]["ate_rmse_m"].get<double>(), 3.0);  // 2, 3, 4
}

TEST(ReportJsonTest, CountsTheStatusOfEveryEstimate) {
  const RunReport report = SampleReport();
  const nlohmann::json j = ToJson(report);
  const auto& counts = j["estimators"]["so"]["status_counts_by_seed"]["7"];
  // Every sample estimate is kOk: one per truth sample.
  EXPECT_EQ(counts["ok"].get<std::size_t>(), report.truth[0].size());
  EXPECT_EQ(counts["not_initialized"].get<std::size_t>(), 0u);
  EXPECT_EQ(counts["degraded"].get<std::size_t>(), 0u);
  EXPECT_EQ(counts["diverged"].get<std::size_t>(), 0u);
}

TEST(ReportJsonTest, ListsTheEngineSwitchesOfEverySeed) {
  const RunReport report = SampleReport();
  const nlohmann::json j = ToJson(report);
  const auto& events = j["estimators"]["so"]["engine_events_by_seed"];
  const std::string first = std::to_string(report.seeds[0]);
  ASSERT_EQ(events[first].size(), 2u);
  EXPECT_DOUBLE_EQ(events[first][0]["t_s"].get<double>(), 2.5);
  EXPECT_EQ(events[first][0]["engine"], "vision");
  EXPECT_EQ(events[first][0]["switch"], "off");
  EXPECT_EQ(events[first][1]["switch"], "on");
  EXPECT_EQ(events[first][1]["reason"], "contribution at least 0.300 >= 0.10 for 1.0 s");
  EXPECT_TRUE(events[std::to_string(report.seeds[1])].empty());
  EXPECT_FALSE(j["estimators"]["dr"].contains("engine_events_by_seed"));  // no engine selection
}

TEST(ReportJsonTest, NaNBecomesNull) {
  RunReport report = SampleReport(2.0);
  report.assertions[0].value = kNaN;
  const json j = ToJson(report);
  EXPECT_TRUE(j["assertions"][0]["value"].is_null());
  // nees is NaN for seed 8: null there, and null over seeds since a seed
  // without a value cannot give a median.
  const json& so = j["estimators"]["so"];
  EXPECT_TRUE(so["metrics_by_seed"]["8"]["nees"].is_null());
  EXPECT_EQ(so["metrics_by_seed"]["7"]["nees"], 5.5);
  EXPECT_TRUE(so["metrics"]["nees"].is_null());
  EXPECT_TRUE(so["metric_stats"]["nees"]["p90"].is_null());
  // The text is valid JSON and spells null.
  const std::string text = ReportJsonText(report);
  EXPECT_THAT(text, ::testing::HasSubstr("\"value\": null"));
  EXPECT_THAT(text, ::testing::Not(::testing::HasSubstr("NaN")));
  EXPECT_TRUE(json::accept(text));
}

TEST(ReportJsonTest, FileIsDeterministicIndentedAndAtomic) {
  const auto dir = FreshDir();
  WriteReportJson(dir / "a" / "report.json", SampleReport(2.0));
  WriteReportJson(dir / "b" / "report.json", SampleReport(2.0));
  const std::string text = ReadText(dir / "a" / "report.json");
  EXPECT_EQ(text, ReadText(dir / "b" / "report.json"));
  EXPECT_EQ(text, ReportJsonText(SampleReport(2.0)));
  EXPECT_FALSE(std::filesystem::exists(dir / "a" / "report.json.tmp"));
  EXPECT_EQ(text.substr(0, 20), "{\n  \"assertions\": [\n");  // sorted keys, 2-space indent
  EXPECT_EQ(text.back(), '\n');
}

TEST(ReportJsonTest, DuplicateEstimatorNamesThrow) {
  RunReport report = SampleReport(1.0);
  report.estimators[1].name = "so";
  try {
    ToJson(report);
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("estimator name 'so' appears twice"));
  }
}

TEST(ReportJsonTest, RunWithoutSeedsHasNullSeed) {
  RunReport report;
  report.scenario_name = "empty";
  const json j = ToJson(report);
  EXPECT_TRUE(j["seed"].is_null());
  EXPECT_EQ(j["passed"], true);
  EXPECT_TRUE(j["estimators"].is_object());
  EXPECT_TRUE(j["assertions"].is_array());
}

}  // namespace
}  // namespace gauntlet::reports
