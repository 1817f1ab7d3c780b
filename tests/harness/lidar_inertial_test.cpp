// The LiDAR-inertial odometry in the run loop (estimator/src/
// lidar_inertial_odometry.cpp, DESIGN §4): on a simulated VLP-16 drive it
// tracks the office loop where IMU dead reckoning drifts; with its
// adaptations switched off by parameters super_odometry is lio_no_adaptation
// byte for byte; a replay of the recorded run gives the live estimate and
// diagnostics; the per-scan diagnostics file has one row per delivered scan;
// the obscurant filter, scored with the ground-truth labels, removes the
// smoke and keeps the walls; the re-acquisition distance follows the path
// that vision carried alone; the corridor's confidences do not depend on
// where the world is placed; vision's switch works with a camera slower than
// the LiDAR; and the scenario loader rejects a LiDAR estimator without a
// LiDAR.
#include <unistd.h>

#include <cmath>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/time.h"
#include "gauntlet/estimator/lidar_preprocess.h"
#include "gauntlet/eval/diagnostics_metrics.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"
#include "gauntlet/reports/diagnostics_csv.h"
#include "gauntlet/reports/pcd.h"
#include "scenario_snippets.h"

namespace gauntlet::harness {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::ErrorOf;
using test::TheCatalog;

constexpr double kDurationS = 8.0;

// 8 s of the office's short loop with a VLP-16 (80 scans): the first leg of
// the main corridor and the start of the turn into the open plan.
Scenario OfficeDrive() {
  const std::string yaml = R"(
gauntlet: 1
name: lio_test
seed: 3
duration_s: 8
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
  - {name: so_off, type: super_odometry,
     params: {adaptive_feature_selection: false, adaptive_state_direction: false,
              obscurant_filter: false, adaptive_scale: false, vision: false, engine_selection: false,
              learned_inertial: false}}
  - {name: lio, type: lio_no_adaptation}
  - {name: dr, type: imu_dead_reckoning}
)";
  return ParseScenario(yaml, "lio_test.yaml", TheCatalog());
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

double Metric(const reports::RunReport& report, const std::string& estimator, const std::string& metric) {
  for (const auto& e : report.estimators) {
    if (e.name == estimator) return e.seeds.front().metrics.at(metric);
  }
  ADD_FAILURE() << "no estimator " << estimator;
  return NAN;
}

class LidarInertialRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::temp_directory_path() / ("gauntlet_lio_test." + std::to_string(getpid()));
    fs::remove_all(out_);
    RunOptions options;
    options.out_dir = out_.string();
    options.record = true;
    report_ = new reports::RunReport(RunScenario(OfficeDrive(), TheCatalog(), options));
  }
  static void TearDownTestSuite() {
    delete report_;
    fs::remove_all(out_);
  }
  static fs::path out_;
  static reports::RunReport* report_;
};
fs::path LidarInertialRunTest::out_;
reports::RunReport* LidarInertialRunTest::report_ = nullptr;

TEST_F(LidarInertialRunTest, TracksTheOfficeWhereDeadReckoningDrifts) {
  // Per scan, ~1500 point-to-plane residuals of 1.5 cm range noise fix the
  // pose to millimetres; over 8 s (about 6 m) a 5 cm bound leaves room for
  // the drift of an odometry (< 1 % of the distance). The dead reckoner's
  // error with this IMU is about 0.1 m after 8 s: the LiDAR must do at least
  // twice as well (measured: so 0.040 m, 0.027 m with weak_max_condition 0,
  // dr 0.096 m; the difference is four scans of the first second's
  // acceleration, where the forward axis is no longer handed to the IMU
  // because the scan's Gelfand matrix is well conditioned).
  const double so = Metric(*report_, "so", "ate_origin_rmse_m");
  const double lio = Metric(*report_, "lio", "ate_origin_rmse_m");
  const double dr = Metric(*report_, "dr", "ate_origin_rmse_m");
  RecordProperty("ate_so_m", std::to_string(so));
  RecordProperty("ate_lio_m", std::to_string(lio));
  RecordProperty("ate_dr_m", std::to_string(dr));
  EXPECT_LT(so, 0.05);
  EXPECT_LT(lio, 0.05);
  EXPECT_LT(so, dr / 2.0);
}

