// The learned inertial odometry's costs on one core (the goals:
// inference <= 5 ms per window with the LSTM state carried, an adaptation
// step on a batch of 32 <= 100 ms). The network is the shipped shape
// (C = 32, H = 64, four heads); weights are random, which costs the same.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "gauntlet/estimator/learned_imu/inertial_network.h"
#include "gauntlet/estimator/learned_imu/training.h"

namespace {

using namespace gauntlet::estimator::learned_imu;

NetworkConfig Shipped() {
  NetworkConfig c;
  c.heads = {"handheld", "quadrotor", "quadruped", "ugv"};
  return c;
}

std::vector<float> Window(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::vector<float> w(static_cast<std::size_t>(kChannels) * kWindowSamples);
  for (auto& x : w) x = n(rng);
  return w;
}

void BM_InferenceStep(benchmark::State& state) {
  SetComputeThreads(1);
  InertialNetwork net(Shipped());
  if (state.range(0) > 0) net.AddLora(static_cast<int>(state.range(0)), 8.0, 1);
  std::mt19937 rng(1);
  const std::vector<float> w = Window(rng);
  for (auto _ : state) benchmark::DoNotOptimize(net.Step(w.data(), 3));
  state.counters["windows_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) > 0 ? "LoRA r=" + std::to_string(state.range(0)) : "base");
}
BENCHMARK(BM_InferenceStep)->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_AdaptationStep(benchmark::State& state) {
  SetComputeThreads(1);
  InertialNetwork net(Shipped());
  const bool lora = state.range(0) > 0;
  if (lora) net.AddLora(static_cast<int>(state.range(0)), 8.0, 1);
  OnlineAdapter adapter(net, lora ? TrainableSet::kLora : TrainableSet::kAll, 1e-3);
  std::mt19937 rng(2);
  for (int k = 0; k < 32; ++k) {
    const std::vector<float> w = Window(rng);
    net.Step(w.data(), 3);
    adapter.Record(w.data(), 3, Eigen::Vector3d(1.0, 0.0, 0.0));
  }
  for (auto _ : state) benchmark::DoNotOptimize(adapter.Step(32));
  state.counters["trainable"] = static_cast<double>(net.TrainableCount(lora ? TrainableSet::kLora : TrainableSet::kAll));
  state.SetLabel(lora ? "LoRA r=" + std::to_string(state.range(0)) : "full fine-tuning");
}
BENCHMARK(BM_AdaptationStep)->Arg(4)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
