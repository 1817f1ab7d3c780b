// Benchmarks for sensors/lidar/src/ray_scene.cpp
//
// One OS1-64-like scan, 64 elevations uniform in ±16.6° by 1024 azimuths
// (65,536 rays, cast column by column as the sensor fires them, so each
// packet of 16 is 16 neighbouring beams; the ray's time is its column's in
// the scan), from 0.4 m above the first point of the world's first route
// (the ugv's lidar0 mount height), in the office and tunnel worlds composed
// with the ugv, its base left out (the sensor's own body; the wheels are
// moving bodies). Scenes and rays are built before the timed loops.
//
//   BM_RaySceneIntersect/<world>/1thread  RayScene::Intersect of the scan on one thread
//   BM_RaySceneIntersect/<world>/tbb2     the same, tbb::parallel_for over blocks of
//                                         1024 rays on 2 threads
//   BM_RawEmbree/<world>/<flag>/<threads> Embree's ceiling: plain rtcIntersect16 of
//                                         prebuilt packets on the same Embree scene
//                                         (RayScene::embree_scene), incoherent or
//                                         coherent context, 1 thread or TBB on 2
//   BM_MjRay/<world>                      mj_ray (the reference) of every 16th ray
// Worlds: office and tunnel (boxes), rocks (a room with 12 concave meshes of
// 2,208 triangles each: the mesh figures; no bundled world holds a mesh).
//   BM_RaySceneStaticOnly/<world>/1thread the world alone, no moving bodies: the
//                                         static BVH is the top-level scene (the
//                                         cost of instancing it, by difference)
//   BM_SetMotion/<world>/<K>              SetMotion of the 4 wheels with K steps
//                                         (commits the top-level scene only)
//   BM_BuildScene/<world>                 the RayScene constructor (BVH builds)
//
// Counter Mrays/s: rays per wall second / 1e6 (UseRealTime).
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <mujoco/mujoco.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "gauntlet/core/frames.h"
#include "gauntlet/sim/mjcf_model.h"
#include "gauntlet/sim/simulation.h"
#include "gauntlet/sim/world_info.h"
#include "ray_scene.h"
#include "rocks_world.h"
#include "../sensors/mj_body_poses.h"

namespace gauntlet {
namespace {

using sensors::lidar_internal::RayHit;
using sensors::lidar_internal::RayQuery;
using sensors::lidar_internal::RayScene;

constexpr int kBeams = 64;
constexpr int kColumns = 1024;
constexpr double kHalfFovDeg = 16.6;
constexpr double kMountHeightM = 0.4;
constexpr std::size_t kBlock = 1024;  // rays per parallel task (64 packets)
constexpr int kMjRayStride = 16;      // mj_ray takes every 16th ray

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A world composed with the ugv, its scene and one scan.
struct WorldCase {
  sim::MjModelPtr model;
  sim::MjDataPtr data;
  int base = -1;
  std::unique_ptr<RayScene> scene;
  sim::MjModelPtr world_only;  // the world's own MJCF, no platform
  std::unique_ptr<RayScene> world_only_scene;
  std::vector<RayQuery> rays;
};

std::vector<RayQuery> Scan(const Eigen::Vector3d& origin) {
  std::vector<RayQuery> rays;
  rays.reserve(kBeams * kColumns);
  for (int c = 0; c < kColumns; ++c) {
    const double azimuth = 2 * std::numbers::pi * c / kColumns;
    for (int b = 0; b < kBeams; ++b) {
      const double elevation = (-kHalfFovDeg + 2 * kHalfFovDeg * b / (kBeams - 1)) * std::numbers::pi / 180;
      RayQuery q;
      for (int i = 0; i < 3; ++i) q.origin[i] = static_cast<float>(origin[i]);
      q.dir[0] = static_cast<float>(std::cos(elevation) * std::cos(azimuth));
      q.dir[1] = static_cast<float>(std::cos(elevation) * std::sin(azimuth));
      q.dir[2] = static_cast<float>(std::sin(elevation));
      q.time = static_cast<float>(c) / (kColumns - 1);
      rays.push_back(q);
    }
  }
  return rays;
}

WorldCase& GetWorld(const std::string& world) {
  static std::map<std::string, std::unique_ptr<WorldCase>> cache;
  auto& slot = cache[world];
  if (slot) return *slot;
  auto w = std::make_unique<WorldCase>();
  if (world == "rocks") {
    w->model = sim::LoadMjcf(RocksMjcf(), world);
    w->data = sim::MakeData(w->model.get());
    mj_kinematics(w->model.get(), w->data.get());
    w->base = mj_name2id(w->model.get(), mjOBJ_BODY, "base");
    w->scene = std::make_unique<RayScene>(w->model.get(), w->base);
    w->world_only = sim::LoadMjcf(RocksMjcf(), world);
    w->world_only_scene = std::make_unique<RayScene>(w->world_only.get(), -1);
    w->rays = Scan(Eigen::Vector3d(0.0, 0.0, 0.4));
    slot = std::move(w);
    return *slot;
  }
  const sim::WorldInfo info = sim::LoadWorldInfo(world);
  const sim::NamedRoute& route = info.routes.front();
  sim::SimulationConfig config;
  config.world = world;
  config.platform = "ugv";
  config.route = route.points;
  config.route_closed = route.closed;
  const sim::Simulation simulation(config);
  w->model = sim::LoadMjcf(simulation.mjcf(), world);
  w->data = sim::MakeData(w->model.get());
  mj_kinematics(w->model.get(), w->data.get());
  w->base = mj_name2id(w->model.get(), mjOBJ_BODY, "base");
  w->scene = std::make_unique<RayScene>(w->model.get(), w->base);
  w->scene->SetMotion({BodyPoses(w->data.get(), w->scene->moving_bodies())});
  w->world_only = sim::LoadMjcf(ReadText(info.mjcf_path), world);
  w->world_only_scene = std::make_unique<RayScene>(w->world_only.get(), -1);
  w->rays = Scan(route.points.front().p_W + Eigen::Vector3d(0, 0, kMountHeightM));
  slot = std::move(w);
  return *slot;
}

void SetRate(benchmark::State& state, std::size_t rays_per_iteration) {
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(rays_per_iteration) * static_cast<double>(state.iterations()) / 1e6,
      benchmark::Counter::kIsRate);
}

void IntersectParallel(const RayScene& scene, std::span<const RayQuery> rays, std::span<RayHit> hits) {
  const std::size_t blocks = (rays.size() + kBlock - 1) / kBlock;
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t begin = b * kBlock;
    const std::size_t count = std::min(kBlock, rays.size() - begin);
    scene.Intersect(rays.subspan(begin, count), hits.subspan(begin, count));
  });
}

