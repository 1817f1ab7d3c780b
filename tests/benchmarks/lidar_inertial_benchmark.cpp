// The LiDAR-inertial odometry's per-scan pipeline on recorded scans (issue
// figures: median ≤ 25 ms per VLP-16 scan and ≤ 50 ms per OS1-64 scan on one
// core, p99 ≤ 2.5× the median, deskew, map update and diagnostics
// included), and the fused step of super_odometry with a stereo camera
// (goal: ≤ 35 ms per LiDAR scan on one core, the visual engine's frames of
// the scan period, engine selection and diagnostics included). The setup
// records a drive through the office with the harness (`run --record`, not
// timed); each benchmark iteration then feeds the whole recording to a
// fresh super_odometry in arrival order, as `replay` does, and times every
// AddLidar call and, with a camera, every AddImage call, charged to the
// scan period it falls in. Counters: per-scan median, p99 and max in ms,
// p99 over median, the map's voxel count at the end.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include "gauntlet/core/time.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"
#include "gauntlet/reports/imu_csv.h"
#include "gauntlet/reports/pcd.h"
#include "gauntlet/reports/png.h"

namespace gauntlet {
namespace {

namespace fs = std::filesystem;

struct Recording {
  estimator::EstimatorContext context;
  std::vector<ImuSample> imu;
  std::vector<LidarScan> scans;  // in start order
  Timestamp period = 0;
  struct Frame {
    Timestamp arrival;
    CameraFrame frame;
  };
  std::vector<Frame> frames;  // in arrival order, left before right
};

// Records `seconds` of the office's short loop with the given LiDAR preset
// and, when `camera` names a preset, that camera at 10 Hz.
const Recording& Record(const std::string& preset, double seconds, const std::string& camera = "") {
  static std::map<std::string, Recording> cache;
  const std::string key = preset + "+" + camera;
  const auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const harness::Catalog catalog = harness::BuildCatalog();
  const std::string yaml = "gauntlet: 1\nname: bench_lio\nseed: 1\nduration_s: " + std::to_string(seconds) +
                           "\nworld: office\nplatform: ugv\nroute: short_loop\nsensors:\n"
                           "  imu: {preset: adis16448, rate_hz: 200}\n  lidar: {preset: " + preset +
                           ", rate_hz: 10}\n" +
                           (camera.empty() ? "" : "  camera: {preset: " + camera + ", rate_hz: 10}\n") +
                           "estimators:\n  - {name: dr, type: imu_dead_reckoning}\n";
  const fs::path dir =
      fs::temp_directory_path() / ("gauntlet_bench_lio." + std::to_string(getpid()) + "." + preset + camera);
  harness::RunOptions options;
  options.out_dir = dir.string();
  options.record = true;
  const harness::Scenario scenario = harness::ParseScenario(yaml, "bench_lio.yaml", catalog);
  harness::RunScenario(scenario, catalog, options);
  Recording r;
  r.context = harness::ReadEstimatorContext(dir / "sensors" / "context.json");
  r.imu = reports::ReadImuCsv(dir / "sensors" / "imu0.csv");
  r.period = PeriodFromRate(10.0);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "sensors" / "lidar0")) files.push_back(e.path());
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return std::stoll(a.stem().string()) < std::stoll(b.stem().string());
  });
  for (const fs::path& f : files) {
    reports::PcdScan pcd = reports::ReadPcd(f);
    pcd.scan.t_start = std::stoll(f.stem().string());
    pcd.scan.sensor = "lidar0";
    r.scans.push_back(std::move(pcd.scan));
  }
  // Frames arrive one latency after their mid-exposure (the replay's rule).
  for (const sensors::CameraConfig& c : scenario.sensors.cameras) {
    const auto latency = static_cast<Timestamp>(std::ceil(c.LatencyS() * 1e9));
    for (int eye = 0; eye < (c.stereo ? 2 : 1); ++eye) {
      const std::string& name = eye == 0 ? c.name : c.right_name;
      for (const auto& e : fs::directory_iterator(dir / "sensors" / name)) {
        reports::PngImage png = reports::ReadPng(e.path());
        CameraFrame f;
        f.t = std::stoll(e.path().stem().string());
        f.sensor = name;
        f.camera_index = eye;
        f.width = png.width;
        f.height = png.height;
        f.channels = png.channels;
        f.pixels = std::make_shared<const std::vector<std::uint8_t>>(std::move(png.pixels));
        r.frames.push_back({f.t + latency, std::move(f)});
      }
    }
  }
  std::sort(r.frames.begin(), r.frames.end(), [](const Recording::Frame& a, const Recording::Frame& b) {
    return std::tie(a.arrival, a.frame.camera_index) < std::tie(b.arrival, b.frame.camera_index);
  });
  fs::remove_all(dir);
  return cache.emplace(key, std::move(r)).first->second;
}

