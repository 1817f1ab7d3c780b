// Benchmarks for sensors/lidar/src/lidar.cpp: the whole sensor model, an
// OS1-64 scan of 64 × 1024 rays (fire-time poses of a moving sensor,
// intensity, noise, detection, medium) from a ugv driving and turning in
// `office` and `tunnel`, its wheels moving bodies (Embree instances that
// follow the base over the scan), in clear air, with a smoke box beside
// the sensor that part of the rays cross, and with the world filled with
// smoke (every ray through the medium), on 1 and 2 threads; in clear air
// also on the handheld rig (no moving bodies), and in `rocks`, the mesh
// world of bench_lidar_raw (12 concave meshes, 26k triangles; its mj_ray
// figure is there). Beside each clear case,
// BM_RawEmbree: plain rtcIntersect16 of the same rays on the same Embree
// scene, the ceiling the goal is stated against. mj_ray and the
// RayScene-only figures are in bench_lidar_raw.
//
// Counters (wall clock, UseRealTime):
//   Mrays_per_s  rays cast and shaded per wall second, millions
//   points_per_scan  returns per scan
//   medium_returns_per_scan  rays whose returns include one from the medium
//   crossing_fraction  rays whose path (to the target or the maximum range)
//                      crosses a medium volume
// (the Time column is the wall time per 65,536-ray scan)
//
// For the ratio to raw Embree run each case in a process of its own
// (--benchmark_filter='BM_LidarScan/office_clear/2/'): after other cases in
// the same process the model's two-thread figure comes out 10-20 % lower
// while raw Embree's does not. Pin one-thread runs to a core (taskset): a
// virtual machine's cores can run unevenly, and its two-thread figures can
// move from day to day (docs/lidar-model.md): compare versions in one
// sitting.
//
// Project goals (issue 3; a benchmark never fails on them): clear air
// >= 25 Mrays/s on 2 threads and >= 50 % of the raw Embree rate on the same
// scene; a ray through a medium <= 3x a clear ray; a smoke-filled scene
// >= 8 Mrays/s. Real-time need of an OS1-64 at 20 Hz: 1.3 Mrays/s.
#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <mujoco/mujoco.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "gauntlet/core/time.h"
#include "gauntlet/sensors/lidar.h"
#include "gauntlet/sim/mjcf_model.h"
#include "gauntlet/sim/simulation.h"
#include "gauntlet/sim/world_info.h"
#include "../sensors/mj_body_poses.h"
#include "ray_scene.h"
#include "rocks_world.h"

namespace gauntlet {
namespace {

enum class Air { kClear, kSmokeBox, kSmokeEverywhere };

// A world composed with a platform: the ugv (its wheels moving bodies,
// Embree instances that follow the base over the scan) or the handheld rig
// (one body: no moving parts), at the reference pose of the route's start.
struct World {
  std::string name;
  sim::MjModelPtr model;
  std::string mjcf;
  Pose X_WB0;                     // the base at t = 0
  std::vector<Pose> X_W_moving0;  // the moving bodies at t = 0, in the LiDAR's order
  Eigen::Vector3d heading;
};

std::unique_ptr<World> LoadWorld(const std::string& name, const std::string& platform) {
  auto w = std::make_unique<World>();
  w->name = name;
  if (name == "rocks") {  // its own body `base`, no platform
    w->mjcf = RocksMjcf();
    w->heading = Eigen::Vector3d::UnitX();
  } else {
    const sim::WorldInfo info = sim::LoadWorldInfo(name);
    const auto& route = info.routes.front();
    sim::SimulationConfig config;
    config.world = name;
    config.platform = platform;
    config.route = route.points;
    config.route_closed = route.closed;
    w->mjcf = sim::Simulation(config).mjcf();
    w->heading = (route.points[1].p_W - route.points[0].p_W).normalized();
  }
  w->model = sim::LoadMjcf(w->mjcf, name);
  const sim::MjDataPtr data = sim::MakeData(w->model.get());
  mj_kinematics(w->model.get(), data.get());
  w->X_WB0 = BodyPoses(data.get(), {mj_name2id(w->model.get(), mjOBJ_BODY, "base")}).front();
  const sensors::Lidar probe(sensors::LidarPreset("vlp16"), w->mjcf, "base", Pose::Identity(), 1, 1);
  std::vector<int> moving;
  for (const std::string& body : probe.moving_bodies()) moving.push_back(mj_name2id(w->model.get(), mjOBJ_BODY, body.c_str()));
  w->X_W_moving0 = BodyPoses(data.get(), moving);
  return w;
}

const World& GetWorld(const std::string& name, const std::string& platform) {
  static std::map<std::string, std::unique_ptr<World>> cache;
  auto& slot = cache[name + "/" + platform];
  if (!slot) slot = LoadWorld(name, platform);
  return *slot;
}

// The sensor 0.25 m above the base: the ugv's lidar0 mount (0.4 m above
// the ground, where bench_lidar_raw's rays start); the handheld rig and the
// rocks world's base take the same mount.
const Pose& SensorMount() {
  static const Pose X_BS = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.25));
  return X_BS;
}

