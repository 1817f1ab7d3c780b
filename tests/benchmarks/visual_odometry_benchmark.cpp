// The stereo visual odometry engine per 640 × 480 stereo pair on one core:
// a keyframe and nine tracked frames of a forward motion through the
// ray-cast room of tests/estimator/raycast_room.h (the goal: ≤ 15 ms
// per frame for the visual front end).
#include <optional>
#include <vector>

#include <benchmark/benchmark.h>

#include "../estimator/raycast_room.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/estimator/visual/stereo_visual_odometry.h"

namespace gauntlet::estimator::visual {
namespace {

using testing::raycast_room::Pair;
using testing::raycast_room::RenderPair;
using testing::raycast_room::Rig;

const std::vector<Pair>& Frames() {
  static const std::vector<Pair> frames = [] {
    std::vector<Pair> f;
    for (int k = 0; k < 10; ++k) {
      const Pose T = MakePose(ExpSO3(Eigen::Vector3d(0.0, 0.004 * k, 0.0)), Eigen::Vector3d(0.005 * k, 0.0, 0.1 * k));
      f.push_back(RenderPair(T));
    }
    return f;
  }();
  return frames;
}

// Every frame, keyframes included (one in ten here; in `office` about one
// in six at 10 Hz).
void BM_StereoFrame(benchmark::State& state) {
  const std::vector<Pair>& frames = Frames();
  std::optional<StereoVisualOdometry> vo;
  std::size_t k = 0;
  Timestamp t = 0;
  for (auto _ : state) {
    if (k % frames.size() == 0) {
      state.PauseTiming();
      vo.emplace(Rig(), VisualOdometryParams{});
      state.ResumeTiming();
    }
    const Pair& p = frames[k % frames.size()];
    benchmark::DoNotOptimize(vo->Process(t, p.left.data(), p.right.data(), std::nullopt));
    ++k;
    t += 100'000'000;
  }
}
BENCHMARK(BM_StereoFrame)->Unit(benchmark::kMillisecond);

// A tracked frame alone (no new keyframe): the first two frames over again.
void BM_TrackedFrame(benchmark::State& state) {
  const std::vector<Pair>& frames = Frames();
  for (auto _ : state) {
    state.PauseTiming();
    StereoVisualOdometry vo(Rig(), VisualOdometryParams{});
    vo.Process(0, frames[0].left.data(), frames[0].right.data(), std::nullopt);
    state.ResumeTiming();
    benchmark::DoNotOptimize(vo.Process(100'000'000, frames[1].left.data(), frames[1].right.data(), std::nullopt));
  }
}
BENCHMARK(BM_TrackedFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gauntlet::estimator::visual

BENCHMARK_MAIN();
