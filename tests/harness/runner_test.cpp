// Tests for harness/src/runner.cpp
//
// Determinism (DESIGN §1): the same scenario and seed give byte-identical
// outputs whatever the thread count; each noise stream is keyed by (seed,
// sensor name, stream), so adding a sensor changes no other sensor's samples;
// and a recorded run replayed gives the live estimate byte for byte.
//
// Scenarios are written inline: 5 s drives on the calibration room's circle,
// well under a second each. report.json is compared without its `timing`
// object, the one output that holds wall-clock time by design; every other
// file must match byte for byte.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gauntlet/core/error.h"
#include "gauntlet/core/time.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"
#include "gauntlet/reports/pcd.h"
#include "gauntlet/sensors/imu_model.h"

namespace gauntlet::harness {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;

const Catalog& TheCatalog() {
  static const Catalog catalog = BuildCatalog();
  return catalog;
}

// A 5 s drive with two estimators (two estimate streams), an IMU with a
// turn-on bias on top of the preset and a vibration event that rescales the
// noise mid-run, so every random stream the run loop touches is exercised.
Scenario ShortScenario(int seeds) {
  const std::string yaml = R"(
gauntlet: 1
name: runner_test
seed: 11
seeds: )" + std::to_string(seeds) + R"(
duration_s: 5
world: calibration_box
platform: ugv
route: circle
sensors:
  imu: {preset: adis16448, rate_hz: 200, gyro_turn_on_bias: 1.0e-3, accel_turn_on_bias: 1.0e-2}
estimators:
  - {name: dr, type: imu_dead_reckoning}
  - {name: dr2, type: imu_dead_reckoning}
degradations:
  - {type: imu_noise_scale, name: shake, from_s: 2, to_s: 3, factor: 4}
expect:
  - {metric: ate_origin_rmse_m, max: 1.0}
  - {metric: rpe_trans_m_per_s, max: 1.0, window: {during: shake}}
)";
  return ParseScenario(yaml, "runner_test.yaml", TheCatalog());
}

// Gives each test its own output folder under the system temp folder,
// removed after a passing test and kept for inspection after a failing one.
class OutputTest : public ::testing::Test {
 protected:
  OutputTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / ("gauntlet_runner_test." + std::to_string(getpid()) + "." +
                                         info->test_suite_name() + "." + info->name());
    fs::remove_all(root_);
  }
  ~OutputTest() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  // A fresh folder for one run's outputs.
  fs::path OutDir(const std::string& label) const { return root_ / label; }

 private:
  fs::path root_;
};
class RunScenarioTest : public OutputTest {};
class ReplayRunTest : public OutputTest {};

RunOptions Options(const fs::path& out_dir, int threads = 1, bool record = true) {
  RunOptions options;
  options.out_dir = out_dir.string();
  options.threads = threads;
  options.record = record;
  return options;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every regular file under dir, relative to it, sorted.
std::vector<std::string> FilesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), dir).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// "" when equal, else where the texts first differ (line and both lines).
std::string FirstDifference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const std::size_t line_start = a.rfind('\n', i == 0 ? 0 : i - 1);
  const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
  const auto line_of = [&](const std::string& s) { return s.substr(from, s.find('\n', from) - from); };
  const auto line = std::count(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(from), '\n') + 1;
  return "first difference at byte " + std::to_string(i) + ", line " + std::to_string(line) +
         ":\n  " + line_of(a) + "\n  " + line_of(b);
}

// report.json without its `timing` object (wall-clock time by nature).
std::string ReportWithoutTiming(const fs::path& path) {
  json report = json::parse(ReadFile(path));
  EXPECT_TRUE(report.contains("timing")) << path;
  report.erase("timing");
  return report.dump(2);
}

// The two output trees hold the same files with the same bytes, report.json
// compared without `timing`. junit.xml and report.html are left to
// ReportsCarryNoWallClockTime, which compares them byte for byte.
void ExpectSameDataOutputs(const fs::path& a, const fs::path& b) {
  const auto files = FilesUnder(a);
  ASSERT_EQ(files, FilesUnder(b));
  for (const auto& file : files) {
    const std::string name = fs::path(file).filename().string();
    if (name == "junit.xml" || name == "report.html") continue;
    if (name == "report.json") {
      EXPECT_EQ(FirstDifference(ReportWithoutTiming(a / file), ReportWithoutTiming(b / file)), "")
          << file;
    } else {
      EXPECT_EQ(FirstDifference(ReadFile(a / file), ReadFile(b / file)), "") << file;
    }
  }
}

