// The learned inertial engine: the fourth level of Super Odometry's
// hierarchy inside the fusion (DESIGN §4), the network of inertial_network.h
// run on line on the fusion's own attitude and biases, and adapted on line
// from the fusion's poses while the exteroceptive engines are healthy.
//
// Each IMU sample enters the network's input with the estimator's body
// attitude and biases at its time (BodyFrameInput, exactly as
// `gauntlet dataset` records them for training). When a window of 200
// samples is complete, the sample that follows it ends the window: the
// network predicts the window's mean body-frame velocity v̂ (body frame of
// its first sample) with per-axis variance, and the LSTM state carries on.
//
// Online adaptation (the paper's LoRA adaptation): the caller labels a window
// it trusts with its own displacement over it,
//   v = R_WB(t_a)ᵀ (p_WB(t_b) − p_WB(t_a)) / (t_b − t_a),
// the label of the training data; the window joins a buffer of the latest
// ones and one Adam step on the NLL runs over a batch of them, on the LoRA
// adapters only (W0 frozen). Steps run synchronously at window ends, at most
// one per window (once a second of simulated time), so runs stay
// deterministic.
//
// libtorch stays private: no torch type appears here.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/messages.h"
#include "gauntlet/estimator/estimator.h"

namespace gauntlet::estimator {

namespace learned_imu {
class InertialNetwork;
class OnlineAdapter;
}  // namespace learned_imu

struct LearnedEngineParams {
  std::string model = "assets/models/learned_imu/shared.pt";  // relative paths from the source root
  std::string head;  // network head; "" = the context's platform
  // Online LoRA adaptation from the fusion's poses.
  bool adapt = true;
  int lora_rank = 4;
  double lora_alpha = 8.0;
  double learning_rate = 1e-3;
  int batch = 32;        // windows per adaptation step
  int min_windows = 8;   // labelled windows before the first step
  int capacity = 256;    // labelled windows kept
  std::uint64_t seed = 1;  // the adapters' A and the batch draws
  // Throws InputError naming the field, the value and the rule.
  void Validate(const std::string& path) const;
};

// One window's prediction.
struct LearnedWindow {
  Timestamp t_a = 0;  // first sample of the window, ns
  Timestamp t_b = 0;  // the sample after its last, ns
  Pose X_WB_a = Pose::Identity();  // the estimator's body pose at t_a
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();         // mean velocity over the window, body frame at t_a, m/s
  Eigen::Vector3d variance_B = Eigen::Vector3d::Zero();  // its per-axis variance, (m/s)²
};

class LearnedInertialEngine {
 public:
  // Loads the model (InputError naming the file when it cannot, or the
  // valid heads when it has none for the platform); needs a 200 Hz IMU
  // (InputError naming `path` otherwise). Adds the LoRA adapters when
  // adapting.
  LearnedInertialEngine(const LearnedEngineParams& params, const EstimatorContext& context,
                        const std::string& path);
  ~LearnedInertialEngine();
  LearnedInertialEngine(const LearnedInertialEngine&) = delete;
  LearnedInertialEngine& operator=(const LearnedInertialEngine&) = delete;

  // One IMU sample with the estimator's body pose and biases (IMU frame) at
  // its time. Returns the completed window's prediction when this sample
  // ends one (the sample then starts the next window).
  std::optional<LearnedWindow> Add(const ImuSample& sample, const Pose& X_WB, const Eigen::Vector3d& b_g_I,
                                   const Eigen::Vector3d& b_a_I);

  // Labels the window Add() last returned with the estimator's body
  // velocity over it (header), then runs one adaptation step once
  // `min_windows` are labelled. Returns the step's loss, or nothing when no
  // step ran (adaptation off, too few windows). Call at most once per
  // window, before the next Add().
  std::optional<double> Label(const Eigen::Vector3d& v_B);

  int adaptation_steps() const { return steps_; }

 private:
  LearnedEngineParams params_;
  Eigen::Matrix3d R_BI_ = Eigen::Matrix3d::Identity();
  std::unique_ptr<learned_imu::InertialNetwork> network_;
  std::unique_ptr<learned_imu::OnlineAdapter> adapter_;
  int head_ = 0;
  // The window being filled (channel-major), the one last completed, and the
  // state at the window's start.
  std::vector<float> window_;
  std::vector<float> completed_;
  int filled_ = 0;
  bool labelled_ = true;
  Timestamp t_a_ = 0;
  Pose X_WB_a_ = Pose::Identity();
  int labelled_windows_ = 0;
  int steps_ = 0;
};

}  // namespace gauntlet::estimator