// Runs a scenario given as text, its outputs in a temporary folder that
// goes afterwards; `tag` names the folder (one per test and process).
reports::RunReport RunInline(const std::string& yaml, const std::string& tag) {
  const fs::path out = fs::temp_directory_path() / ("gauntlet_" + tag + "_test." + std::to_string(getpid()));
  fs::remove_all(out);
  RunOptions options;
  options.out_dir = out.string();
  reports::RunReport report = RunScenario(ParseScenario(yaml, tag + ".yaml", TheCatalog()), TheCatalog(), options);
  fs::remove_all(out);
  return report;
}

// The learned inertial engine through a 4 s LiDAR blackout (7-11 s) of
// the office drive: its 1 s windows get no learned update while the LiDAR
// is applied, full weight once the LiDAR is gone for a whole window, and
// none again once a whole window has the LiDAR back (the engine selection
// switches the LiDAR off in the blackout and on again 1 s after it ends);
// the switch is an event each way, and the online adaptation labels windows
// only while the LiDAR covers them.
TEST(LearnedInertialFusion, CarriesTheEstimateThroughALidarBlackoutAndAdaptsOnlyOutsideIt) {
  const std::string yaml = R"(
gauntlet: 1
name: learned_fusion_test
seed: 3
duration_s: 15
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry, params: {learned_min_windows: 2}}
degradations:
  - {type: lidar_blackout, name: blackout, from_s: 7, to_s: 11}
)";
  const reports::RunReport report = RunInline(yaml, "learned_fusion");
  const reports::EstimatorSeedResult& so = report.estimators.front().seeds.front();
  std::vector<std::pair<double, bool>> learned, lidar;
  for (const EngineEvent& e : so.engine_events) {
    (e.engine == "learned_imu" ? learned : lidar).push_back({ToSeconds(e.t), e.on});
  }
  // The LiDAR: off 3 s into the blackout, on 1 s after it.
  ASSERT_EQ(lidar.size(), 2u);
  EXPECT_NEAR(lidar[0].first, 10.0, 0.15);
  EXPECT_NEAR(lidar[1].first, 12.0, 0.15);
  const double lidar_back = lidar[1].first;
  // The learned engine: on at the end of the first window inside the
  // blackout (7-8 s), off at the end of the first window the LiDAR covered
  // more than half of.
  ASSERT_EQ(learned.size(), 2u);
  EXPECT_TRUE(learned[0].second);
  EXPECT_NEAR(learned[0].first, 8.0, 0.01);
  EXPECT_FALSE(learned[1].second);
  EXPECT_NEAR(learned[1].first, std::ceil(lidar_back + 0.5), 0.01);

  const DiagnosticsTable& d = so.diagnostics;
  const int weight = d.Column("learned_imu_weight_x"), steps = d.Column("learned_adaptation_steps");
  ASSERT_GE(weight, 0);
  double steps_after_7 = NAN, steps_at_12 = NAN;
  for (std::size_t r = 0; r < d.t.size(); ++r) {
    const double t = ToSeconds(d.t[r]);
    const double w = d.rows[r][static_cast<std::size_t>(weight)];
    // The latest window ended at the whole second before t.
    if (t > 3.05 && t < 6.95) {
      EXPECT_EQ(w, 0.0) << "t = " << t;
    }
    if (t > 9.05 && t < 11.95) {
      EXPECT_EQ(w, 1.0) << "t = " << t;
    }
    if (t > std::ceil(lidar_back) + 1.05) {
      EXPECT_EQ(w, 0.0) << "t = " << t;
    }
    if (std::abs(t - 7.5) < 0.051) steps_after_7 = d.rows[r][static_cast<std::size_t>(steps)];
    if (std::abs(t - 11.95) < 0.051) steps_at_12 = d.rows[r][static_cast<std::size_t>(steps)];
  }
  // Windows 2-7 s are labelled (the first straddles the static start): with
  // 2 needed, at least 4 steps by 7 s, and none in the blackout.
  EXPECT_GE(steps_after_7, 4.0);
  EXPECT_EQ(steps_at_12, steps_after_7);
}