TEST_F(RunScenarioTest, SameSeedGivesIdenticalOutputs) {
  const Scenario scenario = ShortScenario(1);
  const fs::path a = OutDir("a"), b = OutDir("b");
  RunScenario(scenario, TheCatalog(), Options(a));
  RunScenario(scenario, TheCatalog(), Options(b));

  // The outputs DESIGN §6 lists, so an empty folder cannot pass.
  const auto files = FilesUnder(a);
  for (const char* f : {"groundtruth.tum", "estimate.dr.tum", "estimate.dr2.tum", "junit.xml",
                        "report.html", "report.json", "sensors/imu0.csv"}) {
    EXPECT_THAT(files, ::testing::Contains(f));
  }
  ExpectSameDataOutputs(a, b);
}

TEST_F(RunScenarioTest, ThreadCountChangesNoOutput) {
  const Scenario scenario = ShortScenario(3);
  const fs::path one = OutDir("threads1"), two = OutDir("threads2");
  RunScenario(scenario, TheCatalog(), Options(one, 1));
  RunScenario(scenario, TheCatalog(), Options(two, 2));

  // Seeds 11, 12, 13: the first at the top, the others under seeds/<seed>/.
  for (const char* dir : {"", "seeds/12/", "seeds/13/"}) {
    EXPECT_TRUE(fs::exists(one / (std::string(dir) + "estimate.dr.tum"))) << dir;
  }
  // The seeds really differ, so identical trees are not identical by accident.
  EXPECT_NE(ReadFile(one / "estimate.dr.tum"), ReadFile(one / "seeds/12/estimate.dr.tum"));
  EXPECT_NE(ReadFile(one / "seeds/12/estimate.dr.tum"), ReadFile(one / "seeds/13/estimate.dr.tum"));
  ExpectSameDataOutputs(one, two);
}

// DESIGN §1: "byte-identical outputs" covers the CI and HTML reports too;
// wall-clock time belongs in report.json's `timing` only.
TEST_F(RunScenarioTest, ReportsCarryNoWallClockTime) {
  const Scenario scenario = ShortScenario(1);
  const fs::path a = OutDir("a"), b = OutDir("b");
  RunScenario(scenario, TheCatalog(), Options(a, 1, false));
  RunScenario(scenario, TheCatalog(), Options(b, 1, false));
  for (const char* f : {"junit.xml", "report.html"}) {
    EXPECT_EQ(FirstDifference(ReadFile(a / f), ReadFile(b / f)), "") << f;
  }
}

// The IMU a run records: every optional error term on, so every random
// stream (white noise, bias, turn-on, scale, misalignment, g-sensitivity,
// jitter) is drawn.
sensors::ImuConfig FullImu(const std::string& name) {
  sensors::ImuConfig config;
  config.name = name;
  config.noise = *sensors::FindImuPreset("adis16448");
  config.noise.gyro_turn_on_bias = 1e-3;
  config.noise.accel_turn_on_bias = 1e-2;
  config.noise.gyro_scale_error = 1e-3;
  config.noise.accel_scale_error = 1e-3;
  config.noise.misalignment = 1e-3;
  config.noise.gyro_g_sensitivity = 1e-4;
  config.noise.bandwidth_hz = 50.0;
  config.noise.clock_jitter_s = 1e-6;
  return config;
}

// A smooth true motion: rates and specific force varying on every axis.
Eigen::Vector3d TrueRate(int k) {
  const double t = k / 200.0;
  return {0.3 * std::sin(t), 0.2 * std::cos(1.3 * t), 0.5 * std::sin(0.7 * t)};
}
Eigen::Vector3d TrueForce(int k) {
  const double t = k / 200.0;
  return {0.4 * std::cos(t), 0.3 * std::sin(2.1 * t), 9.81 + 0.2 * std::sin(t)};
}

