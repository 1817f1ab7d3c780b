// imu_dead_reckoning: strapdown integration of the IMU from the known
// initial state, with no exteroceptive correction and zero assumed bias. It
// propagates the 15-state error covariance (attitude, velocity, position,
// gyro and accel bias) from the IMU's noise densities, so its NEES measures
// whether the noise model it was told matches the sensor it is fed.
#pragma once

#include <string>

#include <Eigen/Core>

#include "gauntlet/estimator/estimator.h"

namespace gauntlet::estimator {

class ImuDeadReckoning final : public Estimator {
 public:
  ImuDeadReckoning(std::string name, const EstimatorContext& context);

  std::string_view name() const override { return name_; }
  void AddImu(const ImuSample& sample) override;
  StateEstimate Estimate() const override;

 private:
  using Matrix15d = Eigen::Matrix<double, 15, 15>;

  std::string name_;
  EstimatorContext context_;
  bool started_ = false;
  ImuSample last_;
  Eigen::Matrix3d R_WI_;   // IMU attitude
  Eigen::Vector3d p_WI_W_; // IMU position, m
  Eigen::Vector3d v_WI_W_; // IMU velocity, m/s
  Matrix15d P_;            // error covariance [δθ_I, δv_W, δp_W, δb_g, δb_a]
};

}  // namespace gauntlet::estimator