// Engine selection with a camera slower than the LiDAR: a 5 Hz stereo pair
// and a 10 Hz VLP-16 leave every other scan period without a frame. Those
// periods are no sample for vision's switch, so the lights going out
// (1.5-2.5 s) switch vision off once and their return switches it on again
// (before, each empty period restarted the on-window and vision stayed off).
// Bounds: off no sooner than the 0.5 s window after the lights go out and
// within one more frame period and scan; on no sooner than the window after
// they return, and within 1.5 s more (auto-exposure settles first: the same
// drive with a 10 Hz camera comes back 0.9 s after the lights).
TEST(EngineSelectionTest, VisionComesBackOnWithACameraSlowerThanTheLidar) {
  const std::string yaml = R"(
gauntlet: 1
name: slow_camera_test
seed: 1
duration_s: 5
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
  camera: {preset: stereo_640x480, rate_hz: 5}
estimators:
  - {name: so, type: super_odometry, params: {engine_off_window_s: 0.5, engine_on_window_s: 0.5, learned_inertial: false}}
degradations:
  - {type: darkness, name: lights_out, from_s: 1.5, to_s: 2.5, level: 0}
)";
  const reports::RunReport report = RunInline(yaml, "slow_camera");
  const reports::EstimatorSeedResult& so = report.estimators.front().seeds.front();
  ASSERT_EQ(so.engine_events.size(), 2u);
  EXPECT_EQ(so.engine_events[0].engine, "vision");
  EXPECT_FALSE(so.engine_events[0].on);
  EXPECT_GE(ToSeconds(so.engine_events[0].t), 2.0);
  EXPECT_LE(ToSeconds(so.engine_events[0].t), 2.0 + 0.2 + 0.1 + 1e-9);
  EXPECT_EQ(so.engine_events[1].engine, "vision");
  EXPECT_TRUE(so.engine_events[1].on);
  EXPECT_GE(ToSeconds(so.engine_events[1].t), 3.0);
  EXPECT_LE(ToSeconds(so.engine_events[1].t), 4.5);
}

// Re-acquisition after vision carried the pose (estimator/src/
// lidar_inertial_odometry.cpp): through a 4 s LiDAR blackout (7-11 s) of
// the textured office with a stereo pair, the distance that widens the
// LiDAR's prior on its return is 0 while the LiDAR is applied, grows with
// the path driven since the LiDAR's last update while vision alone carries
// the pose, and is 0 again from the first LiDAR update after the blackout.
// The expectation is the true path length over the scan periods since that
// update in which vision applied a frame: vision's drift over the few
// metres of the blackout (≤ 3 % of the distance,
// docs/visual-odometry.md) and the scan-to-scan chords of a 1 m/s drive
// (≤ 0.1 % on the office's bends) stay within 5 % + 5 cm of it.
TEST(ReacquisitionTest, DistanceCarriedByVisionFollowsThePathAndResetsWithTheLidar) {
  const std::string yaml = R"(
gauntlet: 1
name: reacquisition_test
seed: 3
duration_s: 15
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
  camera: {preset: stereo_640x480, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry, params: {learned_inertial: false}}
degradations:
  - {type: lidar_blackout, name: blackout, from_s: 7, to_s: 11}
)";
  const reports::RunReport report = RunInline(yaml, "reacquisition");
  const reports::EstimatorSeedResult& so = report.estimators.front().seeds.front();
  const GroundTruthTrajectory& truth = report.truth.front();
  // The true path length from time a to time b (IMU-rate truth).
  const auto path_length = [&](double a, double b) {
    double s = 0.0;
    for (std::size_t k = 1; k < truth.size(); ++k) {
      const double t = ToSeconds(truth[k].t);
      if (t > a && t <= b) s += (truth[k].X_WB.translation() - truth[k - 1].X_WB.translation()).norm();
    }
    return s;
  };
  const DiagnosticsTable& d = so.diagnostics;
  const int carried = d.Column("reacquire_distance_m"), reg = d.Column("registration"),
            lidar_on = d.Column("lidar_on"), vision = d.Column("vision_applied");
  ASSERT_GE(carried, 0);
  ASSERT_GE(reg, 0);
  ASSERT_GE(lidar_on, 0);
  ASSERT_GE(vision, 0);
  const auto at = [&](std::size_t r, int c) { return d.rows[r][static_cast<std::size_t>(c)]; };
  double expected = 0.0, peak = 0.0;
  std::size_t carried_rows = 0;
  bool back = false;
  for (std::size_t r = 1; r < d.t.size(); ++r) {
    const double t = ToSeconds(d.t[r]);
    // The LiDAR is applied to a scan when it registers and the engine
    // selection had the LiDAR on as the scan came (its switch follows the
    // scan before).
    const bool lidar_applied = at(r, reg) == 0.0 && at(r - 1, lidar_on) == 1.0;
    if (t < 7.05 || back) {
      // Before the blackout (the scan ending at 7 s still holds the
      // LiDAR's returns), or after the LiDAR is back.
      EXPECT_EQ(at(r, carried), 0.0) << "t = " << t;
    } else if (lidar_applied) {
      // The LiDAR's first update after the blackout: the distance was
      // used for its prior and is reset.
      back = true;
      EXPECT_EQ(at(r, carried), 0.0) << "t = " << t;
    } else {
      // Vision carried this scan period when it applied a frame in it.
      if (at(r, vision) > 0.0) expected += path_length(ToSeconds(d.t[r - 1]), t);
      EXPECT_NEAR(at(r, carried), expected, 0.05 * expected + 0.05) << "t = " << t;
      peak = std::max(peak, at(r, carried));
      ++carried_rows;
    }
  }
  EXPECT_TRUE(back);
  // The blackout and the engine selection's 1 s before the LiDAR is on
  // again: about 5 s of scans, several metres of the route.
  EXPECT_GE(carried_rows, 40u);
  EXPECT_GT(peak, 2.0);
}