// Library level: a second IMU measured in between (and built first) leaves
// imu0's samples unchanged, and a different name gives different noise.
TEST(SensorStreamsTest, SecondImuLeavesFirstUnchanged) {
  constexpr std::uint64_t kSeed = 42;
  constexpr int kSamples = 2000;  // 10 s at 200 Hz
  const Timestamp period = PeriodFromRate(200.0);

  sensors::ImuModel alone(FullImu("imu0"), kSeed);
  std::vector<ImuSample> imu0_alone;
  for (int k = 0; k < kSamples; ++k) imu0_alone.push_back(alone.Measure(k * period, TrueRate(k), TrueForce(k)));

  sensors::ImuModel imu1(FullImu("imu1"), kSeed);
  sensors::ImuModel imu0(FullImu("imu0"), kSeed);
  std::vector<ImuSample> imu0_mixed, imu1_mixed;
  for (int k = 0; k < kSamples; ++k) {
    imu1_mixed.push_back(imu1.Measure(k * period, TrueRate(k), TrueForce(k)));
    imu0_mixed.push_back(imu0.Measure(k * period, TrueRate(k), TrueForce(k)));
  }

  int differ_from_imu1 = 0;
  for (int k = 0; k < kSamples; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_EQ(imu0_alone[i].t, imu0_mixed[i].t) << "sample " << k;
    // Exact equality: the same draws from the same streams, bit for bit.
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_EQ(imu0_alone[i].w_I[axis], imu0_mixed[i].w_I[axis]) << "sample " << k << " axis " << axis;
      ASSERT_EQ(imu0_alone[i].a_I[axis], imu0_mixed[i].a_I[axis]) << "sample " << k << " axis " << axis;
    }
    if (imu1_mixed[i].w_I != imu0_mixed[i].w_I) ++differ_from_imu1;
  }
  EXPECT_EQ(differ_from_imu1, kSamples);
}

TEST_F(ReplayRunTest, ReplayGivesLiveEstimates) {
  const Scenario scenario = ShortScenario(1);
  const fs::path live = OutDir("live");
  RunScenario(scenario, TheCatalog(), Options(live));
  const reports::RunReport replayed =
      ReplayRun(live.string(), TheCatalog(), {}, Options(live / "replay", 1, false));

  EXPECT_TRUE(replayed.passed());
  ASSERT_EQ(replayed.estimators.size(), 2u);
  for (const char* f : {"estimate.dr.tum", "estimate.dr2.tum"}) {
    EXPECT_EQ(FirstDifference(ReadFile(live / f), ReadFile(live / "replay" / f)), "") << f;
  }
}

TEST_F(ReplayRunTest, EstimatorTypeReplacesTheRunsEstimators) {
  const Scenario scenario = ShortScenario(1);
  const fs::path live = OutDir("live");
  RunScenario(scenario, TheCatalog(), Options(live));
  const reports::RunReport replayed =
      ReplayRun(live.string(), TheCatalog(), {"imu_dead_reckoning"}, Options(live / "other", 1, false));

  ASSERT_EQ(replayed.estimators.size(), 1u);
  EXPECT_EQ(replayed.estimators[0].name, "imu_dead_reckoning");
  // dr is imu_dead_reckoning with default parameters: the same estimate.
  EXPECT_EQ(FirstDifference(ReadFile(live / "estimate.dr.tum"),
                            ReadFile(live / "other" / "estimate.imu_dead_reckoning.tum")),
            "");
  EXPECT_FALSE(fs::exists(live / "other" / "estimate.dr.tum"));

  try {
    ReplayRun(live.string(), TheCatalog(), {"no_such_type"}, Options(live / "bad", 1, false));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--estimator = no_such_type: unknown estimator type; valid: "
                                    "imu_dead_reckoning"));
  }
}

TEST_F(ReplayRunTest, FolderWithoutSensorsIsInputError) {
  const Scenario scenario = ShortScenario(1);
  const fs::path live = OutDir("live");
  RunScenario(scenario, TheCatalog(), Options(live, 1, false));
  try {
    ReplayRun(live.string(), TheCatalog(), {}, Options(live / "replay", 1, false));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(live.string() + ": no recorded sensor streams ("));
    EXPECT_THAT(e.what(), HasSubstr((live / "sensors" / "imu0.csv").string()));
    EXPECT_THAT(e.what(), HasSubstr("run with --record"));
  }
  EXPECT_FALSE(fs::exists(live / "replay"));
}

// ------------------------------------------------------------------ LiDAR

