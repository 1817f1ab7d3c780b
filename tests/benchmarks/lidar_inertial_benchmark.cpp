// The LiDAR-inertial odometry's per-scan pipeline on recorded scans (issue
// figures: median ≤ 25 ms per VLP-16 scan and ≤ 50 ms per OS1-64 scan on one
// core, p99 ≤ 2.5× the median, deskew, map update and diagnostics
// included). The setup records a drive through the office with the harness
// (`run --record`, not timed); each benchmark iteration then feeds the
// whole recording to a fresh super_odometry in arrival order, as `replay`
// does, and times every AddLidar call. Counters: per-scan median, p99 and
// max in ms, p99 over median, the map's voxel count at the end.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "gauntlet/core/time.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"
#include "gauntlet/reports/imu_csv.h"
#include "gauntlet/reports/pcd.h"

namespace gauntlet {
namespace {

namespace fs = std::filesystem;

struct Recording {
  estimator::EstimatorContext context;
  std::vector<ImuSample> imu;
  std::vector<LidarScan> scans;  // in start order
  Timestamp period = 0;
};

// Records `seconds` of the office's short loop with the given LiDAR preset.
const Recording& Record(const std::string& preset, double seconds) {
  static std::map<std::string, Recording> cache;
  const auto it = cache.find(preset);
  if (it != cache.end()) return it->second;
  const harness::Catalog catalog = harness::BuildCatalog();
  const std::string yaml = "gauntlet: 1\nname: bench_lio\nseed: 1\nduration_s: " + std::to_string(seconds) +
                           "\nworld: office\nplatform: ugv\nroute: short_loop\nsensors:\n"
                           "  imu: {preset: adis16448, rate_hz: 200}\n  lidar: {preset: " + preset +
                           ", rate_hz: 10}\nestimators:\n  - {name: dr, type: imu_dead_reckoning}\n";
  const fs::path dir = fs::temp_directory_path() / ("gauntlet_bench_lio." + std::to_string(getpid()) + "." + preset);
  harness::RunOptions options;
  options.out_dir = dir.string();
  options.record = true;
  harness::RunScenario(harness::ParseScenario(yaml, "bench_lio.yaml", catalog), catalog, options);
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
  fs::remove_all(dir);
  return cache.emplace(preset, std::move(r)).first->second;
}

void BM_SuperOdometryPerScan(benchmark::State& state, const std::string& preset) {
  const Recording& rec = Record(preset, 30.0);
  std::vector<double> ms;
  double map_voxels = 0.0;
  for (auto _ : state) {
    ms.clear();
    auto so = estimator::CreateEstimator("super_odometry", "so", {}, rec.context);
    std::size_t next = 0;
    for (const ImuSample& sample : rec.imu) {
      // Scans arrive at the end of their sweep, before the first IMU sample
      // stamped after it (the replay's rule).
      for (; next < rec.scans.size() && rec.scans[next].t_start + rec.period < sample.t; ++next) {
        const auto t0 = std::chrono::steady_clock::now();
        so->AddLidar(rec.scans[next]);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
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
}

BENCHMARK_CAPTURE(BM_SuperOdometryPerScan, vlp16_office, std::string("vlp16"))
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SuperOdometryPerScan, os1_64_office, std::string("os1_64"))
    ->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace gauntlet

BENCHMARK_MAIN();
