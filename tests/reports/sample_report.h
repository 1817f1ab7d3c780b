// A small RunReport shared by the reports tests: two estimators over three
// seeds on a circular route, a degradation and a zone on the timeline.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/time.h"
#include "gauntlet/reports/run_report.h"

namespace gauntlet::reports::testing_support {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A fresh, empty directory under the test temp dir, named after the test.
inline std::filesystem::path FreshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) /
      (std::string("gauntlet_reports_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The whole content of a file.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Ground truth on a circle of radius 5 m at 200 Hz for `seconds`.
inline GroundTruthTrajectory CircleTruth(double seconds) {
  GroundTruthTrajectory truth;
  const Timestamp period = PeriodFromRate(200.0);
  for (Timestamp t = 0; t <= FromSeconds(seconds); t += period) {
    const double a = 0.2 * ToSeconds(t);
    GroundTruthState s;
    s.t = t;
    s.X_WB = MakePose(RotZ(a + std::numbers::pi / 2),
                      Eigen::Vector3d(5 * std::cos(a), 5 * std::sin(a), 1.0));
    truth.push_back(s);
  }
  return truth;
}

// The truth with a position error growing linearly at `drift_m_per_s` along x.
inline Trajectory DriftingEstimate(const GroundTruthTrajectory& truth, double drift_m_per_s) {
  Trajectory estimate;
  for (const GroundTruthState& g : truth) {
    StateEstimate s;
    s.t = g.t;
    s.X_WB = g.X_WB;
    s.X_WB.translation().x() += drift_m_per_s * ToSeconds(g.t);
    s.status = EstimatorStatus::kOk;
    estimate.push_back(s);
  }
  return estimate;
}

// Per-scan diagnostics of a LiDAR estimator at 10 Hz over `seconds`: γ_x
// falls from 1 to 0 halfway (a corridor), the other axes stay at 1.
inline DiagnosticsTable SampleDiagnostics(double seconds) {
  DiagnosticsTable d;
  d.columns = {"gamma_x", "gamma_y", "gamma_z", "gamma_roll", "gamma_pitch", "gamma_yaw", "weak_x"};
  for (int k = 1; k <= static_cast<int>(seconds * 10.0); ++k) {
    const bool corridor = k > static_cast<int>(seconds * 5.0);
    d.Add(FromSeconds(0.1 * k), {corridor ? 0.0 : 1.0, 1, 1, 1, 1, 1, corridor ? 1.0 : 0.0});
  }
  return d;
}

// Per-scan diagnostics of an estimator with engine selection at 10 Hz over
// `seconds`, in thirds: the LiDAR carries every axis; then vision carries x
// (weight 0.9) and the LiDAR the rest; then both engines are off.
inline DiagnosticsTable SampleEngineDiagnostics(double seconds) {
  DiagnosticsTable d;
  d.columns = {"lidar_on", "vision_on"};
  for (const char* e : {"lidar_weight_", "vision_weight_"}) {
    for (const char* a : {"x", "y", "z", "roll", "pitch", "yaw"}) d.columns.push_back(std::string(e) + a);
  }
  const int n = static_cast<int>(seconds * 10.0);
  for (int k = 1; k <= n; ++k) {
    const int third = 3 * (k - 1) / n;
    const double vx = third == 0 ? 0.2 : 0.9;
    const double on = third == 2 ? 0.0 : 1.0;
    d.Add(FromSeconds(0.1 * k), {on, on, 1 - vx, 0.9, 0.9, 0.9, 0.9, 0.9, vx, 0.1, 0.1, 0.1, 0.1, 0.1});
  }
  return d;
}

// Seeds 7, 8, 9; estimators "so" (super_odometry, with per-scan
// diagnostics) and "dr" (imu_dead_reckoning, without).
// ate_rmse_m of "so" is 0.3, 0.1, 0.2 over the seeds (median 0.2, p90 0.28,
// max 0.3); nees of "so" is NaN for seed 8.
inline RunReport SampleReport(double seconds = 10.0) {
  RunReport report;
  report.scenario_name = "smoke_corridor";
  report.scenario_file = "scenarios/complete/smoke_corridor.yaml";
  report.description = "Dense smoke in a corridor; the IMU must carry the estimate.";
  report.seeds = {7, 8, 9};
  report.config = {{"name", "smoke_corridor"},
                   {"estimators", {{{"name", "so"}, {"type", "super_odometry"}}}},
                   {"sensors", {{"imu", {{"rate_hz", 200}}}}}};
  report.timing = {12.5, 30.0};
  for (std::size_t i = 0; i < report.seeds.size(); ++i)
    report.truth.push_back(CircleTruth(seconds));
  const double so_ate[3] = {0.3, 0.1, 0.2};
  const double so_nees[3] = {5.5, kNaN, 6.5};
  EstimatorResult so{"so", "super_odometry", {}};
  EstimatorResult dr{"dr", "imu_dead_reckoning", {}};
  for (std::size_t i = 0; i < report.seeds.size(); ++i) {
    so.seeds.push_back(
        {report.seeds[i],
         {{"ate_rmse_m", so_ate[i]}, {"endpoint_drift_pct", 0.5}, {"nees", so_nees[i]}},
         DriftingEstimate(report.truth[i], 0.01), SampleDiagnostics(seconds), {}, true,
         i == 0 ? std::vector<EngineEvent>{{FromSeconds(2.5), "vision", false, "contribution at most 0.040 < 0.10 for 3.0 s"},
                                           {FromSeconds(6.0), "vision", true, "contribution at least 0.300 >= 0.10 for 1.0 s"}}
                : std::vector<EngineEvent>{}});
    dr.seeds.push_back(
        {report.seeds[i],
         {{"ate_rmse_m", 2.0 + static_cast<double>(i)}, {"endpoint_drift_pct", 10.0}},
         DriftingEstimate(report.truth[i], 0.2), {}, {}, false, {}});
  }
  report.estimators = {so, dr};
  report.assertions = {
      {"ate_rmse_m[so] <= 0.5 (median)", "ate_rmse_m", "so", "max", 0.2, 0.5, true, ""},
      {"ate_rmse_m[dr] <= 1.0 (median)", "ate_rmse_m", "dr", "max", 3.0, 1.0, false,
       "ate_rmse_m[dr] = 3 > 1"},
      {"endpoint_drift_pct[so] <= 1 (median)", "endpoint_drift_pct", "so", "max", 0.5, 1.0, true,
       ""},
  };
  report.timeline = {{"smoke", "smoke", 2.0, 4.0}, {"corridor", "zone", 1.0, 3.0}};
  report.metric_definitions = {
      {"ate_rmse_m", "RMSE of position error after SE(3) Umeyama alignment, m."},
      {"endpoint_drift_pct", "End-point position error as % of distance travelled."},
      {"nees", "Mean NEES of the pose error against the reported covariance."}};
  return report;
}

}  // namespace gauntlet::reports::testing_support