// A 1.2 s drive in the room with one or two LiDARs (a VLP-16 to keep it
// quick), smoke filling the east half from 0.5 s and a cover over the rear.
Scenario LidarScenario(bool second_lidar) {
  std::string yaml = R"(
gauntlet: 1
name: runner_lidar_test
seed: 5
duration_s: 1.2
world: calibration_box
platform: ugv
route: circle
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar:
    - {name: lidar0, preset: vlp16, return_mode: dual, dropout_probability: 0.01}
)";
  if (second_lidar) yaml += "    - {name: lidar1, preset: os1_64, rate_hz: 20}\n";
  yaml += R"(degradations:
  - {type: smoke, name: haze, from_s: 0.5, to_s: 1.2, center_m: [2.5, 0, 1.5], size_m: [5, 6, 3], alpha_per_m: 0.5}
  - {type: lidar_mask, name: box, from_s: 0.2, to_s: 0.6, az_from_deg: 150, az_to_deg: -150, range_m: 0.8}
expect:
  - {metric: lidar_cover_return_fraction, min: 0.05, window: {during: box}}
  - {metric: lidar_cover_return_fraction, max: 0, window: {from_s: 0.7, to_s: 1.2}}
  - {metric: lidar_medium_return_fraction, min: 0.001, window: {during: haze}}
)";
  return ParseScenario(yaml, "runner_lidar_test.yaml", TheCatalog());
}

// Recording writes one PCD per complete scan, named by its start time; the
// scan counts feed the windowed sensor metrics; a replay reads them back and
// gives the same metrics.
TEST_F(RunScenarioTest, LidarScansAreRecordedAndReplayed) {
  const fs::path live = OutDir("live");
  const reports::RunReport report = RunScenario(LidarScenario(false), TheCatalog(), Options(live));
  EXPECT_TRUE(report.passed());
  std::vector<std::string> scans;
  for (const auto& entry : fs::directory_iterator(live / "sensors" / "lidar0")) {
    scans.push_back(entry.path().filename().string());
  }
  std::sort(scans.begin(), scans.end());
  // 12 sweeps of 0.1 s end within 1.2 s.
  ASSERT_EQ(scans.size(), 12u);
  EXPECT_EQ(scans.front(), "0.pcd");
  EXPECT_EQ(scans[1], "100000000.pcd");
  EXPECT_FALSE(fs::exists(live / ".recording"));
  const reports::PcdScan first = reports::ReadPcd(live / "sensors" / "lidar0" / "0.pcd");
  EXPECT_GT(first.scan.points.size(), 20000u);  // 28,800 rays, 1 % dropped, none covered yet

  const reports::RunReport replayed = ReplayRun(live.string(), TheCatalog(), {}, Options(live / "replay", 1, false));
  ASSERT_EQ(replayed.assertions.size(), report.assertions.size());
  for (std::size_t i = 0; i < report.assertions.size(); ++i) {
    EXPECT_EQ(replayed.assertions[i].value, report.assertions[i].value) << report.assertions[i].expression;
  }
  ASSERT_EQ(report.sensor_metrics.size(), 1u);
  EXPECT_EQ(replayed.sensor_metrics, report.sensor_metrics);
}

// A second LiDAR leaves the first one's scans byte-identical.
TEST_F(RunScenarioTest, SecondLidarLeavesFirstUnchanged) {
  const fs::path one = OutDir("one"), two = OutDir("two");
  RunScenario(LidarScenario(false), TheCatalog(), Options(one));
  RunScenario(LidarScenario(true), TheCatalog(), Options(two));
  const auto files = FilesUnder(one / "sensors" / "lidar0");
  ASSERT_EQ(files, FilesUnder(two / "sensors" / "lidar0"));
  for (const auto& file : files) {
    EXPECT_EQ(ReadFile(one / "sensors" / "lidar0" / file), ReadFile(two / "sensors" / "lidar0" / file)) << file;
  }
  EXPECT_EQ(FilesUnder(two / "sensors" / "lidar1").size(), 24u);  // 20 Hz
}

