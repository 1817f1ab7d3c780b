// Benchmarks for sensors/lidar/src/lidar.cpp: the whole sensor model, an
// OS1-64 scan of 64 × 1024 rays (fire-time poses of a moving sensor,
// intensity, noise, detection, medium) in `office` and `tunnel`, in clear
// air, with a smoke box around the sensor that half the rays cross, and
// with the world filled with smoke (every ray through the medium), on 1 and
// 2 threads. The raw Embree ceiling and mj_ray on the same scenes are in
// bench_lidar_raw.
//
// Counters (wall clock, UseRealTime):
//   Mrays_per_s  rays cast and shaded per wall second, millions
//   points_per_scan  returns per scan
//   medium_returns_per_scan  rays whose returns include one from the medium
// (the Time column is the wall time per 65,536-ray scan)
//
// Project goals (issue 3; a benchmark never fails on them): clear air
// >= 25 Mrays/s on 2 threads and >= 50 % of the raw Embree rate on the same
// scene; a ray through a medium <= 3x a clear ray; a smoke-filled scene
// >= 8 Mrays/s. Real-time need of an OS1-64 at 20 Hz: 1.3 Mrays/s.
#include <malloc.h>

#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "gauntlet/core/time.h"
#include "gauntlet/sensors/lidar.h"
#include "gauntlet/sim/simulation.h"
#include "gauntlet/sim/world_info.h"

namespace gauntlet {
namespace {

enum class Air { kClear, kSmokeBox, kSmokeEverywhere };

struct World {
  std::string mjcf;
  Eigen::Vector3d start;  // first route point, m
  Eigen::Vector3d heading;
};

World LoadWorld(const std::string& name) {
  const sim::WorldInfo info = sim::LoadWorldInfo(name);
  const auto& route = info.routes.front();
  sim::SimulationConfig config;
  config.world = name;
  config.platform = "handheld";  // one body: no moving parts to place
  for (const auto& p : route.points) config.route.push_back({p.p_W, p.speed_mps, p.dwell_s});
  config.route_closed = route.closed;
  World w;
  w.mjcf = sim::Simulation(config).mjcf();
  w.start = route.points[0].p_W + Eigen::Vector3d(0.0, 0.0, 0.4);
  w.heading = (route.points[1].p_W - route.points[0].p_W).normalized();
  return w;
}

const World& Office() {
  static const World w = LoadWorld("office");
  return w;
}
const World& Tunnel() {
  static const World w = LoadWorld("tunnel");
  return w;
}

sensors::Medium MediumFor(Air air, const Eigen::Vector3d& at) {
  if (air == Air::kClear) return {};
  sensors::MediumVolume v;
  v.name = "smoke";
  v.alpha_550_per_m = 0.3;
  v.to = FromSeconds(1000.0);
  if (air == Air::kSmokeEverywhere) {
    v.shape = sensors::VolumeShape::kEverywhere;
  } else {
    v.shape = sensors::VolumeShape::kBox;  // beside the sensor: rays to one side cross it
    v.center_W = at + Eigen::Vector3d(0.0, 3.0, 0.0);
    v.half_extents_m = {4.0, 2.0, 2.0};
  }
  return sensors::Medium({v});
}

void BM_LidarScan(benchmark::State& state, const World& (*world)(), Air air) {
  const World& w = world();
  const int threads = static_cast<int>(state.range(0));
  sensors::LidarConfig config = sensors::LidarPreset("os1_64");
  sensors::Lidar lidar(config, w.mjcf, "base", Pose::Identity(), 1, threads);
  // A sensor driving at 1.5 m/s along the route's first segment, samples at 1 kHz.
  const double yaw = std::atan2(w.heading.y(), w.heading.x());
  std::vector<sensors::LidarMotionSample> motion;
  for (Timestamp t = 0; t <= lidar.period(); t += 1'000'000) {
    sensors::LidarMotionSample s;
    s.t = t;
    s.X_WB = MakePose(Eigen::Matrix3d(RotZ(yaw)), w.start + 1.5 * ToSeconds(t) * w.heading);
    motion.push_back(s);
  }
  const sensors::Medium medium = MediumFor(air, w.start);
  std::int64_t index = 0;
  // One scan first: the medium-return model builds its layer table on the
  // first ray through a single layer, once per process.
  lidar.Scan(index++, 0, motion, medium, {});
  std::int64_t points = 0, medium_returns = 0;
  for (auto _ : state) {
    const sensors::LabeledScan scan = lidar.Scan(index++, 0, motion, medium, {});
    points += scan.stats.points;
    medium_returns += scan.stats.medium_returns;
    benchmark::DoNotOptimize(scan.scan.points.data());
  }
  const double rays = static_cast<double>(config.RaysPerScan()) * static_cast<double>(state.iterations());
  state.counters["Mrays_per_s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsRate);
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(state.iterations());
  state.counters["medium_returns_per_scan"] =
      static_cast<double>(medium_returns) / static_cast<double>(state.iterations());
}

BENCHMARK_CAPTURE(BM_LidarScan, office_clear, &Office, Air::kClear)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LidarScan, office_smoke_box, &Office, Air::kSmokeBox)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LidarScan, office_smoke_everywhere, &Office, Air::kSmokeEverywhere)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LidarScan, tunnel_clear, &Tunnel, Air::kClear)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LidarScan, tunnel_smoke_box, &Tunnel, Air::kSmokeBox)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LidarScan, tunnel_smoke_everywhere, &Tunnel, Air::kSmokeEverywhere)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gauntlet

// As the gauntlet command does (app/main.cpp): keep freed memory mapped, so
// each scan's buffers do not page-fault afresh.
int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