TEST_F(LidarInertialRunTest, AdaptationSwitchedOffIsTheBaselineByteForByte) {
  EXPECT_EQ(ReadFile(out_ / "estimate.so_off.tum"), ReadFile(out_ / "estimate.lio.tum"));
  EXPECT_EQ(ReadFile(out_ / "diagnostics.so_off.csv"), ReadFile(out_ / "diagnostics.lio.csv"));
  // The switches do something: the adaptive estimator differs.
  EXPECT_NE(ReadFile(out_ / "estimate.so.tum"), ReadFile(out_ / "estimate.lio.tum"));
}

TEST_F(LidarInertialRunTest, DiagnosticsHaveOneRowPerDeliveredScan) {
  const DiagnosticsTable d = reports::ReadDiagnosticsCsv(out_ / "diagnostics.so.csv");
  // Scans end every 0.1 s; the last one ends at 8 s, after the last IMU
  // sample (7.995 s), so 79 reach the estimator.
  EXPECT_EQ(d.rows.size(), 79u);
  for (const char* column : {"gamma_x", "gamma_yaw", "weak_x", "direction_prior_x", "num_plane",
                             "num_line", "num_point", "points_obscurant", "obscurant_fraction",
                             "registration", "bias_accel_z"}) {
    EXPECT_GE(d.Column(column), 0) << column;
  }
  // The scans that arrive within the static-initialisation window (0.5 s,
  // closed by the IMU sample at 0.5 s, which comes before the scan ending
  // then) only build the map (-1); every later one is registered (status 0,
  // ok). The drive starts in the office's 68 m main corridor, 3 m wide:
  // across it (y) and vertically (z) nothing may read weak. Along it (x)
  // and in roll (walls vote mostly for yaw) a few scans do
  // (docs/lidar-inertial-odometry.md).
  const int reg = d.Column("registration");
  for (std::size_t r = 0; r < 4; ++r) EXPECT_EQ(d.rows[r][static_cast<std::size_t>(reg)], -1.0) << "scan " << r;
  int flagged = 0;
  for (std::size_t r = 4; r < d.rows.size(); ++r) {
    EXPECT_EQ(d.rows[r][static_cast<std::size_t>(reg)], 0.0) << "scan " << r;
    for (int a = 1; a < 3; ++a) flagged += d.rows[r][static_cast<std::size_t>(d.Column("weak_x") + a)] > 0.0;
  }
  EXPECT_EQ(flagged, 0);
  const DiagnosticsTable timing = reports::ReadDiagnosticsCsv(out_ / "timing.so.csv");
  EXPECT_EQ(timing.rows.size(), d.rows.size());
  EXPECT_FALSE(fs::exists(out_ / "diagnostics.dr.csv"));  // no updates, no file
}