void BM_RaySceneIntersect(benchmark::State& state, const std::string& world, int threads, bool world_only) {
  try {
    WorldCase& w = GetWorld(world);
    const RayScene& scene = world_only ? *w.world_only_scene : *w.scene;
    std::vector<RayHit> hits(w.rays.size());
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    for (auto _ : state) {
      if (threads == 1) {
        scene.Intersect(w.rays, hits);
      } else {
        IntersectParallel(scene, w.rays, hits);
      }
      benchmark::DoNotOptimize(hits.data());
    }
    const auto hit_count = std::count_if(hits.begin(), hits.end(), [](const RayHit& h) { return h.geom >= 0; });
    state.counters["hit_fraction"] = static_cast<double>(hit_count) / static_cast<double>(hits.size());
    SetRate(state, w.rays.size());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

// Prebuilt packets in the Embree scene's frame; each pass resets what a
// trace changes (tfar, geomID) and traces.
void BM_RawEmbree(benchmark::State& state, const std::string& world, bool coherent, int threads) {
  try {
    WorldCase& w = GetWorld(world);
    const double* offset = w.scene->scene_offset();
    const std::size_t n_packets = w.rays.size() / 16;
    std::vector<RTCRayHit16> packets(n_packets);
    for (std::size_t p = 0; p < n_packets; ++p) {
      RTCRayHit16& packet = packets[p];
      for (std::size_t j = 0; j < 16; ++j) {
        const RayQuery& q = w.rays[16 * p + j];
        packet.ray.org_x[j] = static_cast<float>(q.origin[0] - offset[0]);
        packet.ray.org_y[j] = static_cast<float>(q.origin[1] - offset[1]);
        packet.ray.org_z[j] = static_cast<float>(q.origin[2] - offset[2]);
        packet.ray.dir_x[j] = q.dir[0];
        packet.ray.dir_y[j] = q.dir[1];
        packet.ray.dir_z[j] = q.dir[2];
        packet.ray.tnear[j] = 0.0f;
        packet.ray.time[j] = q.time;
        packet.ray.mask[j] = 0xFFFFFFFFu;
        packet.ray.id[j] = static_cast<unsigned>(j);
        packet.ray.flags[j] = 0;
        packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      }
    }
    RTCScene scene = w.scene->embree_scene();
    const auto trace = [&](std::size_t begin, std::size_t end) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
      alignas(64) std::array<int, 16> valid;
      valid.fill(-1);
      for (std::size_t p = begin; p < end; ++p) {
        RTCRayHit16& packet = packets[p];
        std::fill(std::begin(packet.ray.tfar), std::end(packet.ray.tfar), std::numeric_limits<float>::infinity());
        std::fill(std::begin(packet.hit.geomID), std::end(packet.hit.geomID), RTC_INVALID_GEOMETRY_ID);
        rtcIntersect16(valid.data(), scene, &context, &packet);
      }
    };
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    const std::size_t packets_per_block = kBlock / 16;
    for (auto _ : state) {
      if (threads == 1) {
        trace(0, n_packets);
      } else {
        tbb::parallel_for(std::size_t{0}, n_packets / packets_per_block, [&](std::size_t b) {
          trace(b * packets_per_block, (b + 1) * packets_per_block);
        });
      }
      benchmark::DoNotOptimize(packets.data());
    }
    SetRate(state, w.rays.size());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void BM_MjRay(benchmark::State& state, const std::string& world) {
  try {
    WorldCase& w = GetWorld(world);
    std::size_t count = 0;
    for (auto _ : state) {
      count = 0;
      for (std::size_t i = 0; i < w.rays.size(); i += kMjRayStride, ++count) {
        const RayQuery& q = w.rays[i];
        const mjtNum p[3] = {q.origin[0], q.origin[1], q.origin[2]};
        const mjtNum v[3] = {q.dir[0], q.dir[1], q.dir[2]};
        int geom = -1;
        benchmark::DoNotOptimize(mj_ray(w.model.get(), w.data.get(), p, v, nullptr, 1, w.base, &geom));
      }
    }
    SetRate(state, count);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

// The wheels spinning at 10 rad/s over a 0.1 s scan, K poses.
void BM_SetMotion(benchmark::State& state, const std::string& world, int steps) {
  try {
    WorldCase& w = GetWorld(world);
    const std::vector<Pose> start = BodyPoses(w.data.get(), w.scene->moving_bodies());
    std::vector<std::vector<Pose>> poses(static_cast<std::size_t>(steps), start);
    for (int k = 0; k < steps; ++k) {
      const double angle = 1.0 * k / std::max(1, steps - 1);
      for (Pose& pose : poses[static_cast<std::size_t>(k)]) {
        pose.linear() = pose.linear() * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
      }
    }
    for (auto _ : state) w.scene->SetMotion(poses);
    w.scene->SetMotion({start});
    state.counters["bodies"] = static_cast<double>(start.size());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void BM_BuildScene(benchmark::State& state, const std::string& world) {
  try {
    WorldCase& w = GetWorld(world);
    for (auto _ : state) {
      RayScene scene(w.model.get(), w.base);
      benchmark::DoNotOptimize(scene.embree_scene());
    }
    state.counters["triangles"] = static_cast<double>(w.scene->triangle_count());
    state.counters["primitives"] = w.scene->user_geometry_count();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace
}  // namespace gauntlet

int main(int argc, char** argv) {
  using namespace gauntlet;  // NOLINT: main's registrations only
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (const std::string world : {"office", "tunnel", "rocks"}) {
    const std::string w = world;
    benchmark::RegisterBenchmark(("BM_RaySceneIntersect/" + w + "/1thread").c_str(),
                                 [w](benchmark::State& s) { BM_RaySceneIntersect(s, w, 1, false); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("BM_RaySceneIntersect/" + w + "/tbb2").c_str(),
                                 [w](benchmark::State& s) { BM_RaySceneIntersect(s, w, 2, false); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    for (const bool coherent : {false, true}) {
      for (const int threads : {1, 2}) {
        const std::string name = "BM_RawEmbree/" + w + (coherent ? "/coherent/" : "/incoherent/") +
                                 (threads == 1 ? "1thread" : "tbb2");
        benchmark::RegisterBenchmark(name.c_str(), [w, coherent, threads](benchmark::State& s) {
          BM_RawEmbree(s, w, coherent, threads);
        })->Unit(benchmark::kMillisecond)->UseRealTime();
      }
    }
    benchmark::RegisterBenchmark(("BM_MjRay/" + w).c_str(), [w](benchmark::State& s) { BM_MjRay(s, w); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("BM_RaySceneStaticOnly/" + w + "/1thread").c_str(),
                                 [w](benchmark::State& s) { BM_RaySceneIntersect(s, w, 1, true); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    for (const int steps : {2, 129}) {
      benchmark::RegisterBenchmark(("BM_SetMotion/" + w + "/" + std::to_string(steps)).c_str(),
                                   [w, steps](benchmark::State& s) { BM_SetMotion(s, w, steps); })
          ->Unit(benchmark::kMicrosecond)->UseRealTime();
    }
    benchmark::RegisterBenchmark(("BM_BuildScene/" + w).c_str(), [w](benchmark::State& s) { BM_BuildScene(s, w); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
