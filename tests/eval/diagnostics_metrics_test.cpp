// Tests for eval/src/diagnostics_metrics.cpp against hand-computed values on
// a small table: means over registered updates only, flags, the latency
// from the window's start, and NaN where nothing is known.
#include "gauntlet/eval/diagnostics_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gauntlet::eval {
namespace {

// Five updates at 1 … 5 s. Update 1 is not registered (-1, NaN γ); updates
// 3 and 4 flag x. Columns: γ ×6, weak ×6, registration, obscurant_fraction.
DiagnosticsTable Table() {
  DiagnosticsTable t;
  for (const char* p : {"gamma_", "weak_"}) {
    for (const char* a : {"x", "y", "z", "roll", "pitch", "yaw"}) t.columns.push_back(std::string(p) + a);
  }
  t.columns.push_back("registration");
  t.columns.push_back("obscurant_fraction");
  const double nan = std::nan("");
  t.Add(FromSeconds(1.0), {nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, -1, 0.5});
  t.Add(FromSeconds(2.0), {0.8, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0.0});
  t.Add(FromSeconds(3.0), {0.05, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0.0});
  t.Add(FromSeconds(4.0), {0.0, 1, 1, 1, 1, 0.5, 1, 0, 0, 0, 0, 0, 0, 0.1});
  t.Add(FromSeconds(5.0), {0.6, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0.0});
  return t;
}

TEST(DiagnosticsMetricsTest, WholeRunMeansOverRegisteredUpdates) {
  const auto m = DiagnosticsMetrics(Table(), {});
  EXPECT_DOUBLE_EQ(m.at("confidence_x"), (0.8 + 0.05 + 0.0 + 0.6) / 4.0);
  EXPECT_DOUBLE_EQ(m.at("confidence_yaw"), (1 + 1 + 0.5 + 1) / 4.0);
  EXPECT_DOUBLE_EQ(m.at("weak_fraction_x"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("weak_fraction_y"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("weak_fraction"), 0.5);
  // From the first update (1 s) to the first flag (3 s).
  EXPECT_DOUBLE_EQ(m.at("flag_latency_x_s"), 2.0);
  EXPECT_TRUE(std::isnan(m.at("flag_latency_y_s")));
  // Every update counts for the obscurant fraction: (0.5 + 0.1) / 5.
  EXPECT_DOUBLE_EQ(m.at("obscurant_fraction"), 0.12);
}

TEST(DiagnosticsMetricsTest, WindowSelectsUpdatesAndSetsTheLatencyOrigin) {
  const auto m = DiagnosticsMetrics(Table(), {{FromSeconds(2.5), FromSeconds(4.0)}});
  EXPECT_DOUBLE_EQ(m.at("confidence_x"), 0.025);
  EXPECT_DOUBLE_EQ(m.at("weak_fraction_x"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("flag_latency_x_s"), 0.5);  // 3.0 − 2.5
  const auto none = DiagnosticsMetrics(Table(), {{FromSeconds(10.0), FromSeconds(11.0)}});
  EXPECT_TRUE(std::isnan(none.at("confidence_x")));
  EXPECT_TRUE(std::isnan(none.at("obscurant_fraction")));
}

// The reference of the five updates (weak_<axis> per scan): x weak at 3 s
// and 5 s, y at 4 s; stamped 0.5 ms off the updates (within the 1 ms
// pairing), and a row at 2.1 s pairing with nothing. Registered updates
// 2-5 flag x at 3 s and 4 s: pairs flagged 2, weak 3, both 1 (x at 3 s).
DiagnosticsTable Reference() {
  DiagnosticsTable t;
  for (const char* a : {"x", "y", "z", "roll", "pitch", "yaw"}) t.columns.push_back(std::string("weak_") + a);
  const Timestamp half_ms = 500'000;
  t.Add(FromSeconds(2.0) + half_ms, {0, 0, 0, 0, 0, 0});
  t.Add(FromSeconds(2.1), {1, 1, 1, 1, 1, 1});
  t.Add(FromSeconds(3.0) - half_ms, {1, 0, 0, 0, 0, 0});
  t.Add(FromSeconds(4.0) + half_ms, {0, 1, 0, 0, 0, 0});
  t.Add(FromSeconds(5.0), {1, 0, 0, 0, 0, 0});
  return t;
}

TEST(DiagnosticsMetricsTest, FlagsAgainstTheReference) {
  const DiagnosticsTable reference = Reference();
  const auto m = DiagnosticsMetrics(Table(), {}, &reference);
  EXPECT_DOUBLE_EQ(m.at("flag_precision"), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(m.at("flag_recall"), 1.0 / 3.0);
  // In [2.5, 3.5] s only the update at 3 s: flagged and weak along x.
  const auto w = DiagnosticsMetrics(Table(), {{FromSeconds(2.5), FromSeconds(3.5)}}, &reference);
  EXPECT_DOUBLE_EQ(w.at("flag_precision"), 1.0);
  EXPECT_DOUBLE_EQ(w.at("flag_recall"), 1.0);
  // At 2 s nothing is flagged or weak: both undefined.
  const auto none = DiagnosticsMetrics(Table(), {{FromSeconds(1.5), FromSeconds(2.5)}}, &reference);
  EXPECT_TRUE(std::isnan(none.at("flag_precision")));
  EXPECT_TRUE(std::isnan(none.at("flag_recall")));
  // Without a reference, or with rows farther than 1 ms from every update.
  EXPECT_TRUE(std::isnan(DiagnosticsMetrics(Table(), {}).at("flag_recall")));
  DiagnosticsTable late = reference;
  for (Timestamp& t : late.t) t += 2'000'000;
  EXPECT_TRUE(std::isnan(DiagnosticsMetrics(Table(), {}, &late).at("flag_precision")));
}

// The engines' weights are plain means over the updates in the window that
// carry a value, registered or not (the engine selection reports a weight
// for every scan); a NaN (no camera) is skipped; no column gives NaN.
TEST(DiagnosticsMetricsTest, EngineWeightsAreMeansOfTheirColumns) {
  DiagnosticsTable t;
  for (const char* e : {"lidar_weight_", "vision_weight_"}) {
    for (const char* a : {"x", "y", "z", "roll", "pitch", "yaw"}) t.columns.push_back(std::string(e) + a);
  }
  const double nan = std::nan("");
  t.Add(FromSeconds(1.0), {0.2, 1, 1, 1, 1, 1, 0.8, 0, 0, 0, 0, 0});
  t.Add(FromSeconds(2.0), {0.4, 1, 1, 1, 1, 0.5, 0.6, 0, 0, 0, 0, 0.5});
  t.Add(FromSeconds(3.0), {1.0, 1, 1, 1, 1, 1, nan, nan, nan, nan, nan, nan});
  const auto m = DiagnosticsMetrics(t, {});
  EXPECT_DOUBLE_EQ(m.at("lidar_weight_x"), (0.2 + 0.4 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(m.at("lidar_weight_yaw"), (1 + 0.5 + 1) / 3.0);
  EXPECT_DOUBLE_EQ(m.at("vision_weight_x"), 0.7);  // the NaN at 3 s is left out
  EXPECT_DOUBLE_EQ(m.at("vision_weight_yaw"), 0.25);
  const auto w = DiagnosticsMetrics(t, {{FromSeconds(1.5), FromSeconds(3.0)}});
  EXPECT_DOUBLE_EQ(w.at("lidar_weight_x"), 0.7);
  EXPECT_DOUBLE_EQ(w.at("vision_weight_x"), 0.6);
  const auto late = DiagnosticsMetrics(t, {{FromSeconds(2.5), FromSeconds(3.5)}});
  EXPECT_TRUE(std::isnan(late.at("vision_weight_x")));
  // The confidences' columns are absent: those metrics are NaN.
  EXPECT_TRUE(std::isnan(m.at("confidence_x")));
  EXPECT_TRUE(std::isnan(DiagnosticsMetrics(Table(), {}).at("vision_weight_x")));
}

TEST(DiagnosticsMetricsTest, TableWithoutConfidencesGivesNaN) {
  DiagnosticsTable t;
  t.columns = {"something"};
  t.Add(0, {1.0});
  for (const auto& [name, value] : DiagnosticsMetrics(t, {})) EXPECT_TRUE(std::isnan(value)) << name;
  EXPECT_EQ(DiagnosticsMetrics(t, {}).size(), DiagnosticsMetricNames().size());
  EXPECT_EQ(DiagnosticsMetricDefinitions().size(), DiagnosticsMetricNames().size());
}

}  // namespace
}  // namespace gauntlet::eval