TEST_F(LidarInertialRunTest, ReplayGivesTheLiveEstimateAndDiagnostics) {
  RunOptions options;
  options.out_dir = (out_ / "replay").string();
  ReplayRun(out_.string(), TheCatalog(), {}, options);
  for (const char* f : {"estimate.so.tum", "estimate.lio.tum", "diagnostics.so.csv"}) {
    EXPECT_EQ(ReadFile(out_ / f), ReadFile(out_ / "replay" / f)) << f;
  }
  // A recording missing one scan is refused, naming the scan, rather than
  // replayed as if the LiDAR had skipped it.
  const fs::path copy = out_.parent_path() / (out_.filename().string() + "_gap");
  fs::remove_all(copy);
  fs::copy(out_, copy, fs::copy_options::recursive);
  fs::remove_all(copy / "replay");
  fs::remove(copy / "sensors" / "lidar0" / "100000000.pcd");
  options.out_dir = (copy / "replay").string();
  try {
    ReplayRun(copy.string(), TheCatalog(), {}, options);
    ADD_FAILURE() << "a recording without the scan at 0.1 s was replayed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("lacks the scan starting at 100000000 ns")) << e.what();
  }
  fs::remove_all(copy);
}

// The obscurant filter scored with the ground-truth labels of every return
// (issue figures: it removes ≥ 90 % of medium returns and ≤ 5 % of hard
// ones). Smoke of α = 2/m ramps in over 2 s and out over 2 s around the
// handheld OS1-64 in the calibration room, so the scans hold clear air,
// thin and dense smoke; the smoke at full density is that of
// scenarios/complete/smoke_room_lidar.yaml.
TEST(ObscurantFilterScoreTest, RemovesMediumReturnsAndKeepsHardOnes) {
  const std::string yaml = R"(
gauntlet: 1
name: obscurant_score
seed: 5
duration_s: 9
world: calibration_box
platform: handheld
route: center_hold
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: os1_64, rate_hz: 10}
estimators:
  - {name: dr, type: imu_dead_reckoning}
degradations:
  - {type: smoke, name: smoke, from_s: 1, to_s: 8, center_m: [0, 0, 1.5], size_m: [10, 6, 3],
     alpha_per_m: 2.0, ramp_in_s: 2, ramp_out_s: 2}
)";
  const fs::path out = fs::temp_directory_path() / ("gauntlet_obscurant_test." + std::to_string(getpid()));
  fs::remove_all(out);
  RunOptions options;
  options.out_dir = out.string();
  options.record = true;
  RunScenario(ParseScenario(yaml, "obscurant.yaml", TheCatalog()), TheCatalog(), options);
  const estimator::ObscurantFilterParams params;  // the estimator's defaults
  std::int64_t hard = 0, hard_removed = 0, medium = 0, medium_removed = 0;
  for (const auto& entry : fs::directory_iterator(out / "sensors" / "lidar0")) {
    const reports::PcdScan pcd = reports::ReadPcd(entry.path());
    for (std::size_t i = 0; i < pcd.labels.size(); ++i) {
      const bool removed = estimator::IsObscurantReturn(pcd.scan.points[i], params);
      if (pcd.labels[i] == 0) {
        ++hard;
        hard_removed += removed;
      } else if (pcd.labels[i] == 1) {
        ++medium;
        medium_removed += removed;
      }
    }
  }
  fs::remove_all(out);
  ASSERT_GT(medium, 100000);  // the smoke really returned
  ASSERT_GT(hard, 100000);    // and so did the walls
  const double medium_fraction = static_cast<double>(medium_removed) / static_cast<double>(medium);
  const double hard_fraction = static_cast<double>(hard_removed) / static_cast<double>(hard);
  RecordProperty("medium_removed", std::to_string(medium_fraction));
  RecordProperty("hard_removed", std::to_string(hard_fraction));
  EXPECT_GE(medium_fraction, 0.9);
  EXPECT_LE(hard_fraction, 0.05);
}

