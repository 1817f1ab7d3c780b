// Training, evaluation and online adaptation of the InertialNetwork.
//
// Training is stateful, as the network runs on line: `batch` streams each
// walk one sequence from within its first window, M windows per step, with
// the LSTM state carried from step to step and detached between steps
// (truncated back-propagation through time over M = 10 windows, the paper's
// "LSTM time steps"). A stream that reaches its sequence's end starts again
// on another, drawn in proportion to length, from a zero state, as the
// estimator starts at rest. Augmentation per stream: a random yaw about the
// body z axis applied to inputs and labels alike (as if the body frame were
// mounted rotated about the vertical) and one uniform bias per channel, both
// fixed for the walk; Gaussian white noise per sample. Loss: the mean squared
// velocity error first, then after `mse_steps` the Gaussian negative
// log-likelihood of DESIGN §4,
//   ½ (v − v̂)ᵀ Σ⁻¹ (v − v̂) + ½ ln|Σ|,  Σ = diag(exp(log_var)),
// averaged over windows, for the variance (and for the velocity too with
// nll_trains_mean; otherwise the MSE goes on training it). Adam optimiser.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gauntlet/estimator/learned_imu/imu_sequence.h"
#include "gauntlet/estimator/learned_imu/inertial_network.h"

namespace gauntlet::estimator::learned_imu {

struct TrainOptions {
  int steps = 2000;             // optimiser steps
  int batch = 32;               // streams
  int sequence_windows = 10;    // M, windows per stream and step
  double learning_rate = 1e-3;  // Adam
  int mse_steps = 1000;         // steps on the MSE loss before the NLL (>= steps: MSE only)
  double nll_lr_scale = 0.1;    // the NLL phase's learning rate, relative
  // In the NLL phase, whether the NLL also trains the velocity (TLIO's plain
  // NLL) or only the variance while the MSE keeps training the velocity
  // (the default: the plain NLL traded velocity accuracy for confidence on
  // the training windows, docs/learned-inertial-odometry.md).
  bool nll_trains_mean = false;
  // true: streams draw a platform uniformly, then one of its sequences in
  // proportion to its length; false: any sequence in proportion to its
  // length, so platforms with more data get more steps. No effect with one
  // platform.
  bool balance_platforms = false;
  TrainableSet trainable = TrainableSet::kAll;
  // Augmentation (zero disables each).
  // Yaw uniform in ±range (180: any heading, the paper's augmentation). Off
  // by default: a body frame turned by θ moves the label off the forward
  // axis by v sin θ, which the IMU does not show while the robot drives
  // straight, so it adds irreducible error (docs/learned-inertial-odometry.md).
  double yaw_range_deg = 0.0;
  double gyro_noise = 0.005;    // rad/s, 1σ per sample
  double accel_noise = 0.05;    // m/s², 1σ per sample
  double gyro_bias = 0.005;     // rad/s, half-width of the uniform bias
  double accel_bias = 0.05;     // m/s², half-width of the uniform bias
  std::uint64_t seed = 1;       // item draws and augmentation
  int threads = 1;              // torch intra-op threads
  int validate_every = 100;     // steps between validations (and the last step)
  // Called after each validation: step, training loss (mean since the last
  // call), validation MSE.
  std::function<void(int step, double train_loss, double val_mse)> on_validation;
};

struct TrainResult {
  std::vector<int> steps;            // steps at which validation ran
  std::vector<double> train_loss;    // mean training loss since the previous validation
  std::vector<double> val_mse;       // validation velocity MSE, (m/s)²
  double initial_val_mse = 0.0;      // before the first step
  // The weights kept are those of the best validation; with an NLL phase,
  // the best within it (so that the variance head is trained).
  double best_val_mse = 0.0;
  int best_step = 0;
  double wall_s = 0.0;
};

// Trains `network` on `train` and keeps the weights of the best validation
// MSE on `validation` (the paper's "best validation loss" model selection).
// Training sequences must be at least M + 1 windows long, validation ones
// one window; throws InputError naming a shorter one, or a platform without
// a head.
TrainResult Train(InertialNetwork& network, const std::vector<ImuSequence>& train,
                  const std::vector<ImuSequence>& validation, const TrainOptions& options);

// The validation MSE of `network` over `sequences`: every window of each
// sequence streamed whole from a zero state at its first sample, as on line;
// no augmentation. The network's own streaming state is left untouched.
double ValidationMse(InertialNetwork& network, const std::vector<ImuSequence>& sequences, int threads = 1);

// One window of a streamed sequence.
struct WindowEstimate {
  std::size_t first_sample = 0;  // index of the window's first sample
  VelocityPrediction prediction;
  Eigen::Vector3d label = Eigen::Vector3d::Zero();  // the true velocity (WindowVelocityLabel)
};

class OnlineAdapter;

// Streams a whole sequence window by window from a reset state, as the
// estimator does on line, and returns each window's prediction and label.
// The head is the sequence platform's unless head_index >= 0 (a platform the
// network has no head for, as an unseen domain). With `record`, each window
// is also recorded with its label for adaptation.
std::vector<WindowEstimate> StreamSequence(InertialNetwork& network, const ImuSequence& sequence,
                                           int head_index = -1, OnlineAdapter* record = nullptr);

// How well window velocities reproduce a sequence's path. The position is
// integrated from the true start, window by window, with the attitude the
// estimator reported at each window's start (as the learned_imu estimator
// integrates):  p_{j+1} = p_j + R_WB,est(t_j) v̂_j (t_{j+1} − t_j).
struct SequenceFigures {
  std::string sequence, platform;
  std::size_t windows = 0;
  double duration_s = 0.0;
  double distance_m = 0.0;         // true path length over the windows (chords of the window ends)
  double velocity_rmse_mps = 0.0;  // over windows, 3-D
  double ate_m = 0.0;              // RMSE of the integrated position at the window ends (start-aligned)
  double end_error_m = 0.0;        // at the last window's end
  double drift_pct = 0.0;          // end_error_m / distance_m × 100
};

// The figures of per-window predictions (first_sample in order, as
// StreamSequence returns them).
SequenceFigures FiguresOf(const ImuSequence& sequence, const std::vector<WindowEstimate>& windows);

// StreamSequence, then FiguresOf.
SequenceFigures EvaluateSequence(InertialNetwork& network, const ImuSequence& sequence, int head_index = -1);

// The baseline that knows only the platform's typical speed: every window
// predicts the constant body velocity v_B.
SequenceFigures EvaluateConstantVelocity(const ImuSequence& sequence, const Eigen::Vector3d& v_B);

// The mean label over every window of `sequences` (a platform's typical
// body velocity, the constant-velocity baseline's prediction).
Eigen::Vector3d MeanWindowVelocity(const std::vector<ImuSequence>& sequences);

// Online adaptation from windows the fusion has labelled: each item is one
// window with the LSTM state it was streamed from, so a step costs one LSTM
// step per item. Adam on the set's trainable parameters (TrainableSet::kLora
// after AddLora, or kAll for full fine-tuning, the comparison).
class OnlineAdapter {
 public:
  OnlineAdapter(InertialNetwork& network, TrainableSet set, double learning_rate,
                std::size_t capacity = 256, std::uint64_t seed = 1);
  ~OnlineAdapter();
  OnlineAdapter(const OnlineAdapter&) = delete;
  OnlineAdapter& operator=(const OnlineAdapter&) = delete;

  // Records the window the network just streamed (its input and the state it
  // started from, captured by the last Step()) with its label, keeping the
  // most recent `capacity` windows.
  void Record(const float* window, int head, const Eigen::Vector3d& label);
  std::size_t size() const;
  // One optimiser step on the NLL over `batch` windows drawn uniformly
  // without replacement from those recorded (all of them when they fit);
  // returns the loss before the step. Needs at least one recorded window.
  // The LSTM states are those the windows were streamed with, before
  // adaptation changed the weights: an approximation that keeps a step at
  // one LSTM step per window.
  double Step(int batch);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gauntlet::estimator::learned_imu
