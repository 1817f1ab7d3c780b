// learned_imu: the learned inertial odometry alone, the estimator that
// carries the state when every exteroceptive sensor is gone.
//
// Attitude is the gyro's strapdown integration from the known start
// attitude, with the gyro bias from a static start (StaticInitialisation
// over the first `static_init_s`; zero if the start is not static). Each
// IMU sample enters the network's input with that attitude and bias
// (BodyFrameInput). When a window of 200 samples is complete the network
// predicts the body-frame velocity over it, v̂, with its log-variance, and
// the position advances by the window's displacement:
//   p(t_b) = p(t_a) + R_WB(t_a) v̂ (t_b − t_a).
// Between window ends the estimate extrapolates the last window's velocity
// at the current attitude (published at the IMU rate, as every estimator).
//
// Covariance: attitude from the gyro noise density (δθ' = −n_g, plus the
// start's), position per window by the network's variance and the attitude
// error rotating the displacement: P_p += R Σ_v Rᵀ T² + [d]× P_θ [d]×ᵀ
// with d = R v̂ T. Cross-covariances are dropped (an approximation noted in
// the NEES it gives).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gauntlet/estimator/estimator.h"

namespace gauntlet::estimator {

namespace learned_imu {
class InertialNetwork;
}

struct LearnedImuParams {
  std::string model;        // weights file; relative paths from the source root
  std::string head;         // network head; "" = the context's platform
  double static_init_s = 1.0;  // s at the start for the gyro bias; 0 = none
};

// The factory's parameter list and its reading.
std::vector<ParamSpec> LearnedImuParamSpecs();
LearnedImuParams LearnedImuParamsFrom(const ParamMap& params);

class LearnedInertialOdometry final : public Estimator {
 public:
  // Loads the model (InputError naming the file when it cannot, or when it
  // has no head for the platform).
  LearnedInertialOdometry(std::string name, const LearnedImuParams& params, const EstimatorContext& context);
  ~LearnedInertialOdometry() override;

  std::string_view name() const override { return name_; }
  void AddImu(const ImuSample& sample) override;
  StateEstimate Estimate() const override;
  const DiagnosticsTable* UpdateDiagnostics() const override { return &diagnostics_; }

 private:
  void CompleteWindow(const ImuSample& next);

  std::string name_;
  LearnedImuParams params_;
  EstimatorContext context_;
  std::unique_ptr<learned_imu::InertialNetwork> network_;
  int head_ = 0;

  bool started_ = false;
  ImuSample last_;
  std::vector<ImuSample> static_window_;
  bool static_done_ = false;
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WB_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d P_theta_ = Eigen::Matrix3d::Zero();  // attitude error, body frame, rad²
  // The window being filled: its input (channel-major) and the state at its start.
  std::vector<float> window_;
  int filled_ = 0;
  Timestamp t_a_ = 0;
  Eigen::Matrix3d R_a_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_a_ = Eigen::Vector3d::Zero();  // body position at the window's start
  Eigen::Matrix3d P_p_ = Eigen::Matrix3d::Zero();  // position error at the window's start, world frame, m²
  Eigen::Vector3d v_W_ = Eigen::Vector3d::Zero();  // last window's velocity, world frame
  DiagnosticsTable diagnostics_;
};

}  // namespace gauntlet::estimator
