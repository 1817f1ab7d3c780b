// The inertial core shared by the exteroceptive estimators (LiDAR-inertial,
// visual-inertial, their fusion): the 15-state [R_WI, v, p, b_g, b_a]
// propagated by Forster preintegration from the last update, with its
// covariance, the static initialisation of the biases, and the update that
// conditions the whole state on a registered body pose.
//
// Each update is loosely coupled in the way the LiDAR-inertial odometry
// needs: the exteroceptive solve takes the inertial prediction as a pose
// prior (PosePrior()), and its solution, which already holds the prior,
// conditions the state (ConditionOnPose()). A measurement that does not hold
// the prior (a visual relative pose) is fused with it first (FusePoses()).
//
// Error states are Forster's [δφ, δv, δp, δb_g, δb_a] (imu_preintegration.h);
// pose covariances are in the body tangent, 6-axis order (core/axes.h).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/messages.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/estimator/imu_preintegration.h"

namespace gauntlet::estimator {

// The inertial prediction as a Gaussian on the body pose.
struct InertialPosePrior {
  Pose X_WB = Pose::Identity();
  Matrix6d covariance = Matrix6d::Zero();   // body tangent, 6-axis order
  Matrix6d information = Matrix6d::Zero();  // its inverse
};

class InertialFilter {
 public:
  // `static_init_s` > 0: a robot told it starts at rest takes its biases from
  // that many seconds of IMU data (0 disables it). Throws InputError for
  // invalid noise densities in the context.
  InertialFilter(const EstimatorContext& context, double static_init_s);

  // Consumes one sample; samples not after the previous one are ignored.
  // Returns false for an ignored sample.
  bool AddImu(const ImuSample& sample);

  bool started() const { return started_; }
  // The static window is complete (or was skipped): updates may start.
  bool initialised() const { return initialised_; }
  // Time of the latest sample, ns.
  Timestamp time() const { return last_.t; }
  const ImuSample& last_sample() const { return last_; }
  // Counts the restarts of propagation (the start, the end of the static
  // window, each update): a caller keeping poses along the propagation
  // starts them again when it changes.
  int resets() const { return resets_; }

  // The body pose of the propagated state (at time()).
  Pose PredictedPose() const { return BodyPose(current_); }
  // The propagated pose and its covariance, the prior of an update.
  InertialPosePrior PosePrior() const;
  // Conditions the full state on a registered body pose X_WB at time() with
  // covariance `covariance` (body tangent), a solution that already holds
  // PosePrior(): the pose becomes X_WB, velocity and biases follow through
  // their covariance with the pose (Kalman gain of the prior), and the
  // state's covariance takes the solution's.
  void ConditionOnPose(const Pose& X_WB, const Matrix6d& covariance);

  // Conditions the state on a measurement z of the IMU's velocity at
  // time() (world frame) with information Λ (3×3, positive semi-definite,
  // 1/(m/s)²): a Kalman update of H = ∂v/∂δx on the directions Λ measures
  // (its eigenvectors of positive eigenvalue; none of the others). Attitude,
  // position and biases move through their covariance with the velocity.
  // Does nothing when Λ is zero.
  void ConditionOnVelocity(const Eigen::Vector3d& v_WI_W, const Eigen::Matrix3d& information);

  // Widens the pose covariance of the propagated state by σ_p² on each
  // position axis and σ_r² on each attitude axis, until set again (0, 0
  // removes it): a caller's model of drift the state does not carry, such
  // as that of relative measurements applied as if their reference were
  // exact. It enters PosePrior(), ConditionOnPose() and Estimate().
  void SetPoseInflation(double sigma_position_m, double sigma_rotation_rad);

  // The estimate at time(), with covariance, biases and `status`.
  StateEstimate Estimate(EstimatorStatus status = EstimatorStatus::kOk) const;

  const Eigen::Vector3d& bias_gyro() const { return bias_gyro_; }
  const Eigen::Vector3d& bias_accel() const { return bias_accel_; }
  const EstimatorContext& context() const { return context_; }
  const ImuNoise& noise() const { return noise_; }

 private:
  Pose BodyPose(const NavState& state) const;
  // d[ρ_B, φ_B]/d[δφ, δv, δp, δb_g, δb_a] at an IMU state (6×15).
  Eigen::Matrix<double, 6, 15> PoseJacobian(const NavState& state) const;
  void Start(const ImuSample& sample);
  void Reset(const NavState& state, const Matrix15d& P);
  void FinishStaticInit();
  // The covariance propagated to time(), with the pose inflation.
  Matrix15d PredictedCovariance() const;

  EstimatorContext context_;
  double static_init_s_ = 0.0;
  ImuNoise noise_;

  bool started_ = false;
  ImuSample last_;
  NavState state_k_;                    // at the last update
  Matrix15d P_k_ = Matrix15d::Zero();
  Eigen::Vector3d bias_gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_accel_ = Eigen::Vector3d::Zero();
  std::optional<ImuPreintegration> preintegration_;
  NavState current_;                    // propagated to last_.t
  bool initialised_ = false;
  int resets_ = 0;
  Matrix15d inflation_ = Matrix15d::Zero();
  bool inflated_ = false;
  std::vector<ImuSample> static_window_;
};

// The information-weighted mean of two Gaussian estimates of one body pose,
// to first order about `a`: the fused pose a ⊞ (Λa + Λb)⁻¹ Λb (b ⊟ a) and its
// covariance (Λa + Λb)⁻¹ (both in the body tangent at the fused pose, to
// first order). Λ are informations (inverse covariances).
struct FusedPose {
  Pose X_WB = Pose::Identity();
  Matrix6d covariance = Matrix6d::Zero();
};
FusedPose FusePoses(const Pose& a, const Matrix6d& information_a, const Pose& b,
                    const Matrix6d& information_b);

}  // namespace gauntlet::estimator