void BM_SuperOdometryPerScan(benchmark::State& state, const std::string& preset, const std::string& camera) {
  const Recording& rec = Record(preset, 30.0, camera);
  std::vector<double> ms;
  double map_voxels = 0.0, vision_ms = 0.0;
  for (auto _ : state) {
    ms.clear();
    vision_ms = 0.0;
    auto so = estimator::CreateEstimator("super_odometry", "so", {}, rec.context);
    std::size_t next = 0, next_frame = 0;
    double period_ms = 0.0;  // the frames' time since the previous scan
    for (const ImuSample& sample : rec.imu) {
      // Scans arrive at the end of their sweep, frames one latency after
      // their mid-exposure, before the first IMU sample stamped after them;
      // at equal arrival the scan first (the replay's rule).
      while (true) {
        const Timestamp scan_arrival =
            next < rec.scans.size() ? rec.scans[next].t_start + rec.period : std::numeric_limits<Timestamp>::max();
        const Timestamp frame_arrival =
            next_frame < rec.frames.size() ? rec.frames[next_frame].arrival : std::numeric_limits<Timestamp>::max();
        if (std::min(scan_arrival, frame_arrival) >= sample.t) break;
        const auto t0 = std::chrono::steady_clock::now();
        if (scan_arrival <= frame_arrival) {
          so->AddLidar(rec.scans[next++]);
          ms.push_back(period_ms +
                       std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
          period_ms = 0.0;
        } else {
          so->AddImage(rec.frames[next_frame++].frame);
          const double frame_ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          period_ms += frame_ms;
          vision_ms += frame_ms;
        }
      }
      so->AddImu(sample);
      benchmark::DoNotOptimize(so->Estimate());
    }
    const DiagnosticsTable* d = so->UpdateDiagnostics();
    map_voxels = d->rows.back()[static_cast<std::size_t>(d->Column("map_voxels"))];
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  const double p99 = ms[static_cast<std::size_t>(0.99 * static_cast<double>(ms.size() - 1))];
  state.counters["scans"] = static_cast<double>(ms.size());
  state.counters["median_ms"] = median;
  state.counters["p99_ms"] = p99;
  state.counters["max_ms"] = ms.back();
  state.counters["p99_over_median"] = p99 / median;
  state.counters["points_per_scan"] = static_cast<double>(rec.scans.front().points.size());
  state.counters["map_voxels"] = map_voxels;
  if (!rec.frames.empty()) state.counters["vision_ms_per_scan"] = vision_ms / static_cast<double>(ms.size());
}

BENCHMARK_CAPTURE(BM_SuperOdometryPerScan, vlp16_office, std::string("vlp16"), std::string())
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SuperOdometryPerScan, os1_64_office, std::string("os1_64"), std::string())
    ->Unit(benchmark::kMillisecond)->Iterations(1);
// The fused step: VLP-16 and a 640 × 480 stereo pair, both at 10 Hz.
BENCHMARK_CAPTURE(BM_SuperOdometryPerScan, vlp16_stereo_office, std::string("vlp16"),
                  std::string("stereo_640x480"))
    ->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace gauntlet

BENCHMARK_MAIN();