// Seeds on one thread give each LiDAR both cores, on two threads one each:
// the outputs (scans included) are the same bytes.
TEST_F(RunScenarioTest, LidarOutputsDoNotDependOnThreads) {
  Scenario scenario = LidarScenario(false);
  scenario.seeds = 2;
  const fs::path one = OutDir("one"), two = OutDir("two");
  RunScenario(scenario, TheCatalog(), Options(one, 1));
  RunScenario(scenario, TheCatalog(), Options(two, 2));
  ExpectSameDataOutputs(one, two);
  EXPECT_EQ(FilesUnder(one / "seeds" / "6" / "sensors" / "lidar0").size(), 12u);
}

// Input that only the run can check is still bad input (InputError, exit
// 2): a mount the platform lacks, LiDAR events without a LiDAR.
TEST_F(RunScenarioTest, LidarInputErrorsStayInputErrors) {
  Scenario bad_mount = LidarScenario(false);
  bad_mount.sensors.lidars[0].mount = "roof";
  bad_mount.seeds = 3;
  RunOptions parallel = Options(OutDir("mount"));
  parallel.threads = 2;  // every seed fails; the first failure is reported, with its seed
  try {
    RunScenario(bad_mount, TheCatalog(), parallel);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(bad_mount.name + ": seed "));
    EXPECT_THAT(e.what(), HasSubstr("mount = roof: the ugv has no such mount site"));
  }
  Scenario no_lidar = LidarScenario(false);
  no_lidar.sensors.lidars.clear();
  no_lidar.expect.clear();
  try {
    RunScenario(no_lidar, TheCatalog(), Options(OutDir("none")));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("degradations[1].type = lidar_mask: the scenario has no LiDAR"));
  }
}

}  // namespace
}  // namespace gauntlet::harness

namespace gauntlet::harness {
namespace {

// A 1.2 s drive in the calibration room with a small stereo pair and a
// VLP-16: frames at k · 0.1 s (k ≥ 1) delivered 10 ms later (half the
// longest exposure, 20 ms), two of them dropped, dirt on the lens.
Scenario CameraScenario() {
  const std::string yaml = R"(
gauntlet: 1
name: runner_camera_test
seed: 5
duration_s: 1.2
world: calibration_box
platform: ugv
route: circle
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16}
  camera: {preset: stereo_640x480, width: 160, height: 120, rate_hz: 10}
degradations:
  - {type: frame_drop, name: lost, from_s: 0.45, to_s: 0.65}
  - {type: camera_dirt, name: dirt, from_s: 0.8, to_s: 1.2, count: 30, opacity: 0.8}
expect:
  - {metric: camera_dropped_fraction, min: 1, window: {during: lost}}
  - {metric: camera_corners, min: 1, window: {from_s: 0, to_s: 0.45}}
  - {metric: camera_mean_intensity, min: 1}
)";
  return ParseScenario(yaml, "runner_camera_test.yaml", TheCatalog());
}

struct Delivery {
  std::string kind;
  std::string sensor;
  Timestamp stamp;
  bool operator==(const Delivery&) const = default;
};

