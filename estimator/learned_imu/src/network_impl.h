// The InertialNetwork's libtorch implementation, private to this module.
// Layers are plain tensors rather than torch::nn modules so that adapters
// can be added, folded and removed, and the trainable set chosen, exactly.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "gauntlet/estimator/learned_imu/inertial_network.h"

namespace gauntlet::estimator::learned_imu {

// A linear map or a 1-D convolution with an optional LoRA adapter:
// W = W0 + (α/r) B A, B (out × r), A (r × in·kernel).
struct Layer {
  std::string name;
  torch::Tensor weight;  // W0: (out, in) or (out, in, kernel)
  torch::Tensor bias;    // (out) or undefined
  torch::Tensor lora_A;  // (r, in·kernel) or undefined
  torch::Tensor lora_B;  // (out, r) or undefined
  double lora_scale = 0.0;  // α / r
  int stride = 1;           // convolutions
  int padding = 0;

  bool is_conv() const { return weight.dim() == 3; }
  // The weight the forward pass uses.
  torch::Tensor Effective() const;
  torch::Tensor Forward(const torch::Tensor& x) const;
};

// One residual block: conv k3 (stride) → ReLU → conv k3 → + skip → ReLU.
struct Block {
  int conv1 = -1, conv2 = -1, projection = -1;  // indices into Impl::layers; projection -1: identity
};

struct InertialNetwork::Impl {
  NetworkConfig config;
  std::vector<Layer> layers;  // every layer, in a fixed order (save, count, base weights)
  int stem = -1;
  std::vector<Block> blocks;
  int lstm_ih = -1, lstm_hh = -1;  // gates = ih(x) + hh(h), [i f g o]
  std::vector<int> heads;
  int lora_rank = 0;
  double lora_alpha = 0.0;
  // Streaming state: the LSTM state after the last Step() and the one it started from.
  torch::Tensor h, c, h_in, c_in;

  explicit Impl(const NetworkConfig& cfg);

  // Features of windows x (batch, 6, N) → (batch, 2C).
  torch::Tensor Backbone(const torch::Tensor& x) const;
  // One LSTM step: x (batch, 2C), h and c (batch, H) updated in place.
  void Cell(const torch::Tensor& x, torch::Tensor& h_state, torch::Tensor& c_state) const;
  // Head outputs (batch, 6) for hidden states (batch, H), item b through head head_index[b].
  torch::Tensor Heads(const torch::Tensor& hidden, const torch::Tensor& head_index) const;
  torch::Tensor Head(const torch::Tensor& hidden, int head) const;

  // Parameters that train under `set` (requires_grad is set to match on every tensor).
  std::vector<torch::Tensor> SetTrainable(TrainableSet set);
  // Copies of every tensor (weights, biases, adapters), for keeping the best weights.
  std::vector<torch::Tensor> Snapshot() const;
  void Restore(const std::vector<torch::Tensor>& snapshot);
  std::unique_ptr<Impl> Clone() const;
};

// The network's fixed input scaling (applied inside the forward pass):
// angular rates as they are, accelerations / 4 m/s², so that both are O(1).
torch::Tensor ScaleInput(const torch::Tensor& x);

// Velocity and log-variance halves of head outputs (batch, 6); the
// log-variance is clamped to [-9, 6] (σ from 11 mm/s to 20 m/s): a floor,
// so that the NLL cannot buy a lower loss on the training windows by
// shrinking σ without bound.
torch::Tensor VelocityOf(const torch::Tensor& out);
torch::Tensor LogVarOf(const torch::Tensor& out);

}  // namespace gauntlet::estimator::learned_imu
