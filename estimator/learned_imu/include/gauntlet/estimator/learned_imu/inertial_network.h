// The learned inertial odometry network (the paper's "Learning-based
// Inertial Odometry", scaled to a CPU): a ResNet1D backbone over one window
// of body-frame IMU data (9 × 200: ω_B, a_B and ĝ_B, imu_sequence.h), an
// LSTM over consecutive windows whose state is carried between calls, and
// one head per platform predicting the window's body-frame velocity and its
// per-axis log-variance.
//
//   stem    conv k7 s2 (9 → C), ReLU
//   blocks  residual (C → C, s1), (C → 2C, s2), (2C → 2C, s2); two k3
//           convolutions, and a 1×1 projection on the skip path where the
//           width or the length changes (blocks 2 and 3)
//   pool    mean over time → 2C features
//   LSTM    one cell, hidden H, gates from two linear maps
//   heads   per platform, linear H → 6: [v_x v_y v_z ln σ²_x ln σ²_y ln σ²_z]
//
// Every linear and convolution weight can carry a LoRA adapter (Hu et al.
// 2022): W = W0 + (α / r) B A with B (d × r) zero-initialised, A (r × k)
// Gaussian, d the output size and k the input size (in·kernel for a
// convolution); with adapters on, W0 and the biases are frozen and only A and
// B train, Σ r (d + k) parameters. The effective weight is formed before the
// product, so with B = 0 the output is bit-identical to the base model's.
//
// libtorch is private to this module: no torch type appears here. Inference
// and adaptation run on the calling thread with torch's intra-op threads set
// by the caller's options, so results are deterministic.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/estimator/learned_imu/imu_sequence.h"

namespace gauntlet::estimator::learned_imu {

struct NetworkConfig {
  int channels = 32;                  // C: stem width (blocks use C and 2C)
  int hidden = 64;                    // H: LSTM hidden size
  std::vector<std::string> heads;     // platform names, one head each
  std::uint64_t seed = 1;             // initial weights
};

// One window's prediction.
struct VelocityPrediction {
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();      // m/s, body frame of the window's first sample
  Eigen::Vector3d log_var = Eigen::Vector3d::Zero();  // ln σ² per axis, (m/s)²
};

// Which weights train.
enum class TrainableSet {
  kAll,   // base training and full fine-tuning: every weight and bias
  kLora,  // LoRA adaptation: the adapters only (W0 and biases frozen)
};

class InertialNetwork {
 public:
  explicit InertialNetwork(const NetworkConfig& config);
  ~InertialNetwork();
  InertialNetwork(InertialNetwork&&) noexcept;
  InertialNetwork& operator=(InertialNetwork&&) noexcept;
  InertialNetwork(const InertialNetwork&) = delete;
  InertialNetwork& operator=(const InertialNetwork&) = delete;

  // A deep copy (weights, adapters and LSTM state).
  InertialNetwork Clone() const;

  // Writes the configuration and every weight (adapters included) to one
  // file; Load restores them exactly. Load throws InputError naming the file
  // when it cannot be read or does not hold a network.
  void Save(const std::filesystem::path& path) const;
  static InertialNetwork Load(const std::filesystem::path& path);

  const NetworkConfig& config() const;
  // The head index of a platform; throws InputError naming the valid heads.
  int HeadIndex(const std::string& platform) const;

  // Adds a LoRA adapter of rank r and scale α to every linear and
  // convolution weight (A drawn from N(0, 1/k) with `seed`, B = 0). Replaces
  // adapters already there.
  void AddLora(int rank, double alpha, std::uint64_t seed);
  bool has_lora() const;
  // Folds the adapters into the weights (W0 ← W0 + (α/r) B A) and removes them.
  void MergeLora();
  // Drops the adapters and keeps W0: the base model again, for the domain
  // the adapters were not trained for.
  void RemoveLora();

  // Number of parameters that train under `set`, and of all parameters.
  std::int64_t TrainableCount(TrainableSet set) const;
  std::int64_t ParameterCount() const;
  // Every base weight and bias (adapters excluded), flattened in a fixed
  // order: for checking that W0 is untouched.
  std::vector<float> BaseWeights() const;

  // Streaming inference: one window of kChannels × kWindowSamples floats
  // (channel-major, as SequenceInput's rows), from the LSTM state left by the
  // previous call, which it then replaces.
  VelocityPrediction Step(const float* window, int head);
  void ResetState();

  // The implementation, for the training code of this module.
  struct Impl;
  Impl& impl();
  const Impl& impl() const;

 private:
  explicit InertialNetwork(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Sets the number of threads the network's operations use, process-wide
// (torch's intra-op pool). The estimator runs on one.
void SetComputeThreads(int threads);

}  // namespace gauntlet::estimator::learned_imu