// The platform driving at 1.5 m/s along the route's first segment and
// turning at 0.5 rad/s, its moving bodies carried with it; samples at 1 kHz
// over one scan.
std::vector<sensors::LidarMotionSample> Motion(const World& w, Timestamp period) {
  std::vector<sensors::LidarMotionSample> motion;
  for (Timestamp t = 0; t <= period; t += 1'000'000) {
    sensors::LidarMotionSample s;
    s.t = t;
    s.X_WB = MakePose(Eigen::Matrix3d(RotZ(0.5 * ToSeconds(t))) * w.X_WB0.linear(),
                      w.X_WB0.translation() + 1.5 * ToSeconds(t) * w.heading);
    const Pose carried = s.X_WB * w.X_WB0.inverse();
    for (const Pose& X_W_moving0 : w.X_W_moving0) s.X_W_moving.push_back(carried * X_W_moving0);
    motion.push_back(s);
  }
  return motion;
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

void BM_LidarScan(benchmark::State& state, const char* world, const char* platform, Air air) {
  const World& w = GetWorld(world, platform);
  const int threads = static_cast<int>(state.range(0));
  sensors::LidarConfig config = sensors::LidarPreset("os1_64");
  sensors::Lidar lidar(config, w.mjcf, "base", SensorMount(), 1, threads);
  const std::vector<sensors::LidarMotionSample> motion = Motion(w, lidar.period());
  const sensors::Medium medium = MediumFor(air, w.X_WB0 * SensorMount().translation());
  std::int64_t index = 0;
  // One scan first: the medium-return model builds its layer table on the
  // first ray through a single layer, once per process.
  lidar.Scan(index++, 0, motion, medium, {});
  std::int64_t points = 0, medium_returns = 0, crossing = 0;
  for (auto _ : state) {
    const sensors::LabeledScan scan = lidar.Scan(index++, 0, motion, medium, {});
    points += scan.stats.points;
    medium_returns += scan.stats.medium_returns;
    crossing += scan.stats.medium_rays;
    benchmark::DoNotOptimize(scan.scan.points.data());
  }
  const double iterations = static_cast<double>(state.iterations());
  const double rays = static_cast<double>(config.RaysPerScan()) * iterations;
  state.counters["Mrays_per_s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsRate);
  state.counters["points_per_scan"] = static_cast<double>(points) / iterations;
  state.counters["medium_returns_per_scan"] = static_cast<double>(medium_returns) / iterations;
  state.counters["crossing_fraction"] = static_cast<double>(crossing) / rays;
}

// Embree's ceiling on the same scene: the LiDAR's own RayScene (the same
// MJCF, the base left out, the moving bodies' poses over the scan as
// Lidar::Scan sets them) and the same rays (the OS1-64 pattern, each
// column from the sensor pose at its fire time), prebuilt as packets of 16,
// cast with plain rtcIntersect16 in a coherent context; on 2 threads, TBB
// over blocks of 256 rays as the LiDAR's. Nothing is shaded or written.
void BM_RawEmbree(benchmark::State& state, const char* world, const char* platform) {
  const World& w = GetWorld(world, platform);
  const int threads = static_cast<int>(state.range(0));
  const sensors::LidarConfig config = sensors::LidarPreset("os1_64");
  sensors::lidar_internal::RayScene scene(w.model.get(), mj_name2id(w.model.get(), mjOBJ_BODY, "base"));
  const Timestamp period = static_cast<Timestamp>(std::llround(1e9 / config.rate_hz));
  const std::vector<sensors::LidarMotionSample> motion = Motion(w, period);
  if (!w.X_W_moving0.empty()) {
    std::vector<std::vector<Pose>> poses_by_step;  // the samples are uniform over the scan
    for (const auto& m : motion) poses_by_step.push_back(m.X_W_moving);
    scene.SetMotion(poses_by_step);
  }
  const double* offset = scene.scene_offset();
  const int beams = static_cast<int>(config.elevations_deg.size());
  std::vector<RTCRayHit16> packets(static_cast<std::size_t>(config.columns * beams / 16));
  for (int c = 0; c < config.columns; ++c) {
    const double t_s = c / (config.rate_hz * config.columns);
    const auto k = static_cast<std::size_t>(t_s * 1000.0);  // samples at 1 kHz
    const double u = t_s * 1000.0 - static_cast<double>(k);
    const Pose X_WS = (k + 1 < motion.size() ? Interpolate(motion[k].X_WB, motion[k + 1].X_WB, u) : motion[k].X_WB) *
                      SensorMount();
    const double az = (180.0 - 360.0 * c / config.columns) * std::numbers::pi / 180.0;
    for (int b = 0; b < beams; ++b) {
      const double el = config.elevations_deg[static_cast<std::size_t>(b)] * std::numbers::pi / 180.0;
      const Eigen::Vector3d d_W =
          X_WS.linear() * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const int i = c * beams + b;
      RTCRay16& ray = packets[static_cast<std::size_t>(i / 16)].ray;
      const int j = i % 16;
      ray.org_x[j] = static_cast<float>(X_WS.translation().x() - offset[0]);
      ray.org_y[j] = static_cast<float>(X_WS.translation().y() - offset[1]);
      ray.org_z[j] = static_cast<float>(X_WS.translation().z() - offset[2]);
      ray.dir_x[j] = static_cast<float>(d_W.x());
      ray.dir_y[j] = static_cast<float>(d_W.y());
      ray.dir_z[j] = static_cast<float>(d_W.z());
      ray.tnear[j] = 0.0f;
      ray.time[j] = static_cast<float>(std::clamp(t_s * config.rate_hz, 0.0, 1.0));
      ray.mask[j] = 0xFFFFFFFFu;
      ray.id[j] = static_cast<unsigned>(j);
      ray.flags[j] = 0;
    }
  }
  RTCScene embree = scene.embree_scene();
  const float tfar = static_cast<float>(config.max_range_m);
  const auto trace = [&](std::size_t begin, std::size_t end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) std::array<int, 16> valid;
    valid.fill(-1);
    for (std::size_t p = begin; p < end; ++p) {
      RTCRayHit16& packet = packets[p];
      std::fill(std::begin(packet.ray.tfar), std::end(packet.ray.tfar), tfar);
      std::fill(std::begin(packet.hit.geomID), std::end(packet.hit.geomID), RTC_INVALID_GEOMETRY_ID);
      std::fill(std::begin(packet.hit.instID[0]), std::end(packet.hit.instID[0]), RTC_INVALID_GEOMETRY_ID);
      rtcIntersect16(valid.data(), embree, &context, &packet);
    }
  };
  constexpr std::size_t kPacketsPerBlock = 256 / 16;
  tbb::task_arena arena(threads);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, packets.size() / kPacketsPerBlock, [&](std::size_t b) {
        trace(b * kPacketsPerBlock, (b + 1) * kPacketsPerBlock);
      });
    });
    benchmark::DoNotOptimize(packets.data());
  }
  const double rays = static_cast<double>(config.RaysPerScan()) * static_cast<double>(state.iterations());
  state.counters["Mrays_per_s"] = benchmark::Counter(rays * 1e-6, benchmark::Counter::kIsRate);
}