// Frames are recorded as PNGs named by their stamp (left, right, depth),
// replayed with the same image metrics, and reach the estimators in the
// same order live and in replay: each scan and frame right after the last
// IMU sample stamped at or before its arrival (a scan's end, a frame's
// stamp + latency).
TEST_F(RunScenarioTest, CameraFramesAreRecordedReplayedAndDeliveredInArrivalOrder) {
  const fs::path live = OutDir("live");
  std::vector<Delivery> live_log, replay_log;
  RunOptions options = Options(live);
  options.on_delivery = [&](std::uint64_t, const std::string& kind, const std::string& sensor, Timestamp t) {
    live_log.push_back({kind, sensor, t});
  };
  const reports::RunReport report = RunScenario(CameraScenario(), TheCatalog(), options);
  EXPECT_TRUE(report.passed());
  // Stamps 0.1 ... 1.1 s (1.2 s + 10 ms is past the end), less 0.5 and 0.6 s.
  for (const std::string stream : {"cam0", "cam1", "depth0"}) {
    const auto files = FilesUnder(live / "sensors" / stream);
    EXPECT_EQ(files.size(), 9u) << stream;
    EXPECT_TRUE(std::find(files.begin(), files.end(), "100000000.png") != files.end()) << stream;
    EXPECT_TRUE(std::find(files.begin(), files.end(), "500000000.png") == files.end()) << stream;
  }
  ASSERT_FALSE(report.frames.empty());
  EXPECT_EQ(report.frames.front().label, "start");
  EXPECT_THAT(ReadFile(live / "report.html"), HasSubstr("data:image/png;base64,"));

  RunOptions replay_options = Options(live / "replay", 1, false);
  replay_options.on_delivery = [&](std::uint64_t, const std::string& kind, const std::string& sensor, Timestamp t) {
    replay_log.push_back({kind, sensor, t});
  };
  const reports::RunReport replayed = ReplayRun(live.string(), TheCatalog(), {}, replay_options);
  EXPECT_EQ(replayed.sensor_metrics, report.sensor_metrics);
  EXPECT_EQ(replay_log, live_log);

  // Arrival order: every scan and frame comes after the IMU samples stamped
  // at or before its arrival and before the first one stamped after it.
  const Timestamp scan_period = FromSeconds(0.1), frame_latency = FromSeconds(0.01);
  int frames = 0, scans = 0;
  for (std::size_t i = 0; i < live_log.size(); ++i) {
    const Delivery& d = live_log[i];
    if (d.kind == "imu") continue;
    const Timestamp arrival = d.stamp + (d.kind == "lidar" ? scan_period : frame_latency);
    (d.kind == "lidar" ? scans : frames) += 1;
    for (std::size_t j = i; j-- > 0;) {
      if (live_log[j].kind != "imu") continue;
      EXPECT_LT(live_log[j].stamp, arrival + 1) << d.kind << " " << d.sensor << " at " << d.stamp;
      break;
    }
    for (std::size_t j = i + 1; j < live_log.size(); ++j) {
      if (live_log[j].kind != "imu") continue;
      EXPECT_GT(live_log[j].stamp, arrival) << d.kind << " " << d.sensor << " at " << d.stamp;
      break;
    }
  }
  EXPECT_EQ(frames, 2 * 9);
  EXPECT_EQ(scans, 11);  // the 12th sweep ends at 1.2 s, after the last IMU sample
}

// Seeds on one thread or two (rendering serialised on the one GL context,
// image formation in parallel): the recorded frames and every other output
// are the same bytes.
TEST_F(RunScenarioTest, CameraOutputsDoNotDependOnThreads) {
  Scenario scenario = CameraScenario();
  scenario.seeds = 2;
  const fs::path one = OutDir("one"), two = OutDir("two");
  RunScenario(scenario, TheCatalog(), Options(one, 1));
  RunScenario(scenario, TheCatalog(), Options(two, 2));
  ExpectSameDataOutputs(one, two);
  EXPECT_EQ(FilesUnder(one / "seeds" / "6" / "sensors" / "cam1").size(), 9u);
  // The seeds differ: another seed, other pixel noise.
  EXPECT_NE(ReadFile(one / "sensors" / "cam0" / "100000000.png"),
            ReadFile(one / "seeds" / "6" / "sensors" / "cam0" / "100000000.png"));
}

// A camera's fields are bad input when the run finds them wrong: a mount
// the platform lacks, camera events or metrics without a camera, an
// exposure longer than the camera allows.
TEST_F(RunScenarioTest, CameraInputErrorsStayInputErrors) {
  Scenario bad_mount = CameraScenario();
  bad_mount.sensors.cameras[0].mount = "roof";
  EXPECT_THROW(RunScenario(bad_mount, TheCatalog(), Options(OutDir("mount"))), InputError);
  Scenario none = CameraScenario();
  none.sensors.cameras.clear();
  none.expect.clear();
  try {
    RunScenario(none, TheCatalog(), Options(OutDir("none")));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("degradations[0].type = frame_drop: the scenario has no camera"));
  }
  const std::string yaml = R"(
gauntlet: 1
name: long_exposure
duration_s: 1
world: calibration_box
platform: ugv
route: circle
sensors:
  camera: {preset: mono_640x480, exposure: {max_exposure_ms: 10}}
degradations:
  - {type: exposure, from_s: 0.2, to_s: 0.5, exposure_ms: 15}
)";
  try {
    RunScenario(ParseScenario(yaml, "long_exposure.yaml", TheCatalog()), TheCatalog(), Options(OutDir("exposure")));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exposure_ms = 15"));
    EXPECT_THAT(e.what(), HasSubstr("must not exceed camera cam0's longest exposure (10"));
  }
}

}  // namespace
}  // namespace gauntlet::harness
