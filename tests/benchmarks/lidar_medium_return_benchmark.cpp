// Benchmarks for sensors/lidar/src/medium_return.cpp
//
// MediumReturnModel::Evaluate per ray: the homogeneous table (fog from the
// sensor, α and R0 varying over a cycle of 64 rays; far targets, and near
// ones short of the free peak, read from the cut-maximum table), and the
// general path: the closed form of a compact medium (a smoke box 2.4-3 m
// deep ahead in clear air; a target standing 1-4.2 m inside a smoke box,
// the deeper ones from prefix sums), the prefix sums of a medium up to 96
// cells deep (two separate layers), and the running sums of a deeper one (a
// smoke box inside fog as MediumState::Segments returns it, fog beginning
// 3 m out). For scale, the medium query every such ray makes first:
// MediumState::Segments through one box and through an empty state. The
// time per iteration is the time per ray.
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "gauntlet/sensors/medium.h"
#include "medium_return.h"

namespace gauntlet::sensors::lidar_internal {
namespace {

constexpr std::size_t kRays = 64;  // rays per cycle, so no two calls repeat

struct Ray {
  std::vector<AlphaSegment> segments;
  double hard_range_m;
};

// Cycles through the rays, each with its own profile and target range.
void EvaluateLoop(benchmark::State& state, const std::vector<Ray>& rays) {
  const MediumReturnModel model;
  std::size_t i = 0;
  for (auto _ : state) {
    const SoftReturn soft = model.Evaluate(rays[i].segments, rays[i].hard_range_m);
    benchmark::DoNotOptimize(soft);
    i = (i + 1) % rays.size();
  }
  state.SetItemsProcessed(state.iterations());
}

// Fog from the sensor, α 0.01 .. 0.4 1/m and R0 3 .. 148 m.
void BM_Evaluate_HomogeneousFog(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    const double r0 = 3.0 + 2.3 * static_cast<double>(k);
    rays.push_back({{{0.0, r0, 0.01 * std::pow(1.1, static_cast<double>(k % 40))}}, r0});
  }
  EvaluateLoop(state, rays);
}

// Fog or smoke from the sensor, α 0.05 .. 2.1 1/m, targets 1 .. 4.8 m away
// (short of the free peak, about 4.1 .. 4.7 m).
void BM_Evaluate_HomogeneousNearTarget(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    const double r0 = 1.0 + 0.06 * static_cast<double>(k);
    rays.push_back({{{0.0, r0, 0.05 * std::pow(1.13, static_cast<double>(k % 31))}}, r0});
  }
  EvaluateLoop(state, rays);
}

// A smoke box [2, 8] m of α = 1, the target inside it 3 .. 6.2 m away.
void BM_Evaluate_TargetInSmokeBox(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    const double r0 = 3.0 + 0.05 * static_cast<double>(k);
    rays.push_back({{{2.0, 8.0, 1.0}}, r0});
  }
  EvaluateLoop(state, rays);
}

// A smoke box [5, 8] m of α = 1 in clear air, target at 30 m.
void BM_Evaluate_SmokeBoxAhead(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    rays.push_back({{{5.0 + 0.01 * static_cast<double>(k), 8.0, 1.0}}, 30.0});
  }
  EvaluateLoop(state, rays);
}

// Two layers: [2, 4] m at 0.5 1/m and [6, 7] m at 2 1/m.
void BM_Evaluate_TwoLayers(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    rays.push_back({{{2.0, 4.0 + 0.01 * static_cast<double>(k), 0.5}, {6.0, 7.0, 2.0}}, 30.0});
  }
  EvaluateLoop(state, rays);
}

// Fog of 0.05 1/m everywhere with a smoke box [5, 8] m of 1 1/m in it.
void BM_Evaluate_SmokeBoxInFog(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    const double edge = 5.0 + 0.01 * static_cast<double>(k);
    rays.push_back({{{0.0, edge, 0.05}, {edge, 8.0, 1.05}, {8.0, 60.0, 0.05}}, 60.0});
  }
  EvaluateLoop(state, rays);
}

// Fog of 0.05 1/m from 3 m to the target at 100 m (the thinnest medium the
// early stop has to outlast).
void BM_Evaluate_FogFromThreeMetres(benchmark::State& state) {
  std::vector<Ray> rays;
  for (std::size_t k = 0; k < kRays; ++k) {
    rays.push_back({{{3.0 + 0.01 * static_cast<double>(k), 100.0, 0.05}}, 100.0});
  }
  EvaluateLoop(state, rays);
}

// MediumState::Segments of rays fanning through one box, reusing the vector.
void BM_Segments_OneBox(benchmark::State& state) {
  MediumVolume box;
  box.name = "smoke";
  box.center_W = {10.0, 0.0, 0.0};
  box.half_extents_m = {2.0, 3.0, 2.0};
  box.alpha_550_per_m = 1.0;
  box.to = 1'000'000'000;
  const MediumState medium = Medium({box}).At(0);
  std::vector<Eigen::Vector3d> dirs;
  for (std::size_t k = 0; k < kRays; ++k) {
    const double azimuth = 0.4 * (static_cast<double>(k) / kRays - 0.5);
    dirs.emplace_back(std::cos(azimuth), std::sin(azimuth), 0.0);
  }
  std::vector<AlphaSegment> segments;
  std::size_t i = 0;
  for (auto _ : state) {
    medium.Segments(Eigen::Vector3d::Zero(), dirs[i], 100.0, kLidarWavelengthNm, segments);
    benchmark::DoNotOptimize(segments.data());
    i = (i + 1) % dirs.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Segments_Empty(benchmark::State& state) {
  const MediumState medium;
  std::vector<AlphaSegment> segments;
  const Eigen::Vector3d dir = Eigen::Vector3d::UnitX();
  for (auto _ : state) {
    medium.Segments(Eigen::Vector3d::Zero(), dir, 100.0, kLidarWavelengthNm, segments);
    benchmark::DoNotOptimize(segments.data());
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_Evaluate_HomogeneousFog);
BENCHMARK(BM_Evaluate_HomogeneousNearTarget);
BENCHMARK(BM_Evaluate_SmokeBoxAhead);
BENCHMARK(BM_Evaluate_TwoLayers);
BENCHMARK(BM_Evaluate_SmokeBoxInFog);
BENCHMARK(BM_Evaluate_FogFromThreeMetres);
BENCHMARK(BM_Evaluate_TargetInSmokeBox);
BENCHMARK(BM_Segments_OneBox);
BENCHMARK(BM_Segments_Empty);

}  // namespace
}  // namespace gauntlet::sensors::lidar_internal

BENCHMARK_MAIN();