#define GAUNTLET_LIDAR_CASE(label, world, platform, air)                                       \
  BENCHMARK_CAPTURE(BM_LidarScan, label, world, platform, air)->Arg(1)->Arg(2)->UseRealTime() \
      ->Unit(benchmark::kMillisecond)
GAUNTLET_LIDAR_CASE(office_clear, "office", "ugv", Air::kClear);
GAUNTLET_LIDAR_CASE(office_smoke_box, "office", "ugv", Air::kSmokeBox);
GAUNTLET_LIDAR_CASE(office_smoke_everywhere, "office", "ugv", Air::kSmokeEverywhere);
GAUNTLET_LIDAR_CASE(tunnel_clear, "tunnel", "ugv", Air::kClear);
GAUNTLET_LIDAR_CASE(tunnel_smoke_box, "tunnel", "ugv", Air::kSmokeBox);
GAUNTLET_LIDAR_CASE(tunnel_smoke_everywhere, "tunnel", "ugv", Air::kSmokeEverywhere);
GAUNTLET_LIDAR_CASE(office_clear_handheld, "office", "handheld", Air::kClear);
GAUNTLET_LIDAR_CASE(tunnel_clear_handheld, "tunnel", "handheld", Air::kClear);
GAUNTLET_LIDAR_CASE(rocks_clear, "rocks", "", Air::kClear);
#undef GAUNTLET_LIDAR_CASE
BENCHMARK_CAPTURE(BM_RawEmbree, office, "office", "ugv")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RawEmbree, tunnel, "tunnel", "ugv")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RawEmbree, office_handheld, "office", "handheld")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RawEmbree, tunnel_handheld, "tunnel", "handheld")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RawEmbree, rocks, "rocks", "")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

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