// Degeneracy detection does not depend on where the world is (issue
// check): long_corridor placed at yaw 0°, 45° and 90°, and offset by 1 km,
// gives the same mean confidences in the corridor (within 0.05) and flags
// the forward axis, which the robot drives along; the flags agree with the
// reference (noise-free Gelfand matrix, body axes) equally well at every
// placement (recall within 0.05; 0.77 over the run's first 20 s, where the
// start area's scans are already near-degenerate to the reference). Confidences are taken
// about the sensor in the body frame, so only the simulation's noise
// differs between placements (each placement moves every ray).
TEST(DirectionConfidencePlacementTest, CorridorReadsTheSameWhereverTheWorldIsPlaced) {
  // The corridor placed at yaw ψ (deg) and offset (x, y) m; the route is
  // given in the world frame, so it is placed with it.
  const auto confidences = [](double yaw_deg, double x, double y) {
    const double psi = yaw_deg * std::numbers::pi / 180.0;
    const std::string yaml = R"(
gauntlet: 1
name: placement
seed: 2
duration_s: 20
world: {name: long_corridor, yaw_deg: )" + std::to_string(yaw_deg) + ", offset_m: [" + std::to_string(x) + ", " +
                             std::to_string(y) + R"(, 0]}
platform: ugv
route: {type: line, start: [)" + std::to_string(x + 1.5 * std::cos(psi)) + ", " +
                             std::to_string(y + 1.5 * std::sin(psi)) + ", 0], heading_deg: " +
                             std::to_string(yaw_deg) + R"(, length_m: 317, speed_mps: 3}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
)";
    const reports::RunReport report = RunScenario(ParseScenario(yaml, "placement.yaml", TheCatalog()),
                                                  TheCatalog(), RunOptions{});
    // From 8 s on the robot is past the furnished start area (x > 12 m).
    auto m = eval::DiagnosticsMetrics(report.estimators.front().seeds.front().diagnostics,
                                      {{FromSeconds(8.0), FromSeconds(20.0)}});
    // The reference (the noise-free Gelfand matrix, in body axes) over the
    // whole run, wherever the world is.
    m["whole_run_flag_recall"] = report.estimators.front().seeds.front().metrics.at("flag_recall");
    return m;
  };
  const auto reference = confidences(0.0, 0.0, 0.0);
  EXPECT_GE(reference.at("weak_fraction_x"), 0.9);
  EXPECT_LT(reference.at("confidence_x"), 0.05);
  struct Placement {
    double yaw_deg, x, y;
  };
  for (const Placement& p : {Placement{45, 0, 0}, Placement{90, 0, 0}, Placement{0, 1000, 0},
                             Placement{45, 700, -700}}) {
    const auto m = confidences(p.yaw_deg, p.x, p.y);
    const std::string where = "yaw " + std::to_string(p.yaw_deg) + ", offset " + std::to_string(p.x) + ", " +
                              std::to_string(p.y);
    for (const char* axis : {"x", "y", "z", "roll", "pitch", "yaw"}) {
      const std::string name = std::string("confidence_") + axis;
      EXPECT_NEAR(m.at(name), reference.at(name), 0.05) << where << ": " << name;
    }
    EXPECT_GE(m.at("weak_fraction_x"), 0.9) << where;
    EXPECT_EQ(m.at("weak_fraction_y"), 0.0) << where;
    EXPECT_NEAR(m.at("whole_run_flag_recall"), reference.at("whole_run_flag_recall"), 0.05) << where;
  }
}

TEST(LidarInertialScenarioTest, NeedsALidarAndNamesOnlyOneThatExistsAndAKnownVote) {
  // A body's first line is line 7 of s.yaml (scenario_snippets.h).
  const std::string no_lidar = ErrorOf("estimators:\n  - {name: so, type: super_odometry}\n");
  EXPECT_THAT(no_lidar, HasSubstr("s.yaml:8:"));
  EXPECT_THAT(no_lidar, HasSubstr("estimators[0].type"));
  EXPECT_THAT(no_lidar, HasSubstr("registers LiDAR scans: the scenario needs sensors.lidar"));

  const std::string lidar = "sensors:\n  lidar: {preset: vlp16}\nestimators:\n";
  const std::string unknown =
      ErrorOf(lidar + "  - {name: so, type: lio_no_adaptation, params: {lidar: lidar7}}\n");
  EXPECT_THAT(unknown, HasSubstr("estimators[0].params.lidar = lidar7"));
  EXPECT_THAT(unknown, HasSubstr("no such LiDAR; valid: lidar0"));

  const std::string vote =
      ErrorOf(lidar + "  - {name: so, type: super_odometry, params: {direction_vote: majority}}\n");
  EXPECT_THAT(vote, HasSubstr("s.yaml:10:"));
  EXPECT_THAT(vote, HasSubstr("estimators[0].params.direction_vote = majority"));
  EXPECT_THAT(vote, HasSubstr("unknown choice; valid: soft, per_group, six_way"));
}

}  // namespace
}  // namespace gauntlet::harness
